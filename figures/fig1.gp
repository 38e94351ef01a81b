# figures/fig1.gp: Fig. 1 of PRL 109, 118305, at the fixed phi of the Fig. 1 campaign.
# Main panel: the fractions of the dissipated power, by contacts (Gamma_cont), drag plus
# Archimedes (Gamma_d+A), lubrication (Gamma_lubr) and the fluid viscosity (Gamma_fluid),
# against I/J on a log axis; solid: the fits c_i J/(J + alpha I^2) of the last three (densus_fit
# --dissipation); dashed: 1 minus their sum, what the fits leave to the contacts.
# Insets, in a band above the fractions (which never exceed 1), so that they cover no data:
# a schematic of the cell drawn from a real configuration (grains, the two glued walls, and the
# fluid profile u_f(y) as arrows), and mu against I/J with its error-weighted mean (solid).
#   in:  points_fig1.tsv (densus_export with the frac_* columns), curves_dissipation.tsv
#        (densus_fit), config.tsv (x y radius kind: 0 bulk, 1 bottom wall, 2 top wall),
#        profile.tsv (y u_f)
#   out: fig1.pdf, fig1.png
if (!exists("figdir")) figdir = system("dirname '" . ARG0 . "'")
figname = "fig1"
load figdir . "/common.gp"
page_h_cm = 11.0
main_b = 0.13

P1 = in("points_fig1.tsv")
CURVES = in("curves_dissipation.tsv")
stats P1 using "I_over_J" nooutput prefix "IJ"
stats P1 using "phi" nooutput prefix "PHI"
stats P1 using "mu" nooutput prefix "MU"
# Error-weighted mean of mu and its standard error.
stats P1 using (column("mu") / column("mu_err")**2) nooutput prefix "WMU"
stats P1 using (1.0 / column("mu_err")**2) nooutput prefix "W"
mu_mean = WMU_sum / W_sum
mu_mean_err = 1.0 / sqrt(W_sum)

# The schematic: the cell's extent from the grains, and the profile's scale.
CONFIG = in("config.tsv")
PROFILE = in("profile.tsv")
stats CONFIG using (column("x") - column("radius")) nooutput prefix "XL"
stats CONFIG using (column("x") + column("radius")) nooutput prefix "XR"
stats CONFIG using (column("y") - column("radius")) nooutput prefix "YB"
stats CONFIG using (column("y") + column("radius")) nooutput prefix "YT"
stats PROFILE using (abs(column("u_f"))) nooutput prefix "UF"
cell_x0 = XL_min; cell_x1 = XR_max; cell_y0 = YB_min; cell_y1 = YT_max
cell_xc = 0.5 * (cell_x0 + cell_x1)
u_scale = UF_max > 0 ? 0.42 * (cell_x1 - cell_x0) / UF_max : 0.0
n_profile = UF_records
arrow_every = n_profile > 12 ? int(n_profile / 10) : 1

# The band above the fractions: y from 0 to y_top, fractions in [0:1].
y_top = 1.75
band_lo = main_b + (main_t - main_b) * 1.07 / y_top  # screen y of the band's bottom

