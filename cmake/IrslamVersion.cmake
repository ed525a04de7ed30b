# Writes OUT (a header) with the version the program reports: the project version and
# `git describe --always --dirty --tags` of SOURCE_DIR at build time (or "no git" outside a
# git checkout). Run at every build by the irslam_version target (apps/CMakeLists.txt); the
# header is rewritten only when the text changes, so an unchanged tree recompiles nothing.
#   cmake -DSOURCE_DIR=… -DOUT=… -DPROJECT_VERSION=… -P IrslamVersion.cmake
find_package(Git QUIET)
set(describe "no git")
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} describe --always --dirty --tags
                  OUTPUT_VARIABLE out RESULT_VARIABLE rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND out)
    set(describe "${out}")
  endif()
endif()
set(text "// Generated at build time by cmake/IrslamVersion.cmake: do not edit.\n#pragma once\n\n#define IRSLAM_VERSION \"${PROJECT_VERSION}\"\n#define IRSLAM_GIT_DESCRIBE \"${describe}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
