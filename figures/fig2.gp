# figures/fig2.gp: Fig. 2 of PRL 109, 118305. Friction coefficient mu = tau^p/P^p against the
# volume fraction phi, one colour per I/J family; solid: Eq. 8 with the constants of the global
# fit of Eqs. 6-7; dashed: the critical values phi_c and mu_c; dotted grey: Eq. 8 with the
# paper's constants. Inset (bottom left, the empty side of the concave mu(phi)): the same for
# frictionless grains (mu_p = 0), with the mu_p = 0.4 critical values dashed for comparison.
#   in:  points.tsv, points_mu0.tsv (densus_export), curves_phi.tsv, constants.tsv (densus_fit)
#   out: fig2.pdf, fig2.png
if (!exists("figdir")) figdir = system("dirname '" . ARG0 . "'")
figname = "fig2"
load figdir . "/common.gp"
load figdir . "/families.gp"
load figdir . "/constants.gp"
load figdir . "/paper_reference.gp"

# Ranges from the data (and phi_c, mu_c), so that reference lines cannot stretch them.
stats in("points.tsv") using "phi" nooutput prefix "PHI"
stats in("points.tsv") using "mu" nooutput prefix "MU"
stats in("points_mu0.tsv") using "phi" nooutput prefix "PHI0"
stats in("points_mu0.tsv") using "mu" nooutput prefix "MU0"
phi_hi = max(PHI_max, C_phi_c)
mu_lo = min(MU_min, C_mu_c)

do for [fmt in formats] {
    eval begin_figure(fmt)
    set multiplot

    # Main panel: mu_p = 0.4. The lower left quarter is left free for the inset.
    eval main_panel(L_phi, L_mu)
    set xrange [PHI_min - span(PHI_min, phi_hi, 0.45):phi_hi + span(PHI_min, phi_hi, 0.05)]
    set yrange [mu_lo - span(mu_lo, MU_max, 0.08):MU_max + span(mu_lo, MU_max, 0.08)]
    eval key_right(L_IJ . ", {/:Italic μ}_p = 0.4")
    set arrow 1 from C_phi_c, graph 0 to C_phi_c, graph 1 nohead dt 2 lw 1 lc rgb col_critical
    set arrow 2 from graph 0, first C_mu_c to graph 1, first C_mu_c nohead dt 2 lw 1 \
        lc rgb col_critical
    set label 1 "{/:Italic φ}_c" at C_phi_c, graph 0.97 right offset -0.4, 0 tc rgb col_critical
    set label 2 "{/:Italic μ}_c" at graph 0.65, first C_mu_c center offset 0, 0.6 \
        tc rgb col_critical
    plot for [j = 1:|famidx_points|] in("points.tsv") \
            using (infam(famidx_points[j]) ? column("phi") : NaN):"mu":"phi_err":"mu_err" \
            with xyerrorbars pt fampt(famidx_points[j]) lc rgb famcolor(famidx_points[j]), \
        for [i = 1:nfam] NaN with points pt fampt(i) lc rgb famcolor(i) title famlabel(fam[i]), \
        in("curves_phi.tsv") using "phi":"mu_eq8" with lines lw 2 lc rgb col_fit \
            title "Eq. 8, fit", \
        P_mu_of_phi(x) with lines lw 1.5 dt 3 lc rgb col_paper title "paper's fit", \
        NaN with lines dt 2 lw 1 lc rgb col_critical title "{/:Italic φ}_c, {/:Italic μ}_c"
    unset arrow; unset label; unset key

    # Inset: mu_p = 0, with the mu_p = 0.4 critical values dashed.
    eval inset_bottom_left(0.22, 0.26, L_phi, L_mu)
    phi0_hi = max(PHI0_max, C_phi_c)
    set xrange [PHI0_min - span(PHI0_min, phi0_hi, 0.05):phi0_hi + span(PHI0_min, phi0_hi, 0.05)]
    mu0_lo = min(MU0_min, C_mu_c)
    mu0_hi = max(MU0_max, C_mu_c)
    set yrange [mu0_lo - span(mu0_lo, mu0_hi, 0.1):mu0_hi + span(mu0_lo, mu0_hi, 0.1)]
    set xtics nice_step(PHI0_min, phi0_hi, 3); set mxtics 2
    set ytics nice_step(mu0_lo, mu0_hi, 3); set mytics 2
    set label 4 "{/:Italic μ}_p = 0" at graph 0.95, graph 0.85 right font ",8.5"
    set arrow 1 from C_phi_c, graph 0 to C_phi_c, graph 1 nohead dt 2 lw 1 lc rgb col_critical
    set arrow 2 from graph 0, first C_mu_c to graph 1, first C_mu_c nohead dt 2 lw 1 \
        lc rgb col_critical
    plot for [j = 1:|famidx_mu0|] in("points_mu0.tsv") \
            using (infam(famidx_mu0[j]) ? column("phi") : NaN):"mu":"phi_err":"mu_err" \
            with xyerrorbars pt fampt(famidx_mu0[j]) ps 0.45 * psf lc rgb famcolor(famidx_mu0[j])
    eval end_inset
    unset multiplot
    set output
}
