#!/bin/sh
# figures/make_figures.sh: every figure of PRL 109, 118305 and the report, from the tables.
#
#   make_figures.sh INDIR OUTDIR [FIGURE...]
#
# FIGURE is any of fig1 fig2 fig3a fig3b fig3c speed_error (default: all of them). INDIR holds
# the tables (figures/README.md lists them and their producers); OUTDIR receives FIGURE.pdf,
# FIGURE.png, report.md, report.html and logs/. OUTDIR may not be a tracked part of the source
# tree.
#
# Before drawing anything it checks every input of the requested figures and of the report:
# the file exists and is not empty, has a header with the columns the figure reads, has data
# rows, every cell of those columns is a finite number (positive where a log axis needs it),
# and the named rows of constants.tsv and keys of meta.tsv are present. Every problem is
# reported, naming the file (and line and column), and the script exits with status 1 without
# drawing. A gnuplot error or warning, or a missing or empty output, is also a failure.
# Exit status: 0 success, 1 bad input or failed figure, 2 usage.
set -eu

FIGDIR=$(cd "$(dirname "$0")" && pwd)
ALL_FIGURES="fig1 fig2 fig3a fig3b fig3c speed_error"
me=make_figures.sh

usage() {
  echo "usage: $me INDIR OUTDIR [FIGURE...]   (FIGURE: $ALL_FIGURES)" >&2
  exit 2
}
[ $# -ge 2 ] || usage
case "$1" in -h | --help) usage ;; esac
INDIR_ARG=$1
OUTDIR_ARG=$2
shift 2
FIGURES=${*:-$ALL_FIGURES}
# The report is about the paper's figures: the speed-and-error figure alone goes without it.
REPORT=report
[ "$FIGURES" = speed_error ] && REPORT=
for f in $FIGURES; do
  case " $ALL_FIGURES " in *" $f "*) ;; *) echo "$me: unknown figure '$f'" >&2; usage ;; esac
done
for tool in gnuplot awk python3; do
  command -v "$tool" > /dev/null 2>&1 || { echo "$me: error: $tool not found" >&2; exit 1; }
done

if [ ! -d "$INDIR_ARG" ]; then
  echo "$me: error: input directory '$INDIR_ARG' does not exist" >&2
  exit 1
fi
INDIR=$(cd "$INDIR_ARG" && pwd)
# The absolute OUTDIR, resolved before anything is created.
OUTDIR=$(realpath -m "$OUTDIR_ARG" 2> /dev/null ||
  python3 -c 'import os, sys; print(os.path.realpath(sys.argv[1]))' "$OUTDIR_ARG")
case "$INDIR$OUTDIR" in
  *"'"*) echo "$me: error: directory names may not contain a single quote" >&2; exit 1 ;;
