#!/bin/sh
# The speed-and-error study (issue 8): runs campaigns/speed_error.toml in TIER (default quick),
# then tabulates, for every run, its cost against its error on mu and phi:
#   results/speed_error/<tier>/tables/speed_error.tsv   (figures/speed_error.gp reads it)
#   results/speed_error/<tier>/tables/speed_error.md    (the same numbers, for people)
#   results/speed_error/<tier>/figures/speed_error.{pdf,png}
# Usage: scripts/speed_error.sh [TIER] [JOBS]   (tiers: quick, study; campaigns/speed_error.toml)
# Runs from the repository root: a continuation's start_from is a path relative to it.
set -eu
tier=${1:-quick}
jobs=${2:-$(nproc)}
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/bin
out=$root/results/speed_error/$tier
cd "$root"
mkdir -p "$out/tables" "$out/figures"

"$bin/densus_campaign" "$root/campaigns/speed_error.toml" --tier "$tier" --jobs "$jobs" \
    --results "$out/runs" || { echo "speed_error: some runs failed" >&2; exit 1; }
results=$(find "$out/runs/speed_error/$tier" -name '*.h5' ! -name '*.state.h5' \
    ! -name '*.ckpt.h5' | sort)
"$bin/densus_export" --param=inertial_number --param=kn --param=dt_fraction --param=strain \
    --param=profile_every --param=profile_memory --param=start_from $results > "$out/tables/runs.tsv"
python3 "$root/scripts/speed_error_table.py" "$root/campaigns/speed_error.toml" "$tier" \
    "$out/tables/runs.tsv" "$out/tables/speed_error.tsv" "$out/tables/speed_error.md"
"$root/figures/make_figures.sh" "$out/tables" "$out/figures" speed_error
echo "speed_error: $out/tables/speed_error.md, $out/figures/speed_error.png"
