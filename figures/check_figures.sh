#!/bin/sh
# figures/check_figures.sh: checks of the figure stage on SYNTHETIC inputs, in a temp dir.
#
#   check_figures.sh produced              every figure and the report are produced, not empty
#   check_figures.sh missing_input         a missing, empty or malformed input makes the driver
#                                          fail, naming the file, before it draws anything
#   check_figures.sh densus_fit PATH       the same as "produced", with the fit tables written
#                                          by the real densus_fit from the synthetic points
#                                          (the formats contract between analysis/ and figures/)
#
# The inputs come from figures/synthetic_inputs.py: arbitrary constants plus noise, not the
# paper's values and not simulation results. Exit status 0 when every check passes.
set -eu
FIGDIR=$(cd "$(dirname "$0")" && pwd)
MAKE="sh $FIGDIR/make_figures.sh"
FIGURES="fig1 fig2 fig3a fig3b fig3c speed_error"
work=$(mktemp -d "${TMPDIR:-/tmp}/densus-figures.XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# is_format FILE pdf|png: non-empty and starting with the format's signature.
is_format() {
  [ -s "$1" ] || return 1
  case "$2" in
    pdf) [ "$(head -c 5 "$1")" = "%PDF-" ] ;;
    png) [ "$(head -c 4 "$1" | od -An -c | tr -d ' \n')" = "211PNG" ] ;;
  esac
}

check_outputs() {  # OUTDIR
  for fig in $FIGURES; do
    for ext in pdf png; do
      is_format "$1/$fig.$ext" "$ext" || fail "$1/$fig.$ext missing, empty or not a $ext"
    done
  done
  for ext in md html; do
    [ -s "$1/report.$ext" ] || fail "$1/report.$ext missing or empty"
  done
  grep -q "SYNTHETIC INPUTS" "$1/report.md" || fail "report.md does not flag synthetic inputs"
  for fig in $FIGURES; do
    grep -q "($fig.png)" "$1/report.md" || fail "report.md does not embed $fig.png"
  done
  grep -q "0.8139" "$1/report.md" || fail "report.md lacks the paper's phi_c"
  grep -q "Collapse in K" "$1/report.md" || fail "report.md lacks the collapse statistics"
}

produced() {
  python3 "$FIGDIR/synthetic_inputs.py" "$work/in"
  $MAKE "$work/in" "$work/out" || { fail "make_figures.sh failed on complete inputs"; return; }
  check_outputs "$work/out"
  # A script also runs alone, as documented.
  mkdir -p "$work/alone"
  gnuplot -e "indir='$work/in'; outdir='$work/alone'" "$FIGDIR/fig3b.gp" \
    || fail "fig3b.gp does not run on its own"
  is_format "$work/alone/fig3b.png" png || fail "fig3b.gp alone wrote no PNG"
}

with_densus_fit() {  # PATH to densus_fit
  python3 "$FIGDIR/synthetic_inputs.py" "$work/in" --campaign-only
  "$1" --points "$work/in/points.tsv" --out "$work/in" --dissipation "$work/in/points_fig1.tsv" \
    --fraction frac_drag --fraction frac_lubrication --fraction frac_fluid > "$work/fit.log" \
    || { cat "$work/fit.log" >&2; fail "densus_fit failed on the synthetic points"; return; }
  $MAKE "$work/in" "$work/out" || { fail "make_figures.sh failed on densus_fit's tables"; return; }
  check_outputs "$work/out"
}

# expect_failure CASE NAME EDIT: in a fresh copy of the inputs, apply EDIT (a shell command run
# in the copy); the driver must fail, name NAME in its message and draw nothing.
n_case=0
expect_failure() {
  n_case=$((n_case + 1))
  case_dir=$work/case$n_case  # a name that cannot match the message by itself
  rm -rf "$case_dir"
  cp -r "$work/in" "$case_dir"
  (cd "$case_dir" && eval "$3")
  if $MAKE "$case_dir" "$case_dir.out" > "$case_dir.log" 2>&1; then
    fail "$1: the driver succeeded"
  elif ! grep -q "$2" "$case_dir.log"; then
    fail "$1: the driver's message does not name $2:"
    sed 's/^/    /' "$case_dir.log" >&2
  elif ls "$case_dir.out"/*.png > /dev/null 2>&1; then
    fail "$1: the driver drew figures before failing"
  else
    echo "ok: $1 -> $(grep -m1 "$2" "$case_dir.log" | sed 's/^ *//')"
  fi
}

missing_input() {
  python3 "$FIGDIR/synthetic_inputs.py" "$work/in"
  for f in points.tsv points_mu0.tsv points_fig1.tsv constants.tsv collapse.tsv \
      collapse_families.tsv curves_K.tsv curves_phi.tsv dissipation.tsv \
      curves_dissipation.tsv config.tsv profile.tsv speed_error.tsv meta.tsv; do
    expect_failure "missing $f" "missing input .*/$f (needed by" "rm $f"
  done
  expect_failure "empty curves_phi.tsv" "empty input .*/curves_phi.tsv" ": > curves_phi.tsv"
  expect_failure "comments only" "profile.tsv: no header line" \
    "grep '^#' profile.tsv > p && mv p profile.tsv"
  expect_failure "header only" "speed_error.tsv: no data rows" \
    "grep -v '^#' speed_error.tsv | head -1 > s && mv s speed_error.tsv"
  expect_failure "missing column" "points_fig1.tsv:2: missing column frac_fluid_err" \
    "sed 's/frac_fluid_err/frac_fluid_error/' points_fig1.tsv > p && mv p points_fig1.tsv"
  expect_failure "nan cell" "points.tsv:4: column mu: \"nan\" is not a finite number" \
    "awk -F'\t' 'BEGIN { OFS = \"\t\" } NR == 4 { \$13 = \"nan\" } { print }' points.tsv > p \
     && mv p points.tsv"
  expect_failure "missing constant" "constants.tsv: no row sqrt_K0" \
    "grep -v '^sqrt_K0' constants.tsv > c && mv c constants.tsv"
  expect_failure "missing meta key" "meta.tsv: no key commit" \
    "grep -v '^commit' meta.tsv > m && mv m meta.tsv"
  expect_failure "non-positive K" "curves_K.tsv: fewer than two rows" \
    "awk -F'\t' 'BEGIN { OFS = \"\t\" } /^[0-9]/ { \$1 = -\$1 } { print }' curves_K.tsv > c \
     && mv c curves_K.tsv"
}

case "${1:-}" in
  produced) produced ;;
  missing_input) missing_input ;;
  densus_fit)
    [ $# -eq 2 ] || { echo "usage: $0 densus_fit PATH" >&2; exit 2; }
    with_densus_fit "$2" ;;
  *) echo "usage: $0 produced | missing_input | densus_fit PATH" >&2; exit 2 ;;
esac
if [ "$failures" -gt 0 ]; then
  echo "check_figures.sh $1: $failures failure(s)" >&2
  exit 1
fi
echo "check_figures.sh $1: all checks passed"
