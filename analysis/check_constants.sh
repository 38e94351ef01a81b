#!/bin/sh
# analysis/check_constants.sh TABLES TIER: do the fitted constants of a tier reproduce the
# paper's (issue 6 (b), (c))? Reads TABLES/constants.tsv and TABLES/curves_K.tsv (densus_fit)
# and TABLES/collapse.tsv, prints one line per check, and exits 0 when all hold, 1 when one
# fails, 77 (CTest's "skipped") when the tier's results do not exist or are partial.
#
# The paper's values (PRL 109, 118305) live only here and in the figures' annotations.
# Tolerances:
#   quick:  alpha +- 15 %, phi_c +- 0.005, b +- 15 %, mu_c +- 0.02, and the fitted mu(K)
#           within 0.02 of the paper's over the K range of the fitted points (points_K.tsv;
#           curves_K.tsv extends it 3x either way for the figures, where no data constrain the
#           fit); mu_F and sqrt_K0 are judged through it (they are strongly correlated); the
#           collapse test passes.
#   paper:  alpha +- 0.03, phi_c +- 0.002, b +- 0.03, mu_c +- 0.01, mu(K) within 0.01.
#
# --known-failures=NAME,...: checks (alpha phi_c b mu_c mu_K collapse) that are known to fail
# and why is documented (e.g. campaigns/VISCOUS_BRANCH.md): a failure of one prints XFAIL and
# is not counted; a pass prints XPASS and is counted, so that the list is updated when the
# physics changes (strict expected failures).
set -eu
usage="usage: check_constants.sh TABLES quick|paper [--known-failures=NAME,...]"
[ $# -eq 2 ] || [ $# -eq 3 ] || { echo "$usage" >&2; exit 2; }
tables=$1
tier=$2
known=""
if [ $# -eq 3 ]; then
  case "$3" in
    --known-failures=*) known=$(echo "${3#--known-failures=}" | tr ',' ' ') ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
  for k in $known; do
    case " alpha phi_c b mu_c mu_K collapse " in
      *" $k "*) ;;
      *) echo "check_constants.sh: unknown check '$k' in --known-failures" \
           "(alpha phi_c b mu_c mu_K collapse)" >&2; exit 2 ;;
    esac
  done
fi
case "$tier" in
  quick) tol="0.15r 0.005 0.15r 0.02 0.02" ;;
  paper) tol="0.03 0.002 0.03 0.01 0.01" ;;
  *) echo "check_constants.sh: unknown tier '$tier'" >&2; exit 2 ;;
esac
for f in constants.tsv curves_K.tsv points_K.tsv collapse.tsv; do
  if [ ! -s "$tables/$f" ]; then
    echo "check_constants.sh: no $tier-tier results: $tables/$f is missing (run" \
      "'make figures TIER=$tier' first); nothing checked"
    exit 77
  fi
done
# A tier drawn before all its points finished (make figures RUN=0) is checked on those for
# information, and the check then exits 77 (skipped): the tier's results do not exist yet.
partial=""
if [ -s "$tables/meta.tsv" ]; then
  partial=$(awk -F'\t' '{ v[$1] = $2 } END {
    if (v["points_total"] > 0 && v["points_finished"] < v["points_total"])
      printf "%d of %d points finished", v["points_finished"], v["points_total"] }' \
    "$tables/meta.tsv")
  [ -z "$partial" ] || echo "note: partial tier, $partial: checked on those for information only"
fi

awk -F'\t' -v tol="$tol" -v tier="$tier" -v known="$known" '
  # One verdict: ok/FAIL, or XFAIL/XPASS for a known failure; returns 1 when it counts.
  function verdict(name, ok) {
    if (name in xfail) { tag = ok ? "XPASS" : "XFAIL"; if (!ok) ++xfails; return ok }
    tag = ok ? "ok  " : "FAIL"; return !ok
  }
  BEGIN {
    n_known = split(known, kn, " ")
    for (k = 1; k <= n_known; ++k) xfail[kn[k]] = 1
    split("alpha phi_c b mu_c", names, " ")
    paper["alpha"] = 0.635; paper["phi_c"] = 0.8139; paper["b"] = 0.412; paper["mu_c"] = 0.277
    paper["mu_F"] = 0.85; paper["sqrt_K0"] = 0.29
    split(tol, t, " ")
    fails = 0
  }
  /^#/ || NF == 0 { next }
  FILENAME ~ /constants.tsv$/ && $1 != "name" { value[$1] = $2; err[$1] = $3; next }
  FILENAME ~ /points_K.tsv$/ {
    if ($1 == "I_over_J") { for (c = 1; c <= NF; ++c) pcol[$c] = c; next }
    K = $(pcol["K"]) + 0
    if (!(K_lo > 0) || K < K_lo) K_lo = K
    if (K > K_hi) K_hi = K
    next
  }
  FILENAME ~ /curves_K.tsv$/ {
    if ($1 == "K") { for (c = 1; c <= NF; ++c) col[$c] = c; next }
    K = $(col["K"]); mu = $(col["mu_fit"])
    if (K >= K_lo && K <= K_hi) {
      ref = paper["mu_c"] + (paper["mu_F"] - paper["mu_c"]) / (1 + sqrt(paper["sqrt_K0"]^2 / K))
      d = mu - ref; if (d < 0) d = -d
      if (d > worst) { worst = d; worst_K = K }
      ++curve
    }
    next
  }
  FILENAME ~ /collapse.tsv$/ && $1 == "pass" { collapse = $2; next }
  END {
    for (k = 1; k <= 4; ++k) {
      n = names[k]
      if (!(n in value)) { printf "FAIL %s: not in constants.tsv\n", n; ++fails; continue }
      rel = t[k] ~ /r$/
      bound = rel ? substr(t[k], 1, length(t[k]) - 1) * paper[n] : t[k] + 0
      d = value[n] - paper[n]
      ok = (d <= bound && -d <= bound)
      fails += verdict(n, ok)
      printf "%s %-8s %.4g +- %.2g  paper %.4g  |difference| %.3g %s %.3g%s\n",
             tag, n, value[n], err[n], paper[n], d < 0 ? -d : d,
             ok ? "<=" : ">", bound, rel ? " (" substr(t[k], 1, length(t[k]) - 1) * 100 " %)" : ""
    }
    ok = curve > 1 && worst <= t[5]
    fails += verdict("mu_K", ok)
    printf "%s mu(K)    fitted curve against the paper'"'"'s over the data (K %.3g-%.3g): max |difference| %.3g at K = %.3g %s %.3g\n",
           tag, K_lo, K_hi, worst, worst_K, ok ? "<=" : ">", t[5]
    ok = collapse == 1
    fails += verdict("collapse", ok)
    printf "%s collapse test in K: %s\n", tag, ok ? "passes" : "fails (collapse.tsv)"
    printf "%s tier: %d check(s) failed", tier, fails
    if (n_known) printf ", %d known failure(s) (XFAIL)", xfails
    printf "\n"
    exit fails > 0
  }' "$tables/constants.tsv" "$tables/points_K.tsv" "$tables/curves_K.tsv" "$tables/collapse.tsv" ||
  status=$?
if [ -n "$partial" ]; then
  echo "check_constants.sh: the $tier tier is partial ($partial): not judged (skipped);" \
    "'make figures TIER=$tier' completes it"
  exit 77
fi
exit "${status:-0}"