esac
# Never into the source tree: refuse OUTDIR inside the repository unless git ignores it.
if REPO=$(git -C "$FIGDIR" rev-parse --show-toplevel 2> /dev/null); then
  case "$OUTDIR/" in
    "$REPO"/*)
      if ! git -C "$REPO" check-ignore -q "$OUTDIR"; then
        echo "$me: error: OUTDIR $OUTDIR is inside the source tree and not ignored by git;" \
          "write figures to a results folder" >&2
        exit 1
      fi ;;
  esac
fi
case "$OUTDIR/" in
  "$FIGDIR"/*) echo "$me: error: OUTDIR may not be inside $FIGDIR" >&2; exit 1 ;;
esac
mkdir -p "$OUTDIR"

# The inputs: "table:column,column,..."; a column ending in + must be positive (log axes).
NUM_POINTS="I_over_J+,phi,phi_err,mu,mu_err"
FRACTIONS="frac_contacts,frac_contacts_err,frac_drag,frac_drag_err,frac_lubrication"
FRACTIONS="$FRACTIONS,frac_lubrication_err,frac_fluid,frac_fluid_err"
SPEED="point,knob,value,wall_seconds+,particle_steps,mu_err_sys,mu_err_stat,phi_err_sys,phi_err_stat,mu_verdict,phi_verdict"
inputs_of() {
  case "$1" in
    fig1) echo "points_fig1.tsv:I_over_J+,phi,mu,mu_err,$FRACTIONS" \
      "curves_dissipation.tsv:I_over_J+,frac_drag_fit,frac_lubrication_fit,frac_fluid_fit" \
      "dissipation.tsv:name" "config.tsv:x,y,radius+,kind" "profile.tsv:y,u_f" ;;
    fig2) echo "points.tsv:$NUM_POINTS" "points_mu0.tsv:$NUM_POINTS" \
      "curves_phi.tsv:phi,mu_eq8" "constants.tsv:name" ;;
    fig3a) echo "points.tsv:$NUM_POINTS,I+,J+,J_err,K+,K_err" "curves_K.tsv:K+,phi_fit" \
      "constants.tsv:name" ;;
    fig3b) echo "points.tsv:$NUM_POINTS,I+,I_err,J+,K+,K_err" "curves_K.tsv:K+,mu_fit" \
      "constants.tsv:name" ;;
    fig3c) echo "points.tsv:$NUM_POINTS,I+,J+,K+,K_err,mu+" \
      "curves_phi.tsv:phi,f_tau_eq67+,f_p_eq67+" "constants.tsv:name" ;;
    speed_error) echo "speed_error.tsv:$SPEED" ;;
    report) echo "constants.tsv:name" "collapse.tsv:name" \
      "collapse_families.tsv:I_over_J+,n,rms_phi,rms_mu,mean_phi,mean_mu,offset_phi,offset_mu" \
      "meta.tsv" ;;
  esac
}
# Text columns: never checked as numbers. Curves may hold a few non-finite rows (beyond phi_c).
TEXT_COLUMNS=" point status knob value name mu_verdict phi_verdict "
CONSTANT_ROWS="alpha phi_c b mu_c mu_F sqrt_K0"
META_KEYS="tier wall_seconds commit date"

# check_table FILE COLUMNS: prints one line per problem to stdout.
check_table() {
  awk -F'\t' -v file="$1" -v want="$2" -v text="$TEXT_COLUMNS" \
      -v curve="$(case "$1" in */curves_*) echo 1 ;; esac)" '
    function finite(s) {
      return s ~ /^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$/
    }
    BEGIN { n_want = split(want, w, ",") }
    /^[ \t]*#/ || /^[ \t\r]*$/ { next }
    !header {
      header = 1; hline = FNR
      for (c = 1; c <= NF; ++c) { sub(/\r$/, "", $c); idx[$c] = c }
      for (k = 1; k <= n_want; ++k) {
        name = w[k]; pos[k] = (name ~ /\+$/); sub(/\+$/, "", name); col[k] = name
        if (!(name in idx)) {
          printf "%s:%d: missing column %s\n", file, FNR, name; bad = 1
        }
      }
      next
    }
    {
      ++rows; row_ok = 1
      for (k = 1; k <= n_want && !bad; ++k) {
        if (index(text, " " col[k] " ")) continue
        v = $(idx[col[k]]); sub(/\r$/, "", v)
        if (!finite(v) || (pos[k] && v + 0 <= 0)) {
          row_ok = 0
          if (!curve && ++reported <= 5)
            printf "%s:%d: column %s: \"%s\" is not a %s number\n", file, FNR, col[k], v, \
              pos[k] ? "positive" : "finite"
        }
      }
      good += row_ok
    }
    END {
      if (!header) { printf "%s: no header line\n", file; exit }
      if (bad) exit
      if (!rows) { printf "%s: no data rows under the header (line %d)\n", file, hline; exit }
      if (curve && good < 2)
        printf "%s: fewer than two rows with finite values in %s\n", file, want
      if (!curve && reported > 5) printf "%s: ... %d bad cells in all\n", file, reported
    }' "$1"
}

# check_rows FILE KEY... : the named rows (first column) exist, with finite numbers in the
# other columns (value, and stderr where there is one).
check_rows() {
  file=$1; shift
  awk -F'\t' -v file="$file" -v keys="$*" '
    function finite(s) {
      return s ~ /^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$/
    }
    /^[ \t]*#/ || /^[ \t\r]*$/ { next }
    { sub(/\r$/, ""); seen[$1] = 1; ok[$1] = finite($2) && (NF < 3 || finite($3)) }
    END { n = split(keys, k, " ")
      for (i = 1; i <= n; ++i)
        if (!(k[i] in seen)) printf "%s: no row %s\n", file, k[i]
        else if (!ok[k[i]]) printf "%s: row %s: value or error not a finite number\n", file, k[i]
    }' "$file"
}

# check_meta FILE: key<TAB or space>value lines with the keys the report shows.
check_meta() {
  awk -v file="$1" -v keys="$META_KEYS" '
    /^[ \t]*#/ || NF == 0 { next }
    NF >= 2 { seen[$1] = 1 }
    END { n = split(keys, k, " ")
      for (i = 1; i <= n; ++i) if (!(k[i] in seen)) printf "%s: no key %s\n", file, k[i] }' "$1"
}

