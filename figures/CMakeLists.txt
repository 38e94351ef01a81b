# The figure stage: gnuplot scripts and their driver (figures/README.md). Nothing is built;
# these CTest checks (label `figures`) run the driver on SYNTHETIC inputs in a temp dir:
#   figures.produced        every figure (PDF and PNG) and the report are produced, not empty
#   figures.missing_input   a missing, empty or malformed input fails, naming the file
#   figures.densus_fit      the same as produced, from the tables the real densus_fit writes
#                           (the format contract between analysis/ and figures/)
find_program(DENSUS_GNUPLOT gnuplot)
if(NOT DENSUS_GNUPLOT)
  message(WARNING "gnuplot not found: the figures tests will fail (Debian: gnuplot-nox)")
endif()

set(DENSUS_FIGURE_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_figures.sh)
add_test(NAME figures.produced COMMAND sh ${DENSUS_FIGURE_CHECK} produced)
add_test(NAME figures.missing_input COMMAND sh ${DENSUS_FIGURE_CHECK} missing_input)
set_tests_properties(figures.produced figures.missing_input
  PROPERTIES LABELS figures TIMEOUT 300)

# densus_fit is defined in analysis/; look for it once every directory has been read, so the
# order of the add_subdirectory lines does not matter.
function(densus_add_figures_fit_test)
  if(TARGET densus_fit)
    add_test(NAME figures.densus_fit
      COMMAND sh ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/check_figures.sh densus_fit
              $<TARGET_FILE:densus_fit>)
    set_tests_properties(figures.densus_fit PROPERTIES LABELS figures TIMEOUT 300)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL densus_add_figures_fit_test)
