# figures/common.gp: loaded first by every figure script (after it has set figdir).
#
# A figure script is called as
#   gnuplot -e "indir='RESULTS'; outdir='OUT'" figures/figN.gp
# and writes OUT/figN.pdf and OUT/figN.png. It reads only tables in RESULTS (the formats are
# listed in figures/README.md); figures/make_figures.sh checks them before calling it.
#
# Defined here:
#   begin_figure(fmt)       string to eval at the top of each pass: reset, terminal, output,
#                           datafile settings (eval begin_figure("pdf"))
#   formats                 "pdf png": each script draws once per format
#   psf                     point-size factor of the current format (for explicit "ps")
#   main_panel(xl, yl)      string to eval: margins and axis labels of the main panel
#   key_right(title)        string to eval: the family key outside the main panel, on the right
#   in(name)                indir/name
#   infam(i)                true when the current row's I_over_J belongs to family i
#   L_*                     axis labels, dimensionless quantities named as in the paper

if (!exists("indir") || !exists("outdir")) {
    print "usage: gnuplot -e \"indir='RESULTS'; outdir='OUT'\" figures/<figure>.gp"
    exit status 2
}


formats = "pdf png"
in(name) = indir . "/" . name
load figdir . "/palette.gp"

# Sizes: the PDF is a 14 cm x 9 cm vector page; the PNG is the same page scaled by png_scale
# (about 215 dpi): fonts, lines and symbols scale together, so the two look alike.
png_scale = 3.0
page_w_cm = 14.0
page_h_cm = 9.0
# (The page size may be changed by a script before its first begin_figure.)
pdf_term(w, h) = sprintf("set terminal pdfcairo enhanced color size %gcm,%gcm " . \
                         "font 'DejaVu Sans,9' linewidth 1.2 rounded", w, h)
png_term(w, h) = sprintf("set terminal pngcairo enhanced color size %d,%d " . \
                         "font 'DejaVu Sans,9' fontscale %g linewidth %g rounded", \
                         int(w / 2.54 * 72 * png_scale), int(h / 2.54 * 72 * png_scale), \
                         png_scale, 1.2 * png_scale)
settings = "set encoding utf8; set datafile separator '\t'; set datafile columnheaders; " . \
           "set style fill solid 1.0 noborder; set bars small; set key noautotitle; " . \
           "set tics scale 0.8; set mxtics; set mytics"
eval settings
begin_figure(fmt) = "reset; " . \
    (fmt eq "pdf" ? pdf_term(page_w_cm, page_h_cm) : png_term(page_w_cm, page_h_cm)) . \
    "; " . settings . \
                    sprintf("; psf = %g; set pointsize %g", fmt eq "pdf" ? 1.0 : png_scale, \
                            0.55 * (fmt eq "pdf" ? 1.0 : png_scale)) . \
                    "; set output '" . outdir . "/" . figname . "." . fmt . "'"

# The I/J families (figures/families.gp) and the fitted constants (figures/constants.gp) are
# loaded by the scripts that need them.
famtol = 1e-3
infam(i) = abs(column("I_over_J") - fam[i]) <= famtol * fam[i]

# Labels (dimensionless; units rho = P^p = d = 1).
L_mu = "{/:Italic μ}"
L_phi = "{/:Italic φ}"
L_K = "{/:Italic K} = {/:Italic J} + {/:Italic α I}^2"
L_J = "{/:Italic J}"
L_I2 = "{/:Italic I}^2"
L_IJ = "{/:Italic I}/{/:Italic J}"
L_ftau = "{/:Italic f}_{/:Italic τ}"
L_fp = "{/:Italic f}_{/:Italic p}"

# Layout shared by the figures: the main panel on the left, the key in the column on its right.
main_l = 0.135
main_r = 0.72
main_b = 0.17
main_t = 0.97
# main_panel(xl, yl): margins and axis labels (the y label at a fixed place, clear of tic
# labels up to five characters wide).
main_panel(xl, yl) = sprintf("set lmargin at screen %g; set rmargin at screen %g; " . \
    "set bmargin at screen %g; set tmargin at screen %g; " . \
    "set xlabel '%s' offset 0, 0.4; unset ylabel; " . \
    "set label 96 '%s' at screen 0.025, %g center rotate", \
    main_l, main_r, main_b, main_t, xl, yl, (main_b + main_t) / 2)
