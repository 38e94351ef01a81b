# figures/fig3b.gp: Fig. 3b of PRL 109, 118305. Friction coefficient mu against
# K = J + alpha I^2 (alpha of the global fit), log x, one colour per I/J family; solid: Eq. 7,
# mu = mu_c + (mu_F - mu_c) / (1 + sqrt(K0/K)); dashed: mu_c (K -> 0) and mu_F (K -> infinity);
# dotted grey: Eq. 7 with the paper's constants. Inset (top left, above the increasing curve):
# mu against I^2 alone, which does not collapse.
#   in:  points.tsv (densus_export), curves_K.tsv, constants.tsv (densus_fit)
#   out: fig3b.pdf, fig3b.png
if (!exists("figdir")) figdir = system("dirname '" . ARG0 . "'")
figname = "fig3b"
load figdir . "/common.gp"
load figdir . "/families.gp"
load figdir . "/constants.gp"
load figdir . "/paper_reference.gp"
load figdir . "/rheology_points.gp"

stats in("points.tsv") using (K_fit(0)) nooutput prefix "KK"
stats in("points.tsv") using (I2(0)) nooutput prefix "II"
stats in("points.tsv") using "mu" nooutput prefix "MU"
mu_lo = min(MU_min, C_mu_c)
mu_hi = max(MU_max, C_mu_F)

do for [fmt in formats] {
    eval begin_figure(fmt)
    set multiplot

    eval main_panel(L_K, L_mu)
    set logscale x
    set format x "10^{%T}"
    set xrange [KK_min / 10.0**(0.75 * log10(KK_max / KK_min)):KK_max * 3]
    set yrange [mu_lo - span(mu_lo, mu_hi, 0.06):mu_hi + span(mu_lo, mu_hi, 0.06)]
    eval key_right(L_IJ)
    set arrow 1 from graph 0, first C_mu_c to graph 1, first C_mu_c nohead dt 2 lw 1 \
        lc rgb col_critical
    set arrow 2 from graph 0, first C_mu_F to graph 1, first C_mu_F nohead dt 2 lw 1 \
        lc rgb col_critical
    set label 1 "{/:Italic μ}_c" at graph 0.98, first C_mu_c right offset 0, 0.7 \
        tc rgb col_critical
    set label 2 "{/:Italic μ}_F" at graph 0.72, first C_mu_F center offset 0, -0.8 \
        tc rgb col_critical
    plot for [j = 1:|famidx_points|] in("points.tsv") \
            using (infam(famidx_points[j]) ? K_fit(0) : NaN):"mu":(K_fit_err(0)):"mu_err" \
            with xyerrorbars pt fampt(famidx_points[j]) lc rgb famcolor(famidx_points[j]), \
        for [i = 1:|famidx_points|] NaN with points pt fampt(famidx_points[i]) \
            lc rgb famcolor(famidx_points[i]) title famlabel(fam[famidx_points[i]]), \
        in("curves_K.tsv") using "K":"mu_fit" with lines lw 2 lc rgb col_fit title "Eq. 7, fit", \
        P_mu_of_K(x) with lines lw 1.5 dt 3 lc rgb col_paper title "paper's fit", \
        NaN with lines dt 2 lw 1 lc rgb col_critical title "{/:Italic μ}_c, {/:Italic μ}_F"
    unset arrow; unset label; unset key

    # Inset: mu against I^2.
    eval inset_top_left(0.23, 0.26, L_I2, L_mu)
    set logscale x
    set format x "10^{%T}"
    set xrange [II_min / 2:II_max * 2]
    set xtics logscale_step(II_min / 2, II_max * 2, 3)
    set yrange [mu_lo - span(mu_lo, mu_hi, 0.06):mu_hi + span(mu_lo, mu_hi, 0.06)]
    set ytics nice_step(mu_lo, mu_hi, 3); set mytics 2
    plot for [j = 1:|famidx_points|] in("points.tsv") \
            using (infam(famidx_points[j]) ? I2(0) : NaN):"mu":(I2_err(0)):"mu_err" \
            with xyerrorbars pt fampt(famidx_points[j]) ps 0.45 * psf \
            lc rgb famcolor(famidx_points[j])
    eval end_inset
    unset multiplot
    set output
}
