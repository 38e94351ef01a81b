#!/usr/bin/env python3
"""Writes SYNTHETIC inputs for figures/make_figures.sh into a directory (tests only).

    synthetic_inputs.py OUTDIR [--campaign-only] [--seed N]

Every table is made from arbitrary constants (below) plus Gaussian noise. None of it is a
simulation result, and the constants are deliberately NOT the paper's values. Each file starts
with a '# SYNTHETIC' comment line, and meta.tsv says tier 'synthetic', so a report made from
these files says so at the top.

The formats are the pipeline's contract:
  points.tsv, points_mu0.tsv, points_fig1.tsv   densus_export (engine/app/densus_export.cpp);
                                                points_fig1.tsv adds frac_<x>, frac_<x>_err
  constants.tsv collapse.tsv collapse_families.tsv curves_K.tsv curves_phi.tsv points_K.tsv
  dissipation.tsv curves_dissipation.tsv        densus_fit (analysis/results_tables.cpp,
                                                analysis/curves.cpp)
  config.tsv (x y radius kind), profile.tsv (y u_f), speed_error.tsv, meta.tsv

--campaign-only writes only the campaign-side tables (points*, config, profile, speed_error,
meta), so that the real densus_fit can produce the fit tables from them.
Standard library only.
"""
import argparse
import math
import os
import random
import sys

# Arbitrary constants of the synthetic rheology (NOT the paper's).
ALPHA, PHI_C, B, MU_C, MU_F, SQRT_K0 = 1.7, 0.760, 0.33, 0.21, 0.62, 0.18
ALPHA_RUN = 1.0  # the alpha a run would have used for its own K column
FAMILIES = [0.3, 3.0, 30.0, 300.0, 3000.0, 30000.0]
FAMILIES_MU0 = [3.0, 300.0, 1.0e5]
PHI_C0, MU_C0, MU_F0 = 0.705, 0.09, 0.45  # the synthetic "frictionless" set
DISSIPATION_C = {"frac_drag": 0.78, "frac_lubrication": 0.12, "frac_fluid": 0.05}
K_FIG1 = 0.01
TAG = "SYNTHETIC test data from figures/synthetic_inputs.py: arbitrary constants plus noise, " \
      "not simulation results"

POINT_COLUMNS = ["point", "I_over_J"]
for _c in ["I", "J", "K", "stokes", "phi", "mu", "shear_rate", "pressure", "contacts", "sliding"]:
    POINT_COLUMNS += [_c, _c + "_err"]
POINT_COLUMNS += ["alpha", "status", "n_grains", "seed"]


def num(v):
    return "nan" if v != v else repr(float(v))


def write(path, header, rows, notes=()):
    with open(path, "w") as f:
        f.write("# " + TAG + "\n")
        for n in notes:
            f.write("# " + n + "\n")
        f.write("\t".join(header) + "\n")
        for r in rows:
            assert len(r) == len(header), (path, r)
            f.write("\t".join(x if isinstance(x, str) else num(x) for x in r) + "\n")


def log_grid(lo, hi, n):
    return [lo * (hi / lo) ** (k / (n - 1)) for k in range(n)]


def J_of(K, r, alpha=ALPHA):
    """J at given K = J + alpha I^2 and I/J = r."""
    a = alpha * r * r
    return (-1.0 + math.sqrt(1.0 + 4.0 * a * K)) / (2.0 * a)


def mu_of_K(K, mu_c=MU_C, mu_F=MU_F, sqrt_K0=SQRT_K0):
    return mu_c + (mu_F - mu_c) / (1.0 + sqrt_K0 / math.sqrt(K))


def point_row(rng, name, r, K, phi_c, mu_c, mu_F, extra=None):
    J = J_of(K, r)
    I = r * J
    rel = 0.02
    phi_err = rng.uniform(0.0015, 0.004)
    phi = phi_c - B * math.sqrt(K) + rng.gauss(0.0, phi_err)
    mu_true = mu_of_K(K, mu_c, mu_F)
    mu_err = 0.015 * mu_true + 0.003
    mu = mu_true + rng.gauss(0.0, mu_err)
    K_run = J + ALPHA_RUN * I * I
    row = {
        "point": name, "I_over_J": r, "I": I, "I_err": rel * I, "J": J, "J_err": rel * J,
        "K": K_run, "K_err": rel * K_run, "stokes": I * I / J, "stokes_err": 2 * rel * I * I / J,
        "phi": phi, "phi_err": phi_err, "mu": mu, "mu_err": mu_err, "shear_rate": I,
        "shear_rate_err": rel * I, "pressure": 1.0 + rng.gauss(0, 0.002), "pressure_err": 0.002,
        "contacts": 3.2 - 2.0 * math.sqrt(K), "contacts_err": 0.03, "sliding": 0.1,
        "sliding_err": 0.01, "alpha": ALPHA_RUN, "status": "converged", "n_grains": "1000",
        "seed": str(rng.randrange(1, 10**6)),
    }
    if extra:
        row.update(extra)
    return row