key_right(title) = sprintf("set key at screen %g, screen %g", main_r + 0.01, main_t) . \
    " top left reverse Left samplen 1.0 spacing 1.1 width -1 font ',8.5' title '" . title . "'"
# An inset whose axes span screen [x0:x1] x [y0:y1], labelled xl and yl, on an opaque white
# card that also holds its tic labels and axis labels (so the card, not the axes, must stay
# clear of the data). The axis labels are placed at fixed distances from the axes, since the
# inset's tic labels are short (at most four characters, set by the scripts). Distances are in
# cm (inset_dx, inset_dy), so they hold for any page size.
inset_dx(cm) = cm / page_w_cm
inset_dy(cm) = cm / page_h_cm
inset_panel(x0, y0, x1, y1, xl, yl) = sprintf("set lmargin at screen %g; " . \
    "set rmargin at screen %g; set bmargin at screen %g; set tmargin at screen %g; " . \
    "set object 99 rectangle from screen %g, %g to screen %g, %g fillcolor rgb 'white' " . \
    "fillstyle solid 1.0 border lc rgb '#bbbbbb' lw 0.5 behind; " . \
    "set tics font ',7.5'; unset xlabel; unset ylabel; " . \
    "set label 97 '%s' at screen %g, %g center font ',8.5'; " . \
    "set label 98 '%s' at screen %g, %g center rotate font ',8.5'", \
    x0, x1, y0, y1, x0 - inset_dx(1.54), y0 - inset_dy(1.17), x1 + inset_dx(0.17), \
    y1 + inset_dy(0.14), xl, (x0 + x1) / 2, y0 - inset_dy(0.88), yl, x0 - inset_dx(1.26), \
    (y0 + y1) / 2)
end_inset = "unset object 99; unset label 97; unset label 98"

# A tic step giving at most n intervals over [lo:hi]: the smallest of 1, 2, 5 or 10 times a
# power of ten that is at least (hi - lo)/n.
# A range of zero width (a single point) counts as a tenth of the value (or 1 at zero).
width(lo, hi) = abs(hi - lo) > 0 ? abs(hi - lo) : (abs(hi) > 0 ? 0.1 * abs(hi) : 1.0)
nice_base(r, n) = 10.0**floor(log10(r / n))
nice_ratio(lo, hi, n) = width(lo, hi) / n / nice_base(width(lo, hi), n) * (1 - 1e-9)
nice_step(lo, hi, n) = (nice_ratio(lo, hi, n) <= 1 ? 1 : nice_ratio(lo, hi, n) <= 2 ? 2 : \
    nice_ratio(lo, hi, n) <= 5 ? 5 : 10) * nice_base(width(lo, hi), n)
# Major tics of a log axis every 10^k decades, k chosen for about n tics over [lo:hi].
logscale_step(lo, hi, n) = 10.0**(ceil(log10(hi / lo) / n) > 1 ? ceil(log10(hi / lo) / n) : 1)
span(lo, hi, f) = f * width(lo, hi)
min(a, b) = a < b ? a : b
max(a, b) = a > b ? a : b
# Insets of axes w x h (screen fractions) in a corner of the main panel, card included.
inset_bottom_left(w, h, xl, yl) = inset_panel(main_l + inset_dx(1.75), main_b + inset_dy(1.30), \
    main_l + inset_dx(1.75) + w, main_b + inset_dy(1.30) + h, xl, yl)
inset_top_left(w, h, xl, yl) = inset_panel(main_l + inset_dx(1.75), main_t - inset_dy(0.27) - h, \
    main_l + inset_dx(1.75) + w, main_t - inset_dy(0.27), xl, yl)
inset_top_right(w, h, xl, yl) = inset_panel(main_r - inset_dx(0.35) - w, \
    main_t - inset_dy(0.27) - h, main_r - inset_dx(0.35), main_t - inset_dy(0.27), xl, yl)
inset_bottom_right(w, h, xl, yl) = inset_panel(main_r - inset_dx(0.35) - w, \
    main_b + inset_dy(1.30), main_r - inset_dx(0.35), main_b + inset_dy(1.30) + h, xl, yl)
