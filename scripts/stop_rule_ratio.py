#!/usr/bin/env python3
"""The stop rule against a fixed strain (issue 8): for the finished runs of result
directories, the particle-steps a fixed-strain protocol would take (every run to its strain
cap) over the particle-steps the runs took (they stop when their errors reach the targets).

usage: stop_rule_ratio.py DIR [DIR ...]     e.g. results/paper/fig2_fig3/paper

Both protocols shear a wet run first for its dilation strain (the free dilation before
sampling, not in /run/steps), so both counts include it: taken = /run/steps + the dilation's
steps, cap = (strain + dilation_strain) / (shear_rate dt), from the run's HDF5 attributes
(/parameters, /resolved, /run). The ratio is summed over runs (total cap over total taken),
overall and by band of I. Checkpoints, states and runs without those attributes (unfinished)
are skipped, and counted."""
import glob
import re
import subprocess
import sys


def attribute(path, name):
    out = subprocess.run(["h5dump", "-a", name, path], capture_output=True, text=True).stdout
    m = re.search(r'\(0\): "?([^"\n]*)"?', out)
    return m.group(1) if m else None


def run_steps(path):
    """(I, steps taken, steps at the cap) of one finished run, or None."""
    keys = {"steps": "/run/steps", "rate": "/resolved/shear_rate", "dt": "/resolved/dt",
            "strain": "/parameters/strain", "I_over_J": "/parameters/I_over_J",
            "dilation": "/parameters/dilation_strain", "I": "/parameters/inertial_number"}
    try:
        v = {k: float(attribute(path, a)) for k, a in keys.items()}
    except (TypeError, ValueError):
        return None
    dilation = (v["dilation"] if v["I_over_J"] > 0 else 0.0) / (v["rate"] * v["dt"])
    return v["I"], v["steps"] + dilation, v["strain"] / (v["rate"] * v["dt"]) + dilation


def main(dirs):
    if not dirs:
        sys.exit(__doc__)
    rows, skipped = [], 0
    for d in dirs:
        for f in sorted(glob.glob(d + "/*.h5")):
            if f.endswith((".state.h5", ".ckpt.h5")):
                continue
            r = run_steps(f)
            if r is None:
                skipped += 1
            else:
                rows.append(r)
    if not rows:
        sys.exit("stop_rule_ratio.py: no finished runs in " + " ".join(dirs))
    ratio = sum(r[2] for r in rows) / sum(r[1] for r in rows)
    print(f"{len(rows)} runs ({skipped} skipped): cap / taken particle-steps {ratio:.2f}")
    for lo, hi in [(0, 5e-4), (5e-4, 2e-3), (2e-3, 5e-3), (5e-3, 2e-2), (2e-2, 5e-2), (5e-2, 1)]:
        band = [r for r in rows if lo <= r[0] < hi]
        if band:
            ratio = sum(r[2] for r in band) / sum(r[1] for r in band)
            print(f"  I in [{lo:g}, {hi:g}): {len(band)} runs, {ratio:.2f}")


if __name__ == "__main__":
    main(sys.argv[1:])
