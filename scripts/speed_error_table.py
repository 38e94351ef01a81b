#!/usr/bin/env python3
"""Speed against error (issue 8): from the exported runs of campaigns/speed_error.toml, the
cost and the error of mu and phi of every run against its point's reference run.

usage: speed_error_table.py CAMPAIGN.toml TIER RUNS.tsv OUT.tsv OUT.md

A point is a pair (I/J, I). Its reference is the first [[points]] entry of the tier for that
pair, resolved as the runner does (engine default < [defaults] < [tiers.TIER] < the entry).
Every other run of the point differs from it in one knob: kn, dt_fraction, n_grains, strain,
profile (profile_every x profile_memory, one knob), seed (a replicate: its difference tests
the error bars themselves) or start_from (a continuation, which may also change the strain;
it is compared, at equal cost, with the fresh run of the same strain). Its systematic error
is value - reference, its statistical error the two block-averaging errors combined,
sqrt(err^2 + err_ref^2), and the difference is called significant when |diff| > 2 sigma.
A run (or reference) whose band pressure is off the wall's load by more than 10 % is not
steady (momentum balance): its difference is reported but called "unsteady", not judged.
Fails loudly on a point without a reference, a run that moves two knobs at once, or a run
that matches no point of the campaign."""
import math
import sys
import tomllib

KNOBS = {  # knob -> the engine keys it is made of
    "kn": ["kn"],
    "dt_fraction": ["dt_fraction"],
    "n_grains": ["n_grains"],
    "strain": ["strain"],
    "profile": ["profile_every", "profile_memory"],
    "seed": ["seed"],
    "start_from": ["start_from"],
}
ENGINE_DEFAULTS = {"profile_every": 1, "profile_memory": 1, "seed": 1, "start_from": "",
                   "n_grains": 1000, "kn": 1e4, "dt_fraction": 0.02, "strain": 2}
BALANCE_TOL = 0.10   # |P_band / P_wall - 1| above this: not steady
SIGNIFICANT = 2.0    # |diff| > this many sigma: a systematic difference


def same(a, b):
    try:
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12)
    except ValueError:  # text (start_from)
        return str(a) == str(b)


def in_tier(entry, tier):
    return "tiers" not in entry or tier in entry["tiers"]


def point_key(ij, i):
    return (float(ij), float(i))


def find_key(keys, ij, i):
    for k in keys:
        if math.isclose(k[0], float(ij), rel_tol=1e-6) and math.isclose(k[1], float(i),
                                                                          rel_tol=1e-6):
            return k
    return None


def references(c, tier):
    """{(I/J, I): {engine key: value}} of each point's reference."""
    base = dict(ENGINE_DEFAULTS)
    base.update(c.get("defaults", {}))
    base.update(c.get("tiers", {}).get(tier, {}))
    refs = {}
    for e in c.get("points", []):
        if not in_tier(e, tier) or "inertial_number" not in e:
            continue
        k = point_key(e["I_over_J"], e["inertial_number"])
        if find_key(refs, *k) is not None:
            continue
        r = dict(base)
        r.update(e)
        refs[k] = r
    if not refs:
        sys.exit(f"speed_error_table: tier {tier} has no [[points]] with inertial_number")
    return refs


def fmt_value(knob, r):
    if knob == "reference":
        return "ref"
    if knob == "seed":
        return r["seed"]
    if knob == "profile":
        return "%sx%s" % (r["profile_every"], r["profile_memory"])
    if knob == "continuation":
        return "strain %s" % r["strain"]
    return r[knob]


