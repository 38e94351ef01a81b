# figures/rheology_points.gp: the quantities of Figs. 3a-c computed from the current row of
# points.tsv, with the fitted alpha (C_alpha, figures/constants.gp). Each function reads its
# row through column(); the argument is unused (a gnuplot function needs one), so they are
# called as K_fit(0) inside "using".
#   K_fit       K = J + alpha I^2
#   K_fit_err   K_fit times the relative error of the run's own K column (K, K_err): the errors
#               of I and J come from the same shear-rate fluctuations, so the relative error of
#               K hardly depends on alpha
#   f_tau       mu / K, with f_tau_err from the errors of mu and K in quadrature
#   f_p         1 / K, with f_p_err from the error of K
#   I2          I^2, with I2_err = 2 I I_err
K_fit(unused) = column("J") + C_alpha * column("I")**2
K_rel_err(unused) = column("K_err") / column("K")
K_fit_err(unused) = K_fit(0) * K_rel_err(0)
f_tau(unused) = column("mu") / K_fit(0)
f_tau_err(unused) = f_tau(0) * sqrt((column("mu_err") / column("mu"))**2 + K_rel_err(0)**2)
f_p(unused) = 1.0 / K_fit(0)
f_p_err(unused) = f_p(0) * K_rel_err(0)
I2(unused) = column("I")**2
I2_err(unused) = 2.0 * column("I") * column("I_err")
