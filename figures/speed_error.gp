# figures/speed_error.gp: the speed-and-error study (issue 8). Error of mu (left) and of phi
# (right) against the cost of a point (wall-clock seconds), log-log, one curve per knob, each
# point labelled with the knob's value. Symbols: |systematic error| (the difference from the
# reference setting), bars: its statistical error. A point whose systematic error is 0 (the
# reference itself) or below a fifth of the smallest statistical error sits, unlabelled, on
# the lower edge.
#   in:  speed_error.tsv (knob value wall_seconds particle_steps mu_err_sys mu_err_stat
#        phi_err_sys phi_err_stat)
#   out: speed_error.pdf, speed_error.png
if (!exists("figdir")) figdir = system("dirname '" . ARG0 . "'")
figname = "speed_error"
load figdir . "/common.gp"

SE = in("speed_error.tsv")
knobs = system("awk -F'\t' '/^[ \t]*#/ || NF == 0 { next } !h { for (c = 1; c <= NF; ++c) " . \
               "if ($c == \"knob\") k = c; h = 1; next } !seen[$k]++ { printf \"%s \", $k }' '" . \
               SE . "'")
n_knobs = words(knobs)
if (n_knobs < 1) { print "speed_error.gp: no knobs in " . SE; exit status 1 }
array knob_color[6] = ["#1a1a1a", "#1f5fd1", "#d7301f", "#159a6a", "#8e44ad", "#c9a100"]
array knob_pt[6] = [7, 5, 9, 13, 11, 15]
kc(i) = knob_color[(i - 1) % 6 + 1]
kp(i) = knob_pt[(i - 1) % 6 + 1]
stats SE using "wall_seconds" nooutput prefix "T"
stats SE using (abs(column("mu_err_sys")) + column("mu_err_stat")) nooutput prefix "EMU"
stats SE using (abs(column("phi_err_sys")) + column("phi_err_stat")) nooutput prefix "EPHI"
stats SE using (column("mu_err_stat") > 0 ? column("mu_err_stat") : NaN) nooutput prefix "SMU"
stats SE using (column("phi_err_stat") > 0 ? column("phi_err_stat") : NaN) nooutput \
    prefix "SPHI"
floor_mu = SMU_min / 5
floor_phi = SPHI_min / 5
at_least(v, lo) = v > lo ? v : lo
page_h_cm = 8.0

# Cost tics: decades over a wide range; 1-3 or 1-2-5 steps over two decades or less.
t_lo = T_min / 1.6
t_hi = T_max * 1.6
cost_tics = ""
mantissas = log10(t_hi / t_lo) <= 1.2 ? "1 2 5" : "1 3"
do for [e = int(floor(log10(t_lo))):int(ceil(log10(t_hi)))] {
    do for [m in mantissas] {
        v = m * 10.0**e
        if (v >= t_lo && v <= t_hi) {
            cost_tics = cost_tics . sprintf("%s\"%g\" %.17g", cost_tics eq "" ? "" : ", ", v, v)
        }
    }
}

do for [fmt in formats] {
    eval begin_figure(fmt)
    set multiplot
    set logscale xy
    set format y "10^{%T}"
    set xrange [t_lo:t_hi]
    if (t_hi / t_lo > 300) {
        set format x "10^{%T}"
        set xtics logscale_step(t_lo, t_hi, 4)
    } else {
        eval "set xtics (" . cost_tics . ")"
    }
    set xlabel "wall-clock time (s)" offset 0, 0.4
    set bmargin at screen 0.17; set tmargin at screen 0.86

    # Left: mu.
    set lmargin at screen 0.125; set rmargin at screen 0.475
    set yrange [floor_mu:EMU_max * 2]
    set label 96 "error of " . L_mu at screen 0.025, 0.515 center rotate
    plot for [i = 1:n_knobs] SE \
            using (strcol("knob") eq word(knobs, i) ? column("wall_seconds") : NaN): \
                  (at_least(abs(column("mu_err_sys")), floor_mu)):(column("mu_err_stat")) \
            with yerrorlines pt kp(i) lc rgb kc(i) lw 1.2, \
        for [i = 1:n_knobs] SE \
            using (strcol("knob") eq word(knobs, i) ? column("wall_seconds") : NaN): \
                  (abs(column("mu_err_sys")) > floor_mu ? abs(column("mu_err_sys")) : NaN): \
                  (strcol("value")) \
            with labels left offset 0.4, 0.7 font ",6.5" tc rgb kc(i) noenhanced
    unset label 96

    # Right: phi, with the key.
    set lmargin at screen 0.625; set rmargin at screen 0.975
    set yrange [floor_phi:EPHI_max * 2]
    set label 96 "error of " . L_phi at screen 0.525, 0.515 center rotate
    plot for [i = 1:n_knobs] SE \
            using (strcol("knob") eq word(knobs, i) ? column("wall_seconds") : NaN): \
                  (at_least(abs(column("phi_err_sys")), floor_phi)):(column("phi_err_stat")) \
            with yerrorlines pt kp(i) lc rgb kc(i) lw 1.2, \
        for [i = 1:n_knobs] SE \
            using (strcol("knob") eq word(knobs, i) ? column("wall_seconds") : NaN): \
                  (abs(column("phi_err_sys")) > floor_phi ? abs(column("phi_err_sys")) : NaN): \
                  (strcol("value")) \
            with labels left offset 0.4, 0.7 font ",6.5" tc rgb kc(i) noenhanced
    unset label 96

    # The key, one row across the page above the panels (an empty plot that holds only it).
    set lmargin at screen 0.02; set rmargin at screen 0.98
    set bmargin at screen 0.90; set tmargin at screen 0.995
    unset border; unset tics; unset xlabel; unset ylabel
    unset logscale
    set xrange [0:1]; set yrange [0:1]
    set key center center horizontal reverse Left samplen 1.2 spacing 0.9 font ",7"
    plot for [i = 1:n_knobs] NaN with linespoints pt kp(i) lc rgb kc(i) lw 1.2 \
        title word(knobs, i) noenhanced
    unset multiplot
    set output
}
