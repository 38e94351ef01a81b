# figures/speed_error.gp: the speed-and-error study (issue 8). One column of panels per point
# (in the table's order, viscous to jamming), error of mu (top) and of phi (bottom) against the
# cost of a run (wall-clock seconds), log-log, one colour per knob, each run labelled with the
# knob's value. Symbols: |difference from the point's reference| with its statistical error
# (bars); filled when the difference exceeds 2 sigma (a systematic error), open otherwise, a
# cross when the run or its reference is not steady (band pressure off the wall load). The
# reference itself is drawn at its own statistical error. A difference below a fifth of the
# smallest statistical error sits on the lower edge. Dashed: the paper tier's targets
# (mu_err 0.005, phi_err 0.001).
#   in:  speed_error.tsv (point knob value wall_seconds particle_steps mu_err_sys mu_err_stat
#        phi_err_sys phi_err_stat mu_verdict phi_verdict)
#   out: speed_error.pdf, speed_error.png
if (!exists("figdir")) figdir = system("dirname '" . ARG0 . "'")
figname = "speed_error"
load figdir . "/common.gp"

SE = in("speed_error.tsv")
# distinct values of a column, in order of first appearance
distinct(col) = system("awk -F'\t' '/^[ \t]*#/ || NF == 0 { next } !h { for (c = 1; c <= NF; ++c) " . \
               "if ($c == \"" . col . "\") k = c; h = 1; next } !seen[$k]++ { printf \"%s \", $k }' '" . \
               SE . "'")
knobs = distinct("knob")
points = distinct("point")
n_knobs = words(knobs)
n_points = words(points)
if (n_knobs < 1 || n_points < 1) { print "speed_error.gp: no runs in " . SE; exit status 1 }
array knob_color[8] = ["#1a1a1a", "#1f5fd1", "#d7301f", "#159a6a", "#8e44ad", "#c9a100", \
                       "#e67e22", "#17becf"]
array knob_pt[8] = [7, 5, 9, 13, 11, 15, 5, 9]
kc(i) = knob_color[(i - 1) % 8 + 1]
kp(i) = knob_pt[(i - 1) % 8 + 1]
stats SE using "wall_seconds" nooutput prefix "T"
stats SE using (abs(column("mu_err_sys")) + column("mu_err_stat")) nooutput prefix "EMU"
stats SE using (abs(column("phi_err_sys")) + column("phi_err_stat")) nooutput prefix "EPHI"
stats SE using (column("mu_err_stat") > 0 ? column("mu_err_stat") : NaN) nooutput prefix "SMU"
stats SE using (column("phi_err_stat") > 0 ? column("phi_err_stat") : NaN) nooutput \
    prefix "SPHI"
target_mu = 0.005
target_phi = 0.001
floor_mu = min(SMU_min, target_mu) / 5
floor_phi = min(SPHI_min, target_phi) / 5
at_least(v, lo) = v > lo ? v : lo
page_w_cm = n_points > 2 ? 18.0 : 14.0
page_h_cm = 10.0

# Cost tics: decades over a wide range; 1-3 or 1-2-5 steps over two decades or less.
t_lo = T_min / 1.6
t_hi = T_max * 1.6
cost_tics = ""
blank_tics = ""
mantissas = log10(t_hi / t_lo) <= 1.2 ? "1 2 5" : "1 3"
do for [e = int(floor(log10(t_lo))):int(ceil(log10(t_hi)))] {
    do for [m in mantissas] {
        v = m * 10.0**e
        if (v >= t_lo && v <= t_hi) {
            cost_tics = cost_tics . sprintf("%s\"%g\" %.17g", cost_tics eq "" ? "" : ", ", v, v)
            blank_tics = blank_tics . sprintf("%s\"\" %.17g", blank_tics eq "" ? "" : ", ", v)
        }
    }
}

# Panel geometry (screen fractions): n_points columns between x0 and x1, two rows.
px0 = n_points > 2 ? 0.105 : 0.12
px1 = 0.985
pgap = 0.035
pw = (px1 - px0 - (n_points - 1) * pgap) / n_points
row_b = 0.12; row_m = 0.475; row_t = 0.78
row_gap = 0.035
here(p) = strcol("point") eq word(points, p)
of(p, i) = here(p) && strcol("knob") eq word(knobs, i)
ref_row(dummy) = strcol("knob") eq "reference"
yval(qs, fl) = ref_row(0) ? column(qs . "_err_stat") : at_least(abs(column(qs . "_err_sys")), fl)
ybar(qs) = ref_row(0) ? 0 : column(qs . "_err_stat")
steady(v) = strcol(v) ne "unsteady"
sys(v) = strcol(v) eq "sys"

