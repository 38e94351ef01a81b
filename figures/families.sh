#!/bin/sh
# figures/families.sh NAME=TABLE...
#
# Prints gnuplot commands that define the I/J families shared by every figure:
#   nfam = N; array fam[N] = [...]      the distinct I/J of all the tables, sorted increasingly,
#                                       grouped with the analysis' relative tolerance (1e-3,
#                                       analysis/flow_points.hpp), each family named by its
#                                       smallest I/J;
#   array famidx_NAME[n] = [...]        for each table, the indices of the families it holds.
# So a family keeps its index, hence its colour (figures/palette.gp), in every figure.
# A table without an I_over_J column or without rows is an error naming it.
set -eu
[ $# -ge 1 ] || { echo "usage: families.sh NAME=TABLE..." >&2; exit 2; }
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
for arg in "$@"; do
  name=${arg%%=*}
  file=${arg#*=}
  awk -F'\t' -v name="$name" -v file="$file" '
    /^[ \t]*#/ || /^[ \t]*$/ { next }
    !header { for (c = 1; c <= NF; ++c) if ($c == "I_over_J") col = c; header = 1; next }
    { print name "\t" $col; ++rows }
    END {
      if (!col) { print "families.sh: " file ": no I_over_J column" > "/dev/stderr"; exit 1 }
      if (!rows) { print "families.sh: " file ": no data rows" > "/dev/stderr"; exit 1 }
    }' "$file" >> "$tmp"
done
sort -t'	' -k2,2g "$tmp" | awk -F'\t' '
  { v = $2 + 0
    if (n == 0 || v - first > 1e-3 * first) { ++n; first = v; fam[n] = $2 }
    has[$1, n] = 1; names[$1] = 1 }
  END {
    printf "nfam = %d; array fam[%d] = [", n, n
    for (i = 1; i <= n; ++i) printf "%s%s", (i > 1 ? ", " : ""), fam[i]
    printf "]"
    for (t in names) {
      m = 0; list = ""
      for (i = 1; i <= n; ++i) if ((t, i) in has) { ++m; list = list (m > 1 ? ", " : "") i }
      printf "; array famidx_%s[%d] = [%s]", t, m, list
    }
    printf "\n"
  }'
