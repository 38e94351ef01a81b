# figures/families.gp: defines nfam, fam[1..nfam] (increasing I/J) and famidx_points[] (and
# famidx_mu0[] when points_mu0.tsv exists) with figures/families.sh, so that every figure
# numbers, hence colours, the families alike.
family_tables = "points='" . in("points.tsv") . "'" . \
    (system("test -s '" . in("points_mu0.tsv") . "' && echo yes") eq "yes" ? \
     " mu0='" . in("points_mu0.tsv") . "'" : "")
family_definitions = system("sh '" . figdir . "/families.sh' " . family_tables)
if (family_definitions eq "") {
    print "families.gp: no I/J families from " . family_tables
    exit status 1
}
eval family_definitions
