cmake_minimum_required(VERSION 3.22)
project(densus LANGUAGES CXX C VERSION 0.1)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add contraction: the kernels compiled for AVX2/AVX-512 besides the baseline
# (engine/contact_forces.cpp) then compute the same bits as the baseline. sqrt without errno, so
# that it vectorises (the results are the same).
set(DENSUS_FP_OPTIONS -ffp-contract=off -fno-math-errno)
add_compile_options(${DENSUS_FP_OPTIONS})
# GCC 12 reports false -Wrestrict warnings inside std::string's operator+ (GCC PR 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GSL REQUIRED)
find_package(GTest REQUIRED)
find_package(OpenMP)

# Provenance written into every result file: the build flags here, the commit at every build
# (engine/version.cmake).
string(JOIN " " DENSUS_FP_TEXT ${DENSUS_FP_OPTIONS})
set(DENSUS_BUILD_FLAGS "${CMAKE_BUILD_TYPE} ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} ${DENSUS_FP_TEXT}")

enable_testing()
add_subdirectory(engine)
add_subdirectory(analysis)
add_subdirectory(tests)

add_executable(densus_bench bench/densus_bench.cpp)
target_link_libraries(densus_bench PRIVATE densus_engine)
add_subdirectory(figures)
add_subdirectory(campaigns)