problems=$(mktemp)
needs=$(mktemp)
trap 'rm -f "$problems" "$needs"' EXIT
# One line per input file: the file, the union of the columns its readers need, its readers.
for target in $FIGURES $REPORT; do
  for spec in $(inputs_of "$target"); do echo "$target $spec"; done
done | awk '{
    target = $1; file = $2; cols = ""
    if ((k = index(file, ":")) > 0) { cols = substr(file, k + 1); file = substr(file, 1, k - 1) }
    if (!(file in by)) { order[++n] = file; by[file] = target; all[file] = "" }
    else if (index(" " by[file] ", ", " " target ",") == 0) by[file] = by[file] ", " target
    m = split(cols, c, ",")
    for (i = 1; i <= m; ++i) if (index("," all[file] ",", "," c[i] ",") == 0)
      all[file] = all[file] (all[file] == "" ? "" : ",") c[i]
  }
  END { for (i = 1; i <= n; ++i) printf "%s|%s|%s\n", order[i], all[order[i]], by[order[i]] }' \
  > "$needs"
while IFS='|' read -r file columns readers; do
  path=$INDIR/$file
  if [ ! -e "$path" ]; then
    echo "missing input $path (needed by $readers)" >> "$problems"
    continue
  fi
  if [ ! -f "$path" ] || [ ! -s "$path" ]; then
    echo "empty input $path (needed by $readers)" >> "$problems"
    continue
  fi
  [ -z "$columns" ] || check_table "$path" "$columns" >> "$problems"
  # shellcheck disable=SC2086  # CONSTANT_ROWS is a list of words
  case "$file" in
    constants.tsv) check_rows "$path" $CONSTANT_ROWS >> "$problems" ;;
    collapse.tsv) check_rows "$path" pass chi2_red_K chi2_red_J_only chi2_red_I_only \
      spread_chi2_red n_families >> "$problems" ;;
    dissipation.tsv) check_rows "$path" frac_drag_c frac_lubrication_c frac_fluid_c \
      >> "$problems" ;;
    meta.tsv) check_meta "$path" >> "$problems" ;;
  esac
done < "$needs"
if [ -s "$problems" ]; then
  echo "$me: error: cannot draw $FIGURES from $INDIR:" >&2
  sed 's/^/  /' "$problems" >&2
  exit 1
fi

# Draw. Each script writes OUTDIR/<figure>.pdf and .png; its output goes to OUTDIR/logs.
mkdir -p "$OUTDIR/logs"
failed=""
start=$(date +%s)
for fig in $FIGURES; do
  log=$OUTDIR/logs/$fig.log
  rm -f "$OUTDIR/$fig.pdf" "$OUTDIR/$fig.png"
  if ! gnuplot -e "indir='$INDIR'; outdir='$OUTDIR'; figdir='$FIGDIR'" "$FIGDIR/$fig.gp" \
      > "$log" 2>&1; then
    echo "$me: error: gnuplot failed on $fig (log $log):" >&2
    sed 's/^/  /' "$log" >&2
    failed="$failed $fig"
    continue
  fi
  if grep -qi 'warning' "$log"; then
    echo "$me: error: gnuplot warned on $fig (log $log);" \
      "a warning often means an empty or partial plot:" >&2
    grep -i 'warning' "$log" | sed 's/^/  /' >&2
    failed="$failed $fig"
    continue
  fi
  for ext in pdf png; do
    if [ ! -s "$OUTDIR/$fig.$ext" ]; then
      echo "$me: error: $fig produced no $OUTDIR/$fig.$ext (or an empty one)" >&2
      failed="$failed $fig"
    fi
  done
  echo "$me: $fig -> $OUTDIR/$fig.pdf, $fig.png"
done
if [ -n "$failed" ]; then
  echo "$me: error: figures failed:$failed" >&2
  exit 1
fi

[ -n "$REPORT" ] || exit 0
# shellcheck disable=SC2086  # the figure names are words
python3 "$FIGDIR/make_report.py" --indir "$INDIR" --outdir "$OUTDIR" \
  --figure-seconds $(($(date +%s) - start)) $FIGURES
for ext in md html; do
  [ -s "$OUTDIR/report.$ext" ] || { echo "$me: error: no $OUTDIR/report.$ext" >&2; exit 1; }
done
echo "$me: report -> $OUTDIR/report.md, report.html"
