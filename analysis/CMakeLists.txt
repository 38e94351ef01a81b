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

# The fitted constants against the paper's (issue 6 (b), (c); check_constants.sh), on the
# results that `make figures` wrote. Skipped (exit 77, with a message) when that tier has not
# been run. constants.paper is in `make test`: it checks the paper tier whenever its results
# exist. constants.quick is not (`make test` runs -LE tier_results): its collapse test fails
# at 200 grains (README), and `make test` would have to run the quick tier first (~7 min).
foreach(tier quick paper)
  add_test(NAME constants.${tier}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_constants.sh
      ${CMAKE_SOURCE_DIR}/results/${tier}/tables ${tier})
endforeach()
set_tests_properties(constants.quick PROPERTIES LABELS tier_results SKIP_RETURN_CODE 77)
set_tests_properties(constants.paper PROPERTIES LABELS paper SKIP_RETURN_CODE 77)