do for [fmt in formats] {
    eval begin_figure(fmt)
    set multiplot
    set logscale xy
    set xrange [t_lo:t_hi]
    wide = t_hi / t_lo > 300
    if (wide) { set xtics logscale_step(t_lo, t_hi, 4) }
    set format y "10^{%T}"
    set label 95 "wall-clock time of the run (s)" at screen (px0 + px1) / 2, 0.035 center
    set label 96 "error of " . L_mu at screen 0.015, (row_m + row_gap / 2 + row_t) / 2 \
        center rotate
    set label 97 "error of " . L_phi at screen 0.015, (row_b + row_m - row_gap / 2) / 2 \
        center rotate
    do for [p = 1:n_points] {
        set lmargin at screen px0 + (p - 1) * (pw + pgap)
        set rmargin at screen px0 + (p - 1) * (pw + pgap) + pw
        do for [q = 1:2] {
            qs = q == 1 ? "mu" : "phi"
            fl = q == 1 ? floor_mu : floor_phi
            tg = q == 1 ? target_mu : target_phi
            emax = q == 1 ? EMU_max : EPHI_max
            if (q == 1) {
                set bmargin at screen row_m + row_gap / 2; set tmargin at screen row_t
                if (wide) { set format x "" } else { eval "set xtics (" . blank_tics . ")" }
                set title word(points, p) noenhanced font ",8" offset 0, -0.6
            } else {
                set bmargin at screen row_b; set tmargin at screen row_m - row_gap / 2
                if (wide) { set format x "10^{%T}" } else { eval "set xtics (" . cost_tics . ")" }
                unset title
            }
            if (p > 1) { set format y "" } else { set format y "10^{%T}" }
            set yrange [fl:emax * 2]
            set arrow 90 from graph 0, first tg to graph 1, first tg nohead dt 2 \
                lc rgb "#888888" lw 0.8 back
            plot for [i = 1:n_knobs] SE \
                    using (of(p, i) && steady(qs . "_verdict") ? column("wall_seconds") : NaN): \
                          (yval(qs, fl)):(ybar(qs)) \
                    with yerrorlines pt kp(i) - 1 lc rgb kc(i) lw 1.0, \
                for [i = 1:n_knobs] SE \
                    using (of(p, i) && sys(qs . "_verdict") ? column("wall_seconds") : NaN): \
                          (abs(column(qs . "_err_sys"))) \
                    with points pt kp(i) lc rgb kc(i), \
                for [i = 1:n_knobs] SE \
                    using (of(p, i) && !steady(qs . "_verdict") ? column("wall_seconds") : NaN): \
                          (at_least(abs(column(qs . "_err_sys")), fl)) \
                    with points pt 2 ps 1.3 * psf lc rgb kc(i), \
                for [i = 1:n_knobs] SE \
                    using (of(p, i) && abs(column(qs . "_err_sys")) > fl ? \
                           column("wall_seconds") : NaN): \
                          (abs(column(qs . "_err_sys"))):(strcol("value")) \
                    with labels left offset 0.3, 0.55 font ",5" tc rgb kc(i) noenhanced
            unset arrow 90
        }
    }
    unset label 95; unset label 96; unset label 97; unset title

    # The key, one row across the page above the panels (an empty plot that holds only it).
    set lmargin at screen 0.02; set rmargin at screen 0.98
    set bmargin at screen 0.86; set tmargin at screen 0.995
    unset border; unset tics; unset xlabel; unset ylabel
    unset logscale
    set xrange [0:1]; set yrange [0:1]
    set key center center horizontal reverse Left samplen 1.2 spacing 0.9 font ",7" \
        maxcols 5 maxrows 2
    plot for [i = 1:n_knobs] NaN with linespoints pt kp(i) lc rgb kc(i) lw 1.0 \
        title word(knobs, i) noenhanced, \
        NaN with points pt 2 lc rgb "#555555" title "not steady", \
        NaN with lines dt 2 lc rgb "#888888" title "paper-tier target"
    unset multiplot
    set output
}
