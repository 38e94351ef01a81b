#!/usr/bin/env bash
# make figures: every campaign in one tier, then the tables, the fits and the figures.
#   scripts/reproduce.sh TIER JOBS [--analyse-only]
#     TIER: quick or paper; DENSUS_BIN: the executables; DENSUS_RESULTS: the results root,
#     default results/. --analyse-only (make figures RUN=0): start no run, and make the tables,
#     fits and figures from the runs finished so far (a tier interrupted and not yet resumed);
#     the report then says how many points are missing.
# Results: results/<tier>/<campaign>/<tier>/ (runs), results/<tier>/tables/ (TSV tables and
# fits), results/<tier>/figures/ (PDF, PNG, report.md). Every step stops on the first error.
set -euo pipefail
tier=${1:-paper}
jobs=${2:-$(nproc)}
analyse_only=${3:-}
case "$analyse_only" in
  ""|--analyse-only) ;;
  *) echo "reproduce: unknown option '$analyse_only' (--analyse-only)" >&2; exit 2 ;;
esac
top=$(cd "$(dirname "$0")/.." && pwd)
bin=${DENSUS_BIN:-$top/build/bin}  # the executables (another build: DENSUS_BIN=.../bin)
out=${DENSUS_RESULTS:-$top/results}/$tier
tables=$out/tables
start=$(date +%s)
mkdir -p "$tables"

# The three campaigns in one runner, so that their points share the jobs (cheapest first, and
# no job idles at the end of one file while the next waits). A failed point is reported by the
# runner and left out of the tables; the others go on, and this script exits non-zero at the
# end.
failed=""
if [ -z "$analyse_only" ]; then
  echo "== campaigns fig2_fig3 fig2_inset fig1 ($tier)"
  status=0
  "$bin/densus_campaign" "$top/campaigns/fig2_fig3.toml" "$top/campaigns/fig2_inset.toml" \
    "$top/campaigns/fig1.toml" --tier "$tier" --jobs "$jobs" --results "$out" || status=$?
  if [ "$status" -eq 130 ]; then
    echo "reproduce: interrupted; the same command resumes, and 'make figures RUN=0'" \
      "draws what is finished" >&2
    exit 130
  fi
  [ "$status" -eq 0 ] || failed=yes
fi

# One row per finished run (each replicate seed its own); for a phi-target search, its last
# iterate (the manifest's order). A finished run's manifest status:
finished_status='^(done|skipped|complete|reused)'
results_of() {  # campaign -> result paths, one per point
  local manifest=$out/$1/$tier/manifest.tsv
  [ -s "$manifest" ] || { echo "reproduce: no manifest $manifest" >&2; exit 1; }
  awk -F'\t' -v finished="$finished_status" '
              NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
              $col["status"] ~ finished {
                last[$col["point"] "\t" $col["seed"]] = $col["path"] }
              END { for (p in last) print last[p] }' "$manifest" | sort
}