def write_points(path, rows, extra_columns=()):
    header = POINT_COLUMNS + list(extra_columns)
    write(path, header, [[r[c] for c in header] for r in rows])


def campaign_points(rng):
    rows = []
    for f, r in enumerate(FAMILIES):
        for k, K in enumerate(log_grid(2e-4, 0.4, 8)):
            K *= math.exp(rng.uniform(-0.3, 0.3))
            rows.append(point_row(rng, f"runs/mu0.4/f{f}_k{k}.h5", r, K, PHI_C, MU_C, MU_F))
    return rows


def campaign_points_mu0(rng):
    rows = []
    for f, r in enumerate(FAMILIES_MU0):
        for k, K in enumerate(log_grid(5e-4, 0.3, 6)):
            rows.append(point_row(rng, f"runs/mu0/f{f}_k{k}.h5", r, K, PHI_C0, MU_C0, MU_F0))
    return rows


def campaign_points_fig1(rng):
    rows = []
    for k, r in enumerate(log_grid(0.05, 2e4, 14)):
        J = J_of(K_FIG1, r)
        St = r * r * J
        fr = {}
        rest = 1.0
        for name, c in DISSIPATION_C.items():
            err = 0.004 + 0.02 * c / (1 + ALPHA * St)
            fr[name] = max(c / (1.0 + ALPHA * St) + rng.gauss(0, err), 1e-4)
            fr[name + "_err"] = err
            rest -= fr[name]
        fr["frac_contacts"], fr["frac_contacts_err"] = rest, 0.015
        rows.append(point_row(rng, f"runs/fig1/p{k}.h5", r, K_FIG1, PHI_C, MU_C, MU_F, fr))
    return rows


def config_and_profile(rng, d):
    """A jittered, polydisperse pack between two glued grain layers (a picture, not physics)."""
    L, H = 24.0, 22.0
    rows = []
    for kind, y0 in ((1, 0.0), (2, H)):
        x = 0.0
        while x < L:
            rad = rng.uniform(0.25, 0.75)
            rows.append([x + rad, y0 + rng.uniform(-0.1, 0.1), rad, str(kind)])
            x += 2 * rad
    y = 1.0
    while y < H - 0.8:
        x = rng.uniform(0, 0.5)
        while x < L - 0.6:
            rad = rng.uniform(0.25, 0.75)
            rows.append([x + rad, y + rng.uniform(-0.15, 0.15), rad, "0"])
            x += 2 * rad + rng.uniform(0.0, 0.15)
        y += 0.95
    write(os.path.join(d, "config.tsv"), ["x", "y", "radius", "kind"], rows)
    prof = [[yy, (yy / H - 0.5) * 2.0 + 0.3 * math.sin(2 * math.pi * yy / H)]
            for yy in (H * k / 40 for k in range(41))]
    write(os.path.join(d, "profile.tsv"), ["y", "u_f"], prof)


