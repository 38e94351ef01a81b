# The engine library: every .cpp directly in engine/, engine/io and engine/observers.
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/observers/*.cpp)
# Provenance (engine/version.hpp): rewritten only when the commit or the flags change.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in ${CMAKE_BINARY_DIR}/generated/version.cpp
  @ONLY)
add_library(densus_engine STATIC ${ENGINE_SOURCES} ${CMAKE_BINARY_DIR}/generated/version.cpp)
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
