#!/usr/bin/env bash
# CTest partial_tier: `make figures RUN=0` (reproduce.sh --analyse-only) on a tier that is only
# partly run, made from the quick tier's results by marking points of its manifests pending:
#   - with one Fig. 1 point finished (its fit needs two), Fig. 1 is left out and the others
#     are drawn; the report says the tier is partial;
#   - with every point finished, Fig. 1 is drawn.
#   scripts/check_partial_tier.sh QUICK_RESULTS BIN   (QUICK_RESULTS: the quick_tier fixture's)
set -euo pipefail
quick=$1/quick bin=$2
top=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "check_partial_tier: FAIL: $*" >&2; exit 1; }

# Copies the campaign's manifest (every run of the quick tier finished), the rows after the
# first `keep` made pending (the rows keep their paths into the quick tier's results, which are
# only read).
manifest() {  # campaign keep
  mkdir -p "$tmp/quick/$1/quick"
  awk -F'\t' -v OFS='\t' -v keep="$2" '
    NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; print; next }
    ++n > keep { $col["status"] = "pending" }
    { print }' "$quick/$1/quick/manifest.tsv" > "$tmp/quick/$1/quick/manifest.tsv"
}
analyse() {
  DENSUS_BIN=$bin DENSUS_RESULTS=$tmp bash "$top/scripts/reproduce.sh" quick 1 --analyse-only \
    > "$tmp/log" 2>&1 || { cat "$tmp/log"; fail "reproduce.sh --analyse-only exited non-zero"; }
}

manifest fig2_fig3 1000000
manifest fig2_inset 1000000
manifest fig1 1
analyse
grep -q "Fig. 1 left out" "$tmp/log" || { cat "$tmp/log"; fail "Fig. 1 not left out with 1 point"; }
[ ! -e "$tmp/quick/figures/fig1.pdf" ] || fail "fig1.pdf drawn from 1 point"
[ -s "$tmp/quick/figures/fig2.pdf" ] || fail "no fig2.pdf on the partial tier"
grep -q "PARTIAL" "$tmp/quick/figures/report.md" || fail "the report does not say partial"

manifest fig1 1000000
analyse
[ -s "$tmp/quick/figures/fig1.pdf" ] || { cat "$tmp/log"; fail "no fig1.pdf with every point"; }
echo "check_partial_tier: ok (1 Fig. 1 point: left out; all: drawn)"