def speed_error(rng, d):
    """Per knob: cost grows and the systematic error (against the most expensive setting, the
    reference, whose own systematic error is 0) shrinks."""
    rows = []
    for knob, values, cost0, err0 in (("dt", ["0.4", "0.2", "0.1", "0.05"], 20.0, 0.02),
                                      ("k_n", ["1e3", "3e3", "1e4", "3e4"], 15.0, 0.01),
                                      ("n_grains", ["250", "500", "1000", "2000"], 8.0, 0.03),
                                      ("run_length", ["200", "500", "1000", "2000"], 10.0, 0.0)):
        n = len(values)
        for k, v in enumerate(values):
            cost = cost0 * 2.2 ** k * (1 + 0.1 * rng.random())
            stat = 0.01 / math.sqrt(cost / cost0)
            sys_mu = 0.0 if k == n - 1 else err0 * 0.4 ** k + rng.gauss(0, 0.2 * stat)
            verdict = ("ok" if k == n - 1 or abs(sys_mu) <= 2 * stat else "sys") if k else \
                "unsteady"
            for point in ("I/J=1000,I=0.1", "I/J=0.1,I=0.01"):
                rows.append([point, knob, v, cost, cost * 4e5, sys_mu, stat, 0.3 * sys_mu,
                             0.3 * stat, verdict, verdict])
    write(os.path.join(d, "speed_error.tsv"),
          ["point", "knob", "value", "wall_seconds", "particle_steps", "mu_err_sys",
           "mu_err_stat", "phi_err_sys", "phi_err_stat", "mu_verdict", "phi_verdict"], rows)


def fit_tables(rng, d, pts):
    """Tables in densus_fit's formats, from the synthetic constants (no fit is done)."""
    note = ["densus_fit SYNTHETIC from points.tsv"]
    c = {"alpha": (ALPHA * 1.02, 0.03), "phi_c": (PHI_C + 0.0004, 0.0005), "b": (B, 0.005),
         "mu_c": (MU_C - 0.002, 0.002), "mu_F": (MU_F + 0.01, 0.012), "sqrt_K0": (SQRT_K0, 0.01)}
    n = len(pts)
    rows = [[k, v, e] for k, (v, e) in c.items()]
    rows += [["chi2", 2 * n * 1.1, 0], ["dof", 2 * n - 6, 0], ["chi2_red", 1.1, 0.13],
             ["n_data", 2 * n, 0], ["covariance_scale", 1.1, 0], ["n_points", n, 0],
             ["eq8_phi_c_fixed", c["phi_c"][0], 0], ["eq8_mu_c", MU_C, 0.002],
             ["eq8_mu_F", MU_F, 0.015], ["eq8_b_sqrt_K0", B * SQRT_K0, 0.003]]
    diagnostics = lambda p, m: [[p + "chi2", 0.9 * (n - m), 0], [p + "dof", n - m, 0],
                                [p + "chi2_red", 0.9, math.sqrt(2 / (n - m))], [p + "n_data", n, 0],
                                [p + "covariance_scale", 1, 0]]
    rows += diagnostics("eq8_", 3)
    for f in ("f_tau", "f_p"):
        rows += [[f + "_A", 0.1, 0.01], [f + "_n", 2.04, 0.05],
                 [f + "_phi_c_fixed", c["phi_c"][0], 0]] + diagnostics(f + "_", 2)
    write(os.path.join(d, "constants.tsv"), ["name", "value", "stderr"], rows, note)

    verdict = "PASS: (a) spread between families at equal K chi2_red = 1.2 over 30 dof <= 2; " \
              "(b) chi2_red(K) = 1.1 <= 3; (c) chi2_red(K) / min(chi2_red(J) = 40, " \
              "chi2_red(I) = 90) = 0.0275 <= 0.5"
    col = [["pass", 1], ["chi2_red_K", 1.1], ["chi2_red_J_only", 40.0], ["chi2_red_I_only", 90.0],
           ["dof_K", 2 * n - 6], ["dof_J_only", 2 * n - 5], ["dof_I_only", 2 * n - 5],
           ["spread_chi2", 36.0], ["spread_dof", 30], ["spread_chi2_red", 1.2],
           ["n_families", len(FAMILIES)], ["max_spread_chi2_red", 2], ["max_chi2_red", 3],
           ["max_ratio_to_alternatives", 0.5], ["bin_width_decades", 0.25]]
    write(os.path.join(d, "collapse.tsv"), ["name", "value"], col, note + [verdict])
    fam = [[r, "8", 1.0 + 0.1 * k, 0.9 + 0.05 * k, 0.01 * (k - 2), -0.02 * (k - 3),
            -0.0001 * (k - 2), 0.0005 * (k - 3)]
           for k, r in enumerate(FAMILIES)]
    write(os.path.join(d, "collapse_families.tsv"),
          ["I_over_J", "n", "rms_phi", "rms_mu", "mean_phi", "mean_mu", "offset_phi",
           "offset_mu"], fam, note)

    a, pc, b, mc, mf, sk = (c[k][0] for k in ("alpha", "phi_c", "b", "mu_c", "mu_F", "sqrt_K0"))
    Ks = [J + a * I * I for I, J in ((p["I"], p["J"]) for p in pts)]
    write(os.path.join(d, "curves_K.tsv"), ["K", "phi_fit", "mu_fit"],
          [[K, pc - b * math.sqrt(K), mu_of_K(K, mc, mf, sk)]
           for K in log_grid(min(Ks) / 3, max(Ks) * 3, 200)], note)
    phi_lo = min(p["phi"] for p in pts)
    rows = []
    for gap in reversed(log_grid((pc - phi_lo) * 1.2e-3, (pc - phi_lo) * 1.2, 200)):
        phi = pc - gap
        K = (gap / b) ** 2
        m8 = mc + (mf - mc) * gap / (gap + b * sk)
        rows.append([phi, m8, m8, 0.1 * gap ** -2.04, 0.1 * gap ** -2.04, m8 / K, 1 / K])
    write(os.path.join(d, "curves_phi.tsv"),
          ["phi", "mu_eq8", "mu_eq8_direct", "f_tau", "f_p", "f_tau_eq67", "f_p_eq67"], rows, note)
    write(os.path.join(d, "points_K.tsv"),
          ["I_over_J", "I", "J", "K", "phi", "phi_err", "mu", "mu_err", "f_tau", "f_tau_err", "f_p",
           "r_phi", "r_mu"],
          [[p["I_over_J"], p["I"], p["J"], K, p["phi"], p["phi_err"], p["mu"], p["mu_err"],
            p["mu"] / K, p["mu_err"] / K, 1 / K, 0.0, 0.0] for p, K in zip(pts, Ks)], note)

    drows = []
    for name, cv in DISSIPATION_C.items():
        drows += [[name + "_c", cv * 1.01, 0.01], [name + "_alpha_fixed", a, 0],
                  [name + "_chi2", 12.0, 0], [name + "_dof", 13, 0],
                  [name + "_chi2_red", 12.0 / 13, 0.39], [name + "_n_data", 14, 0],
                  [name + "_covariance_scale", 1, 0]]
    write(os.path.join(d, "dissipation.tsv"), ["name", "value", "stderr"], drows, note)
    J1 = [J_of(K_FIG1, r) for r in log_grid(0.05, 2e4, 14)]
    St1 = [r * r * J for r, J in zip(log_grid(0.05, 2e4, 14), J1)]
    rows = []
    for St in log_grid(min(St1) / 3, max(St1) * 3, 200):
        rows.append([St, math.sqrt(St * (1 + a * St) / K_FIG1)] +
                    [cv * 1.01 / (1 + a * St) for cv in DISSIPATION_C.values()])
    write(os.path.join(d, "curves_dissipation.tsv"),
          ["St", "I_over_J"] + [k + "_fit" for k in DISSIPATION_C], rows,
          note + [f"I_over_J at fixed K = {K_FIG1} (geometric mean K of the points, global alpha)"])


