# figures/fig3a.gp: Fig. 3a of PRL 109, 118305. Volume fraction phi against K = J + alpha I^2
# (alpha of the global fit), log x, one colour per I/J family; solid: Eq. 6,
# phi = phi_c - b sqrt(K); dashed: phi_c; dotted grey: Eq. 6 with the paper's constants.
# Inset (bottom left, below the decreasing curve): phi against J alone, which does not collapse.
# K's error bar is K times the relative error of the run's K (the same shear-rate fluctuations
# set the errors of I and J).
#   in:  points.tsv (densus_export), curves_K.tsv, constants.tsv (densus_fit)
#   out: fig3a.pdf, fig3a.png
if (!exists("figdir")) figdir = system("dirname '" . ARG0 . "'")
figname = "fig3a"
load figdir . "/common.gp"
load figdir . "/families.gp"
load figdir . "/constants.gp"
load figdir . "/paper_reference.gp"
load figdir . "/rheology_points.gp"

stats in("points.tsv") using (K_fit(0)) nooutput prefix "KK"
stats in("points.tsv") using "J" nooutput prefix "JJ"
stats in("points.tsv") using "phi" nooutput prefix "PHI"
phi_hi = max(PHI_max, C_phi_c)

do for [fmt in formats] {
    eval begin_figure(fmt)
    set multiplot

    eval main_panel(L_K, L_phi)
    set logscale x
    set format x "10^{%T}"
    set xrange [KK_min / 10.0**(0.75 * log10(KK_max / KK_min)):KK_max * 3]
    set yrange [PHI_min - span(PHI_min, phi_hi, 0.06):phi_hi + span(PHI_min, phi_hi, 0.06)]
    eval key_right(L_IJ)
    set arrow 1 from graph 0, first C_phi_c to graph 1, first C_phi_c nohead dt 2 lw 1 \
        lc rgb col_critical
    set label 1 "{/:Italic φ}_c" at graph 0.02, first C_phi_c left offset 0, -0.8 \
        tc rgb col_critical
    plot for [j = 1:|famidx_points|] in("points.tsv") \
            using (infam(famidx_points[j]) ? K_fit(0) : NaN):"phi":(K_fit_err(0)):"phi_err" \
            with xyerrorbars pt fampt(famidx_points[j]) lc rgb famcolor(famidx_points[j]), \
        for [i = 1:|famidx_points|] NaN with points pt fampt(famidx_points[i]) \
            lc rgb famcolor(famidx_points[i]) title famlabel(fam[famidx_points[i]]), \
        in("curves_K.tsv") using "K":"phi_fit" with lines lw 2 lc rgb col_fit title "Eq. 6, fit", \
        P_phi_of_K(x) with lines lw 1.5 dt 3 lc rgb col_paper title "paper's fit", \
        NaN with lines dt 2 lw 1 lc rgb col_critical title "{/:Italic φ}_c"
    unset arrow; unset label; unset key

    # Inset: phi against J.
    eval inset_bottom_left(0.23, 0.26, L_J, L_phi)
    set logscale x
    set format x "10^{%T}"
    set xrange [JJ_min / 2:JJ_max * 2]
    set xtics logscale_step(JJ_min / 2, JJ_max * 2, 3)
    set yrange [PHI_min - span(PHI_min, phi_hi, 0.06):phi_hi + span(PHI_min, phi_hi, 0.06)]
    set ytics nice_step(PHI_min, phi_hi, 3); set mytics 2
    plot for [j = 1:|famidx_points|] in("points.tsv") \
            using (infam(famidx_points[j]) ? column("J") : NaN):"phi":"J_err":"phi_err" \
            with xyerrorbars pt fampt(famidx_points[j]) ps 0.45 * psf \
            lc rgb famcolor(famidx_points[j])
    eval end_inset
    unset multiplot
    set output
}
