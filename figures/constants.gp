# figures/constants.gp: the fitted constants of densus_fit's constants.tsv (name value stderr)
# as C_<name> and C_<name>_err, for <name> in alpha phi_c b mu_c mu_F sqrt_K0.
do for [name in "alpha phi_c b mu_c mu_F sqrt_K0"] {
    stats in("constants.tsv") using (strcol("name") eq name ? column("value") : NaN) nooutput
    if (STATS_records < 1) {
        print "constants.gp: " . in("constants.tsv") . " has no row '" . name . "'"
        exit status 1
    }
    eval sprintf("C_%s = %.17g", name, STATS_max)
    stats in("constants.tsv") using (strcol("name") eq name ? column("stderr") : NaN) nooutput
    eval sprintf("C_%s_err = %.17g", name, STATS_max)
}
