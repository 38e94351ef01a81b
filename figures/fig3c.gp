# figures/fig3c.gp: Fig. 3c of PRL 109, 118305. f_tau = mu/K against phi, log y, one colour
# per I/J family (K = J + alpha I^2 with the global fit's alpha); solid: f_tau = mu(K)/K along
# Eqs. 6-7 of the global fit; dashed: phi_c; dotted grey: the same with the paper's constants.
# Inset (top left, above the rising curve): f_p = 1/K, likewise.
#   in:  points.tsv (densus_export), curves_phi.tsv, constants.tsv (densus_fit)
#   out: fig3c.pdf, fig3c.png
if (!exists("figdir")) figdir = system("dirname '" . ARG0 . "'")
figname = "fig3c"
load figdir . "/common.gp"
load figdir . "/families.gp"
load figdir . "/constants.gp"
load figdir . "/paper_reference.gp"
load figdir . "/rheology_points.gp"

stats in("points.tsv") using "phi" nooutput prefix "PHI"
stats in("points.tsv") using (f_tau(0)) nooutput prefix "FT"
stats in("points.tsv") using (f_p(0)) nooutput prefix "FP"
phi_hi = max(PHI_max, C_phi_c)
P_K_of_phi(phi) = phi < P_phi_c ? ((P_phi_c - phi) / P_b)**2 : NaN
P_f_tau(phi) = P_mu_of_K(P_K_of_phi(phi)) / P_K_of_phi(phi)
P_f_p(phi) = 1.0 / P_K_of_phi(phi)

do for [fmt in formats] {
    eval begin_figure(fmt)
    set multiplot

    eval main_panel(L_phi, L_ftau)
    set logscale y
    set format y "10^{%T}"
    set xrange [PHI_min - span(PHI_min, phi_hi, 0.05):phi_hi + span(PHI_min, phi_hi, 0.04)]
    set yrange [FT_min / 3:FT_max * 10.0**(0.9 * log10(FT_max / FT_min))]
    eval key_right(L_IJ)
    set arrow 1 from C_phi_c, graph 0 to C_phi_c, graph 1 nohead dt 2 lw 1 lc rgb col_critical
    set label 1 "{/:Italic φ}_c" at C_phi_c, graph 0.05 right offset -0.4, 0 tc rgb col_critical
    plot for [j = 1:|famidx_points|] in("points.tsv") \
            using (infam(famidx_points[j]) ? column("phi") : NaN):(f_tau(0)):"phi_err": \
                  (f_tau_err(0)) \
            with xyerrorbars pt fampt(famidx_points[j]) lc rgb famcolor(famidx_points[j]), \
        for [i = 1:|famidx_points|] NaN with points pt fampt(famidx_points[i]) \
            lc rgb famcolor(famidx_points[i]) title famlabel(fam[famidx_points[i]]), \
        in("curves_phi.tsv") using "phi":"f_tau_eq67" with lines lw 2 lc rgb col_fit \
            title "Eqs. 6–7, fit", \
        P_f_tau(x) with lines lw 1.5 dt 3 lc rgb col_paper title "paper's fit", \
        NaN with lines dt 2 lw 1 lc rgb col_critical title "{/:Italic φ}_c"
    unset arrow; unset label; unset key

    # Inset: f_p = 1/K.
    eval inset_top_left(0.23, 0.26, L_phi, L_fp)
    set logscale y
    set format y "10^{%T}"
    set ytics logscale_step(FP_min / 3, FP_max * 3, 3)
    set xtics nice_step(PHI_min, phi_hi, 2.5); set mxtics 2
    set xrange [PHI_min - span(PHI_min, phi_hi, 0.05):phi_hi + span(PHI_min, phi_hi, 0.04)]
    set yrange [FP_min / 3:FP_max * 3]
    set arrow 1 from C_phi_c, graph 0 to C_phi_c, graph 1 nohead dt 2 lw 1 lc rgb col_critical
    plot for [j = 1:|famidx_points|] in("points.tsv") \
            using (infam(famidx_points[j]) ? column("phi") : NaN):(f_p(0)):"phi_err":(f_p_err(0)) \
            with xyerrorbars pt fampt(famidx_points[j]) ps 0.45 * psf \
            lc rgb famcolor(famidx_points[j]), \
        in("curves_phi.tsv") using "phi":"f_p_eq67" with lines lw 1.5 lc rgb col_fit, \
        P_f_p(x) with lines lw 1.2 dt 3 lc rgb col_paper
    eval end_inset
    unset multiplot
    set output
}
