# figures/paper_reference.gp: the constants printed in Trulsson, Andreotti & Claudin,
# PRL 109, 118305 (2012), for reference lines only (grey, labelled "paper"). They never enter
# a fit; figures/make_report.py holds the same values for the report's comparison table.
P_alpha = 0.635
P_phi_c = 0.8139
P_b = 0.412
P_mu_c = 0.277
P_mu_F = 0.85
P_sqrt_K0 = 0.29
P_phi_of_K(K) = P_phi_c - P_b * sqrt(K)
P_mu_of_K(K) = P_mu_c + (P_mu_F - P_mu_c) / (1.0 + P_sqrt_K0 / sqrt(K))
P_mu_of_phi(phi) = phi < P_phi_c ? \
    P_mu_c + (P_mu_F - P_mu_c) * (P_phi_c - phi) / (P_phi_c - phi + P_b * P_sqrt_K0) : NaN
