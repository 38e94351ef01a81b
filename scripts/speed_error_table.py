#!/usr/bin/env python3
"""Speed against error (issue 8): from the exported runs of campaigns/speed_error.toml, the
cost and the error of mu and phi of every run against its point's reference run.

usage: speed_error_table.py CAMPAIGN.toml TIER RUNS.tsv OUT.tsv OUT.md

The reference of a point (same I/J and I) is its run at the campaign's [defaults] (and the
tier's strain). Every other run differs from it in one knob; its systematic error is
value - reference and its statistical error the two block-averaging errors combined,
sqrt(err^2 + err_ref^2). Fails loudly on a point without a reference or a run that moves two
knobs at once."""
import math
import sys
import tomllib

KNOBS = ["kn", "dt_fraction", "n_grains", "strain", "profile_every", "profile_memory"]
ENGINE_DEFAULTS = {"profile_every": 1, "profile_memory": 1}


def main(campaign, tier, runs_tsv, out_tsv, out_md):
    with open(campaign, "rb") as f:
        c = tomllib.load(f)
    ref = dict(ENGINE_DEFAULTS)
    ref.update({k: v for k, v in c.get("defaults", {}).items() if k in KNOBS})
    ref.update({k: v for k, v in c.get("tiers", {}).get(tier, {}).items() if k in KNOBS})
    missing = [k for k in KNOBS if k not in ref]
    if missing:
        sys.exit(f"speed_error_table: {campaign} gives no reference value of {missing}")
    lines = [l for l in open(runs_tsv) if not l.startswith("#") and l.strip()]
    if len(lines) < 2:
        sys.exit(f"speed_error_table: {runs_tsv} holds no runs")
    head = lines[0].rstrip("\n").split("\t")
    rows = [dict(zip(head, l.rstrip("\n").split("\t"))) for l in lines[1:]]
    points = {}
    for r in rows:
        moved = [k for k in KNOBS if not math.isclose(float(r[k]), float(ref[k]))]
        if len(moved) > 1:
            sys.exit(f"speed_error_table: {r['point']} moves {moved} at once")
        r["knob"] = moved[0] if moved else "reference"
        points.setdefault(r["I_over_J"], []).append(r)
    out = ["knob\tvalue\twall_seconds\tparticle_steps\tmu_err_sys\tmu_err_stat\t"
           "phi_err_sys\tphi_err_stat\tmu\tphi"]
    md = ["# Speed against error (campaigns/speed_error.toml, tier %s)" % tier, "",
          "Errors against each point's reference run (kn, dt, N, strain of the campaign's "
          "defaults); cost is the run's wall-clock and its particle-steps (steps x grains).", "",
          "| I/J | knob | value | wall s | particle-steps | mu | mu - ref | +- | phi | phi - ref | +- |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for key, group in sorted(points.items(), key=lambda kv: float(kv[0])):
        # one point per I/J in this campaign (each I/J has a single I)
        refs = [r for r in group if r["knob"] == "reference"]
        if len(refs) != 1:
            sys.exit(f"speed_error_table: I/J = {key} has {len(refs)} reference runs")
        r0 = refs[0]
        for r in sorted(group, key=lambda r: (r["knob"], float(r[r["knob"]]) if r["knob"] != "reference" else 0)):
            dmu = float(r["mu"]) - float(r0["mu"])
            dphi = float(r["phi"]) - float(r0["phi"])
            smu = math.hypot(float(r["mu_err"]), float(r0["mu_err"])) if r is not r0 else float(r["mu_err"])
            sphi = math.hypot(float(r["phi_err"]), float(r0["phi_err"])) if r is not r0 else float(r["phi_err"])
            # The point goes into the knob's name only when the study has several.
            knob = r["knob"] + ("@I/J=" + r["I_over_J"] if len(points) > 1 else "")
            value = r[r["knob"]] if r["knob"] != "reference" else "ref"
            out.append("\t".join([knob, value, r["wall_seconds"], r["particle_steps"],
                                  "%.4g" % dmu, "%.4g" % smu, "%.4g" % dphi, "%.4g" % sphi,
                                  r["mu"], r["phi"]]))
            md.append("| %s | %s | %s | %s | %s | %.4f | %+.4f | %.4f | %.4f | %+.4f | %.4f |" % (
                r["I_over_J"], r["knob"], value, r["wall_seconds"], r["particle_steps"],
                float(r["mu"]), dmu, smu, float(r["phi"]), dphi, sphi))
    open(out_tsv, "w").write("\n".join(out) + "\n")
    open(out_md, "w").write("\n".join(md) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    main(*sys.argv[1:])