def main(campaign, tier, runs_tsv, out_tsv, out_md):
    with open(campaign, "rb") as f:
        c = tomllib.load(f)
    if tier not in c.get("tiers", {}):
        sys.exit(f"speed_error_table: {campaign} has no tier {tier}")
    refs = references(c, tier)
    lines = [l for l in open(runs_tsv) if not l.startswith("#") and l.strip()]
    if len(lines) < 2:
        sys.exit(f"speed_error_table: {runs_tsv} holds no runs")
    head = lines[0].rstrip("\n").split("\t")
    rows = [dict(zip(head, l.rstrip("\n").split("\t"))) for l in lines[1:]]
    points = {}
    for r in rows:
        k = find_key(refs, r["I_over_J"], r["inertial_number"])
        if k is None:
            sys.exit(f"speed_error_table: {r['point']} (I/J {r['I_over_J']}, I "
                     f"{r['inertial_number']}) is no point of tier {tier}")
        ref = refs[k]
        r["moved"] = [kn for kn, keys in KNOBS.items()
                      if not all(same(r[key], ref[key]) for key in keys)]
        r["balance"] = float(r["pressure"]) / float(r["wall_pressure"])
        r["steady"] = abs(r["balance"] - 1) <= BALANCE_TOL
        points.setdefault(k, []).append(r)
    # Each run's knob and the run it is compared with (its base): the point's reference, or,
    # for a knob moved at another strain or seed (the context) than the reference's, the run
    # of that context that moves nothing else.
    context = ("strain", "seed")
    for k, group in points.items():
        bases = {tuple(float(r[c]) for c in context): r for r in group
                 if r["moved"] and set(r["moved"]) <= set(context)}
        r0 = [r for r in group if not r["moved"]]
        if len(r0) != 1:
            sys.exit(f"speed_error_table: point I/J = {k[0]:g}, I = {k[1]:g} has "
                     f"{len(r0)} reference runs")
        for r in group:
            moved = r["moved"]
            r["base"] = r0[0]
            r["at"] = ""
            if "start_from" in moved:
                if not r["start_from"] or set(moved) - {"start_from", "strain"}:
                    sys.exit(f"speed_error_table: {r['point']} moves {moved} at once")
                r["knob"] = "continuation"
            elif len(moved) <= 1:
                r["knob"] = moved[0] if moved else "reference"
            else:
                rest = [m for m in moved if m not in context]
                if len(rest) > 1:
                    sys.exit(f"speed_error_table: {r['point']} moves {moved} at once")
                at = {c: float(r[c]) for c in context}
                if not rest:  # another seed at another strain: against that strain's run
                    rest = ["seed"]
                    at["seed"] = float(r0[0]["seed"])
                    moved = ["strain"]
                r["knob"] = rest[0]
                base = bases.get(tuple(at[c] for c in context))
                if base is None:
                    sys.exit(f"speed_error_table: {r['point']} moves {rest[0]} at "
                             f"{[m for m in moved if m in context]} of its own, and no run "
                             f"of that context moves nothing else")
                r["base"] = base
                r["at"] = ",".join("%s%s" % (c, r[c]) for c in context
                                   if c in moved and c != r["knob"])

    def order(r):
        if r["knob"] == "reference":
            return ("", 0.0)
        if r["knob"] in ("profile", "continuation"):
            return (r["knob"], float(r["profile_memory"]) * float(r["profile_every"])
                    if r["knob"] == "profile" else float(r["strain"]))
        return (r["knob"], r["at"], float(r[KNOBS[r["knob"]][0]]))

    out = ["point\tknob\tvalue\twall_seconds\tparticle_steps\tns_per_particle_step\t"
           "mu\tmu_err\tphi\tphi_err\tmu_err_sys\tmu_err_stat\tphi_err_sys\tphi_err_stat\t"
           "mu_verdict\tphi_verdict\tP_over_wall\tsteady"]
    md = ["# Speed against error (campaigns/speed_error.toml, tier %s)" % tier, "",
          "Each run against its point's reference (the point's first `[[points]]` entry: "
          "kn, dt, N, strain, fluid profile of that entry), or, for a knob moved at another "
          "strain or seed (value@strainS, value@seedS), against the run of that strain or seed "
          "that moves nothing else. Cost: the run's wall-clock "
          "(single thread, shared machine) and its particle-steps. Differences are "
          "value - reference +- sqrt(err^2 + err_ref^2) (block-averaging errors; for a "
          "shorter run of the reference's own trajectory, its prefix, "
          "sqrt(max(err^2 - err_ref^2, err_ref^2 (strain_ref/strain - 1)))); "
          "**sys** = |diff| > %g sigma, ok = within, unsteady = band pressure off the wall "
          "load by > %d %% (run or reference), so the difference is not judged. "
          "P/P_w = band pressure / wall load." % (SIGNIFICANT, round(100 * BALANCE_TOL)), ""]
    total_wall = 0.0
    total_ps = 0.0
    alpha = float(c.get("defaults", {}).get("alpha", 1))
    # from the viscous end to jamming: K = I/(I/J) + alpha I^2 descending
    for k in sorted(points, key=lambda k: -(k[1] / k[0] + alpha * k[1] ** 2)):
        group = points[k]
        r00 = [r for r in group if r["knob"] == "reference"][0]
        name = "I/J=%g,I=%g" % k
        md += ["## I/J = %g, I = %g (N = %s, strain %s, kn %g, dt_fraction %s, profile %sx%s)"
               % (k[0], k[1], r00["n_grains"], r00["strain"], float(r00["kn"]),
                  r00["dt_fraction"], r00["profile_every"], r00["profile_memory"]), "",
               "| knob | value | wall s | particle-steps | ns/ps | P/P_w | mu | mu - ref | "
               "+- | | phi | phi - ref | +- | |",
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in sorted(group, key=order):
            r0 = r["base"]
            is_ref = r is r0
            dmu = float(r["mu"]) - float(r0["mu"])
            dphi = float(r["phi"]) - float(r0["phi"])
            # A shorter run of the reference's own seed and protocol is a prefix of the
            # reference's trajectory (the engine is deterministic): the two means are nested,
            # var(m_short - m_long) = err_short^2 - err_long^2. Every other run is an
            # independent trajectory after its first strain (treated as independent: slightly
            # conservative).
            # Short series' block errors can read low (measured: 0.0005 at strain 1.5 against
            # 0.0008 at strain 6), so the nested variance is at least the one the reference's
            # error implies for the strain ratio, err_ref^2 (strain_ref/strain - 1).
            nested = r["knob"] == "strain" and float(r["strain"]) < float(r0["strain"])
            ratio = float(r0["strain"]) / float(r["strain"]) - 1 if nested else 0.0
            comb = ((lambda a, b: math.sqrt(max(a * a - b * b, b * b * ratio))) if nested
                    else math.hypot)
            smu = float(r["mu_err"]) if is_ref else comb(float(r["mu_err"]),
                                                         float(r0["mu_err"]))
            sphi = float(r["phi_err"]) if is_ref else comb(float(r["phi_err"]),
                                                           float(r0["phi_err"]))
            steady = r["steady"] and r0["steady"]

            def verdict(d, s):
                if is_ref:
                    return "ref" if steady else "unsteady"
                if not steady:
                    return "unsteady"
                return "sys" if abs(d) > SIGNIFICANT * s else "ok"
            vmu, vphi = verdict(dmu, smu), verdict(dphi, sphi)
            value = str(fmt_value(r["knob"], r))
            if r["at"]:
                value += "@" + r["at"]
            wall = float(r["wall_seconds"])
            ps = float(r["particle_steps"])
            total_wall += wall
            total_ps += ps
            nsps = 1e9 * wall / ps if ps > 0 else float("nan")
            out.append("\t".join([name, r["knob"], str(value), r["wall_seconds"],
                                  r["particle_steps"], "%.1f" % nsps, r["mu"], r["mu_err"],
                                  r["phi"], r["phi_err"], "%.4g" % dmu, "%.4g" % smu,
                                  "%.4g" % dphi, "%.4g" % sphi, vmu, vphi,
                                  "%.4f" % r["balance"], "1" if r["steady"] else "0"]))
            bold = lambda v: "**sys**" if v == "sys" else v
            md.append("| %s | %s | %.1f | %.3g | %.0f | %.3f | %.4f | %+.4f | %.4f | %s | "
                      "%.4f | %+.4f | %.4f | %s |" % (
                          r["knob"], value, wall, ps, nsps, r["balance"], float(r["mu"]),
                          dmu, smu, bold(vmu), float(r["phi"]), dphi, sphi, bold(vphi)))
        seeds = [r for r in group if r["knob"] == "reference" or
                 (r["knob"] == "seed" and r["base"]["knob"] == "reference")]
        if len(seeds) > 1:
            n = len(seeds)
            lines = []
            for q in ("mu", "phi"):
                v = [float(r[q]) for r in seeds]
                m = sum(v) / n
                sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
                e = math.sqrt(sum(float(r[q + "_err"]) ** 2 for r in seeds) / n)
                lines.append("%s: mean %.4f, seed-to-seed s.d. %.4f, rms block error %.4f"
                             % (q, m, sd, e))
            md += ["", "Seeds %s: %s (the s.d. of %d values has a relative error of ~%d %%)."
                   % (", ".join(r["seed"] for r in seeds), "; ".join(lines), n,
                      round(100 / math.sqrt(2 * (n - 1))))]
        md.append("")
    md.append("All runs: %.0f s of wall-clock, %.3g particle-steps." % (total_wall, total_ps))
    open(out_tsv, "w").write("\n".join(out) + "\n")
    open(out_md, "w").write("\n".join(md) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    main(*sys.argv[1:])