# Points (a point and seed; a search counts once) finished and failed, against all the
# manifests list.
finished=0 failed_points=0 total=0
for campaign in fig2_fig3 fig2_inset fig1; do
  manifest=$out/$campaign/$tier/manifest.tsv
  [ -s "$manifest" ] || continue
  read -r f x t < <(awk -F'\t' -v finished="$finished_status" '
    NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
    { k = $col["point"] "\t" $col["seed"]; all[k] = 1 }
    $col["status"] ~ finished { done[k] = 1 }
    $col["status"] == "failed" { bad[k] = 1 }
    END { print length(done), length(bad), length(all) }' "$manifest")
  finished=$((finished + f)) failed_points=$((failed_points + x)) total=$((total + t))
done
[ "$finished" -lt "$total" ] && echo "reproduce: $finished of $total points finished" \
  "($failed_points failed); the tables hold the finished ones only"

echo "== tables"
for campaign in fig2_fig3 fig2_inset; do
  [ -n "$(results_of $campaign)" ] || {
    echo "reproduce: no $campaign point of the $tier tier is finished: nothing to fit" >&2
    exit 1
  }
done
"$bin/densus_export" --param=inertial_number $(results_of fig2_fig3) > "$tables/points.tsv"
# The Fig. 2 inset: only the frictionless points that do not depend on e (the SM's rule),
# found by comparing each point's runs at its restitutions (densus_e_independent).
"$bin/densus_export" --param=restitution --param=inertial_number $(results_of fig2_inset) \
  > "$tables/points_mu0_all.tsv"
"$bin/densus_e_independent" --points "$tables/points_mu0_all.tsv" \
  --out "$tables/points_mu0.tsv" --pairs "$tables/e_pairs.tsv" > "$tables/e_independent.log"
# Fig. 1 (and its dissipation fit) is left out of a partial tier that has fewer of its points
# than the fit of c J/(J + alpha I^2) needs (2, alpha from the global fit).
fig1=yes
rm -f "$tables"/{points_fig1,dissipation,curves_dissipation,config,profile}.tsv \
  "$out"/figures/fig1.{pdf,png}
fig1_results=$(results_of fig1)
fig1_finished=$(printf '%s' "$fig1_results" | grep -c . || true)
if [ -n "$analyse_only" ] && [ "$fig1_finished" -lt 2 ]; then
  fig1=""
  echo "reproduce: $fig1_finished Fig. 1 point(s) finished, its fit needs 2: Fig. 1 left out"
else
  "$bin/densus_export" $fig1_results > "$tables/points_fig1.tsv"
fi

echo "== fits"
"$bin/densus_fit" --points "$tables/points.tsv" --out "$tables" \
  ${fig1:+--dissipation "$tables/points_fig1.tsv" --fraction frac_drag} \
  ${fig1:+--fraction frac_lubrication --fraction frac_fluid}
# The same fit where Eqs. 6-7 are meant to hold, K <= 0.02 (densus_fit --max-K; the report
# shows it beside the fit of every point). Too few points in range is not an error here.
small_K=0.02
rm -rf "$tables/small_K"
"$bin/densus_fit" --points "$tables/points.tsv" --max-K $small_K --out "$tables/small_K" \
  > "$tables/small_K.log" 2>&1 ||
  echo "reproduce: no fit at K <= $small_K (see $tables/small_K.log); the report leaves it out"

# The Fig. 1 schematic: the configuration and profile of the first Fig. 1 point.
if [ -n "$fig1" ]; then
  first=$(printf '%s\n' "$fig1_results" | head -n 1)
  "$bin/densus_snapshot" "${first%.h5}.state.h5" "$first" "$tables"
fi

# The runs' own clocks, summed over the tables' rows (core-seconds; a search's last iterate).
run_seconds=$(awk -F'\t' '/^#/ { next }
  !h[FILENAME]++ { for (c = 1; c <= NF; ++c) col[$c] = c; next }
  { s += $col["wall_seconds"] } END { printf "%.0f", s }' "$tables/points.tsv" \
  "$tables/points_mu0_all.tsv" ${fig1:+"$tables/points_fig1.tsv"})

cat > "$tables/meta.tsv" <<META
tier	$tier
wall_seconds	$(( $(date +%s) - start ))
commit	$(git -C "$top" describe --always --dirty)
date	$(date -u +%Y-%m-%dT%H:%M:%SZ)
points_finished	$finished
points_total	$total
points_failed	$failed_points
run_core_seconds	$run_seconds
META

echo "== figures"
figures="${fig1:+fig1 }fig2 fig3a fig3b fig3c"
[ -s "$tables/speed_error.tsv" ] && figures="$figures speed_error"
sh "$top/figures/make_figures.sh" "$tables" "$out/figures" $figures
echo "reproduce: $tier tier done in $(( $(date +%s) - start )) s; report: $out/figures/report.md"
if [ -n "$failed" ]; then
  echo "reproduce: some points failed (see the manifests and logs under $out)" >&2
  exit 1
fi
