#!/usr/bin/env bash
# make figures: every campaign in one tier, then the tables, the fits and the figures.
#   scripts/reproduce.sh TIER JOBS      (TIER: quick or paper; DENSUS_BIN: the executables;
#                                        DENSUS_RESULTS: the results root, default results/)
# Results: results/<tier>/<campaign>/<tier>/ (runs), results/<tier>/tables/ (TSV tables and
# fits), results/<tier>/figures/ (PDF, PNG, report.md). Every step stops on the first error.
set -euo pipefail
tier=${1:-paper}
jobs=${2:-$(nproc)}
top=$(cd "$(dirname "$0")/.." && pwd)
bin=${DENSUS_BIN:-$top/build/bin}  # the executables (another build: DENSUS_BIN=.../bin)
out=${DENSUS_RESULTS:-$top/results}/$tier
tables=$out/tables
start=$(date +%s)
mkdir -p "$tables"

# A failed point is reported by the runner and left out of the tables; the others go on, and
# this script exits non-zero at the end.
failed=""
for campaign in fig2_fig3 fig2_inset fig1; do
  echo "== campaign $campaign ($tier)"
  "$bin/densus_campaign" "$top/campaigns/$campaign.toml" --tier "$tier" --jobs "$jobs" \
    --results "$out" || failed="$failed $campaign"
done

# One row per finished run (each replicate seed its own); for a phi-target search, its last
# iterate (the manifest's order).
results_of() {  # campaign -> result paths, one per point
  local manifest=$out/$1/$tier/manifest.tsv
  [ -s "$manifest" ] || { echo "reproduce: no manifest $manifest" >&2; exit 1; }
  awk -F'\t' 'NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
              $col["status"] ~ /^(done|skipped|complete|reused)/ { last[$col["point"] "\t" $col["seed"]] = $col["path"] }
              END { for (p in last) print last[p] }' "$manifest" | sort
}

echo "== tables"
"$bin/densus_export" --param=inertial_number $(results_of fig2_fig3) > "$tables/points.tsv"
"$bin/densus_export" $(results_of fig2_inset) > "$tables/points_mu0.tsv"
"$bin/densus_export" $(results_of fig1) > "$tables/points_fig1.tsv"

echo "== fits"
"$bin/densus_fit" --points "$tables/points.tsv" --dissipation "$tables/points_fig1.tsv" \
  --fraction frac_drag --fraction frac_lubrication --fraction frac_fluid --out "$tables"
# The same fit where Eqs. 6-7 are meant to hold, K <= 0.02 (densus_fit --max-K; the report
# shows it beside the fit of every point). Too few points in range is not an error here.
small_K=0.02
rm -rf "$tables/small_K"
"$bin/densus_fit" --points "$tables/points.tsv" --max-K $small_K --out "$tables/small_K" \
  > "$tables/small_K.log" 2>&1 ||
  echo "reproduce: no fit at K <= $small_K (see $tables/small_K.log); the report leaves it out"

# The Fig. 1 schematic: the configuration and profile of the first Fig. 1 point.
first=$(results_of fig1 | head -n 1)
"$bin/densus_snapshot" "${first%.h5}.state.h5" "$first" "$tables"

cat > "$tables/meta.tsv" <<META
tier	$tier
wall_seconds	$(( $(date +%s) - start ))
commit	$(git -C "$top" describe --always --dirty)
date	$(date -u +%Y-%m-%dT%H:%M:%SZ)
META

echo "== figures"
figures="fig1 fig2 fig3a fig3b fig3c"
[ -s "$tables/speed_error.tsv" ] && figures="$figures speed_error"
sh "$top/figures/make_figures.sh" "$tables" "$out/figures" $figures
echo "reproduce: $tier tier done in $(( $(date +%s) - start )) s; report: $out/figures/report.md"
if [ -n "$failed" ]; then
  echo "reproduce: some points failed in:$failed (see their manifests and logs)" >&2
  exit 1
fi