do for [fmt in formats] {
    eval begin_figure(fmt)
    set multiplot

    eval main_panel(L_IJ, "fraction of dissipated power")
    set label 96 at screen 0.03, 0.5 * (main_b + band_lo)
    set logscale x
    set format x "10^{%T}"
    set xrange [IJ_min / 3:IJ_max * 3]
    set yrange [0:y_top]
    set ytics 0, 0.2, 1
    set mytics 2
    set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead lw 0.6 lc rgb "#bbbbbb"
    eval key_right(sprintf("{/:Italic φ} ≈ %.3f", PHI_mean))
    plot P1 using "I_over_J":"frac_contacts":"frac_contacts_err" with yerrorbars pt 7 \
            lc rgb col_contacts title "{/:Italic Γ}_{cont}", \
        P1 using "I_over_J":"frac_drag":"frac_drag_err" with yerrorbars pt 5 \
            lc rgb col_drag title "{/:Italic Γ}_{d+A}", \
        P1 using "I_over_J":"frac_lubrication":"frac_lubrication_err" with yerrorbars pt 9 \
            lc rgb col_lubrication title "{/:Italic Γ}_{lubr}", \
        P1 using "I_over_J":"frac_fluid":"frac_fluid_err" with yerrorbars pt 13 \
            lc rgb col_fluid title "{/:Italic Γ}_{fluid}", \
        CURVES using "I_over_J":"frac_drag_fit" with lines lw 1.8 lc rgb col_drag, \
        CURVES using "I_over_J":"frac_lubrication_fit" with lines lw 1.8 lc rgb col_lubrication, \
        CURVES using "I_over_J":"frac_fluid_fit" with lines lw 1.8 lc rgb col_fluid, \
        CURVES using "I_over_J": \
            (1.0 - column("frac_drag_fit") - column("frac_lubrication_fit") - \
             column("frac_fluid_fit")) with lines lw 1.5 dt 2 lc rgb col_contacts, \
        NaN with lines lw 1.8 lc rgb "#444444" \
            title "{/:Italic c_i J}/({/:Italic J} + {/:Italic αI}^2)", \
        NaN with lines lw 1.5 dt 2 lc rgb col_contacts title "1 − Σ fits"
    unset arrow; unset label; unset key

    # Inset: mu against I/J, with its weighted mean (right half of the band).
    eval inset_panel(main_l + 0.385, band_lo + inset_dy(1.25), main_r - inset_dx(0.3), \
        main_t - inset_dy(0.25), L_IJ, L_mu)
    set logscale x
    set format x "10^{%T}"
    set xrange [IJ_min / 3:IJ_max * 3]
    set xtics logscale_step(IJ_min / 3, IJ_max * 3, 3)
    set yrange [0:1.35 * MU_max]
    set ytics nice_step(0, 1.35 * MU_max, 3); set mytics 2
    set label 5 sprintf("⟨{/:Italic μ}⟩ = %.3f", mu_mean) at graph 0.55, graph 0.2 center \
        font ",7.5"
    plot P1 using "I_over_J":"mu":"mu_err" with yerrorbars pt 7 ps 0.4 * psf lc rgb "#333333", \
        mu_mean with lines lw 1.5 lc rgb col_fit
    eval end_inset
    unset label 5

    # Inset: schematic of the cell (left half of the band), equal scales on x and y.
    sch_x0 = main_l + inset_dx(0.3); sch_x1 = main_l + 0.255
    sch_y0 = band_lo + inset_dy(0.1); sch_y1 = main_t - inset_dy(0.2)
    set lmargin at screen sch_x0; set rmargin at screen sch_x1
    set bmargin at screen sch_y0; set tmargin at screen sch_y1
    unset logscale x
    unset xtics; unset ytics; unset mxtics; unset mytics
    unset border
    set format x "% h"
    # Axis lengths in cm, then ranges so that one unit is the same length on both axes.
    sch_w_cm = (sch_x1 - sch_x0) * page_w_cm
    sch_h_cm = (sch_y1 - sch_y0) * page_h_cm
    sch_scale = max((cell_x1 - cell_x0) / sch_w_cm, (cell_y1 - cell_y0) / sch_h_cm) * 1.04
    sch_yc = 0.5 * (cell_y0 + cell_y1)
    set xrange [cell_xc - 0.5 * sch_scale * sch_w_cm:cell_xc + 0.5 * sch_scale * sch_w_cm]
    set yrange [sch_yc - 0.5 * sch_scale * sch_h_cm:sch_yc + 0.5 * sch_scale * sch_h_cm]
    set style fill solid 1.0 border lc rgb "#7a7a7a"
    set object 98 rectangle from cell_x0, cell_y0 to cell_x1, cell_y1 \
        fillcolor rgb "white" fillstyle solid 1.0 border lc rgb "#bbbbbb" lw 0.5 behind
    set label 6 "{/:Italic u}_f({/:Italic y})" at cell_xc + u_scale * UF_max, cell_y1 \
        left offset 0.3, -0.9 font ",7.5" tc rgb "#c0392b" front
    plot CONFIG using "x":"y":"radius":(column("kind") == 0 ? 0xd9e2ef : 0x6b6b6b) \
            with circles lc rgb variable lw 0.3, \
        PROFILE using (cell_xc):"y":(u_scale * column("u_f")):(0) every arrow_every \
            with vectors head filled size screen 0.008, 20 lw 1.0 lc rgb "#c0392b", \
        PROFILE using (cell_xc + u_scale * column("u_f")):"y" with lines lw 1.2 \
            lc rgb "#c0392b", \
        PROFILE using (cell_xc):"y" with lines lw 0.8 lc rgb "#c0392b"
    unset object 98
    unset multiplot
    set output
}
