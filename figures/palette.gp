# figures/palette.gp: one colour and one symbol per I/J family, the same in every figure.
#
# Families are numbered 1..nfam in increasing I/J (figures/families.sh). Family i takes the
# colour at t = (i-1)/(nfam-1) on a fixed ramp from deep blue (viscous, small I/J) to dark red
# (inertial, large I/J), so neighbouring families stay distinguishable for any nfam, and a
# symbol cycling over five filled shapes, so the families can be told apart in grey as well.
#   famcolor(i)   "#rrggbb" of family i
#   fampt(i)      point type of family i (filled); fampt_open(i) the open version
#   famlabel(v)   key text for I/J = v: "10^{n}" for a power of ten, "a×10^{n}" when large

array ramp_r[9] = [ 44,  31,  20,  21, 106, 201, 240, 215, 107]
array ramp_g[9] = [ 26,  95, 150, 154, 170, 161, 124,  48,  15]
array ramp_b[9] = [140, 209, 200, 106,  30,   0,  18,  31,  58]
ramp_k(t) = (t >= 1.0) ? 8 : int(t * 8) + 1
ramp_f(t) = (t >= 1.0) ? 1.0 : t * 8 - int(t * 8)
ramp_c(a, b, t) = int(a + (b - a) * t + 0.5)
ramp_rgb(t) = sprintf("#%02x%02x%02x", \
    ramp_c(ramp_r[ramp_k(t)], ramp_r[ramp_k(t) + 1], ramp_f(t)), \
    ramp_c(ramp_g[ramp_k(t)], ramp_g[ramp_k(t) + 1], ramp_f(t)), \
    ramp_c(ramp_b[ramp_k(t)], ramp_b[ramp_k(t) + 1], ramp_f(t)))
famcolor(i) = ramp_rgb(nfam > 1 ? (i - 1.0) / (nfam - 1.0) : 0.0)

array fam_pt_filled[5] = [7, 5, 9, 11, 13]
array fam_pt_empty[5] = [6, 4, 8, 10, 12]
fampt(i) = fam_pt_filled[(i - 1) % 5 + 1]
fampt_open(i) = fam_pt_empty[(i - 1) % 5 + 1]

is_pow10(v) = abs(log10(v) - floor(log10(v) + 0.5)) < 1e-9
dec(v) = int(floor(log10(v) + 1e-9))
famlabel(v) = is_pow10(v) ? sprintf("10^{%d}", int(floor(log10(v) + 0.5))) : \
    (v >= 1e4 || v < 1e-2) ? sprintf("%.3g×10^{%d}", v / 10.0**dec(v), dec(v)) : sprintf("%.4g", v)

# Colours of the four dissipation channels (Fig. 1) and of the fits and reference lines.
col_contacts = "#1a1a1a"
col_drag = "#1f5fd1"
col_lubrication = "#159a6a"
col_fluid = "#f07c12"
col_fit = "#000000"
col_critical = "#555555"
col_paper = "#9a9a9a"
