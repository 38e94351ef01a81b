# Run at every build by the target densus_version (engine/CMakeLists.txt): the commit of the
# sources as they are now, not at configure time, so that a `cmake --build` after a commit does
# not stamp results with the commit before. configure_file rewrites version.cpp only when its
# text changes, so an unchanged commit rebuilds nothing.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE DENSUS_GIT_VERSION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DENSUS_GIT_VERSION)
  set(DENSUS_GIT_VERSION "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
