# Tests are discovered from file names: each tests/unit/*.cpp and tests/physics/*.cpp is one
# GoogleTest executable; its TESTs become CTest cases labelled `unit` or `physics`.
include(GoogleTest)
foreach(tier unit physics)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/*.cpp)
  foreach(src ${TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE densus_engine GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE DENSUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    if(TARGET densus_analysis)
      target_link_libraries(${name} PRIVATE densus_analysis)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS ${tier} TIMEOUT 600
      DISCOVERY_TIMEOUT 60)
  endforeach()
endforeach()