def main(argv):
    p = argparse.ArgumentParser(description="SYNTHETIC inputs for figures/make_figures.sh")
    p.add_argument("outdir")
    p.add_argument("--campaign-only", action="store_true",
                   help="only the campaign-side tables (no densus_fit tables)")
    p.add_argument("--seed", type=int, default=12345)
    a = p.parse_args(argv[1:])
    d, seed = a.outdir, a.seed
    os.makedirs(d, exist_ok=True)
    rng = random.Random(seed)
    pts = campaign_points(rng)
    write_points(os.path.join(d, "points.tsv"), pts)
    write_points(os.path.join(d, "points_mu0.tsv"), campaign_points_mu0(rng))
    frac = ["frac_contacts", "frac_contacts_err", "frac_drag", "frac_drag_err", "frac_lubrication",
            "frac_lubrication_err", "frac_fluid", "frac_fluid_err"]
    write_points(os.path.join(d, "points_fig1.tsv"), campaign_points_fig1(rng), frac)
    config_and_profile(rng, d)
    speed_error(rng, d)
    write(os.path.join(d, "meta.tsv"), ["key", "value"],
          [["tier", "synthetic"], ["wall_seconds", "4242"], ["commit", "synthetic-0000000"],
           ["date", "1970-01-01T00:00:00Z"]])
    if not a.campaign_only:
        fit_tables(rng, d, pts)


if __name__ == "__main__":
    main(sys.argv)
