# The analysis library (readers and fits) and one program per file in analysis/app.
file(GLOB ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(ANALYSIS_SOURCES)
  add_library(densus_analysis STATIC ${ANALYSIS_SOURCES})
  target_include_directories(densus_analysis PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(densus_analysis PUBLIC GSL::gsl GSL::gslcblas densus_engine)
  file(GLOB ANALYSIS_APPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
  foreach(src ${ANALYSIS_APPS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE densus_analysis)
  endforeach()
endif()

# The fitted constants against the paper's (issue 6 (b), (c); check_constants.sh).
# quick_tier runs the quick tier of every campaign afresh (scripts/reproduce.sh, 5-7 min on 2
# cores) into the build tree, so that `make test` checks this build's engine and analysis end
# to end; constants.quick checks its constants. Four of its checks are known to fail, with the
# reason measured in campaigns/VISCOUS_BRANCH.md: alpha reads 0.94 (48 % high), b 0.319 (23 %
# low), and the families do not collapse. The 200-grain cell's viscous points at large K bend
# away from the sqrt(K) law and swing the fit of every point (at K <= 0.02 the same runs give
# alpha 0.77, b 0.357, phi_c 0.8112 and a collapse; at 1000 grains b is the paper's). The
# fourth, mu(K), sits at its tolerance within its own error: its largest difference from the
# paper's curve read 0.0127 before the fluid's deposits were summed by grain (2026-12-24, the
# same physics up to round-off, a new realisation of the chaotic runs) and 0.0222 after (0.0213
# with five seeds a point instead of three), against 0.02, where the fitted curve's standard
# error there is 0.005-0.008. They are strict expected failures (XFAIL; an XPASS fails the
# test).
# constants.paper checks results/paper, written by `make figures`, whenever it exists; a
# partial paper tier (make figures RUN=0 before all its points finished) is printed, not judged
# (skipped).
set(QUICK_TIER_RESULTS ${CMAKE_BINARY_DIR}/quick_tier)
add_test(NAME quick_tier
  COMMAND sh -c "rm -rf '${QUICK_TIER_RESULTS}' && DENSUS_BIN='${CMAKE_BINARY_DIR}/bin' \
DENSUS_RESULTS='${QUICK_TIER_RESULTS}' bash '${CMAKE_SOURCE_DIR}/scripts/reproduce.sh' quick 2")
set_tests_properties(quick_tier PROPERTIES FIXTURES_SETUP quick_tier TIMEOUT 1800
  LABELS quick_tier)
add_test(NAME constants.quick
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_constants.sh ${QUICK_TIER_RESULTS}/quick/tables
    quick --known-failures=alpha,b,mu_K,collapse)
set_tests_properties(constants.quick PROPERTIES FIXTURES_REQUIRED quick_tier LABELS quick_tier)
# partial_tier: make figures RUN=0 on a partly run tier, made from the quick tier's manifests
# (scripts/check_partial_tier.sh): Fig. 1 left out while its fit lacks points, drawn after.
add_test(NAME partial_tier
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_partial_tier.sh ${QUICK_TIER_RESULTS}
    ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(partial_tier PROPERTIES FIXTURES_REQUIRED quick_tier LABELS quick_tier)
add_test(NAME constants.paper
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_constants.sh
    ${CMAKE_SOURCE_DIR}/results/paper/tables paper)
set_tests_properties(constants.paper PROPERTIES LABELS paper SKIP_RETURN_CODE 77)
