# The campaign runner: densus_campaign reads campaigns/*.toml and runs their points through
# densus_run (one process per point). Its parts are a library, so tests can link them.
find_package(tomlplusplus 3 REQUIRED)

file(GLOB CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runner/*.cpp)
list(REMOVE_ITEM CAMPAIGN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/runner/main.cpp)
add_library(densus_campaign_lib STATIC ${CAMPAIGN_SOURCES})
target_link_libraries(densus_campaign_lib PUBLIC densus_engine PRIVATE tomlplusplus::tomlplusplus)

add_executable(densus_campaign runner/main.cpp)
target_link_libraries(densus_campaign PRIVATE densus_campaign_lib)

# The tests that use the runner are created by tests/CMakeLists.txt (one per file); they get
# the library here, at the end of the top directory, whatever order the directories come in.
function(densus_link_campaign_tests)
  foreach(test test_campaign_parser test_parser_fuzz test_runner test_interruptions
          test_determinism test_step_costs)
    if(TARGET ${test})
      target_link_libraries(${test} PRIVATE densus_campaign_lib)
      add_dependencies(${test} densus_campaign densus_run)
    endif()
  endforeach()
  if(TARGET test_parser_fuzz)  # mutates the real campaign files
    target_compile_definitions(test_parser_fuzz PRIVATE
      DENSUS_CAMPAIGN_DIR="${CMAKE_SOURCE_DIR}/campaigns")
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL densus_link_campaign_tests)

# A real single-node Slurm (installs slurm-wlm; needs root and apt): label `slurm`.
add_test(NAME slurm_campaign
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/slurm-test.sh $<TARGET_FILE_DIR:densus_campaign>)
set_tests_properties(slurm_campaign PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600)
