# The engine library: every .cpp directly in engine/, engine/io and engine/observers.
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/observers/*.cpp)
# Provenance (engine/version.hpp): the commit read at every build (version.cmake), the flags at
# configure time; version.cpp is rewritten only when one of them changes.
set(DENSUS_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(densus_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in -DOUT=${DENSUS_VERSION_CPP}
          -DDENSUS_BUILD_FLAGS=${DENSUS_BUILD_FLAGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${DENSUS_VERSION_CPP}
  VERBATIM)
add_library(densus_engine STATIC ${ENGINE_SOURCES} ${DENSUS_VERSION_CPP})
add_dependencies(densus_engine densus_version)
target_include_directories(densus_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(densus_engine SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(densus_engine PUBLIC Eigen3::Eigen ${HDF5_C_LIBRARIES})
if(OpenMP_CXX_FOUND)
  target_link_libraries(densus_engine PUBLIC OpenMP::OpenMP_CXX)
endif()

# One executable per file in engine/app.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
foreach(src ${APP_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE densus_engine)
endforeach()
