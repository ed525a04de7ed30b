# Target-scoped warnings for irslam's own code (no global flags).
function(irslam_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()

# Adds a gtest executable and registers its tests with CTest.
#   irslam_test(NAME name SOURCES a.cc b.cc LIBS irslam::engine [LABELS target] [RUNS_IRSLAM])
# RUNS_IRSLAM: the test runs the irslam program as a user would — it gets IRSLAM_EXE (the
# program's path), is built after it, and may include headers of the tests ("tests/...").
# Tests labelled `target` check an acceptance target that is not met yet: `make test` leaves
# them out (ctest -LE target), `make targets` runs them (README, "Open targets").
include(GoogleTest)
function(irslam_test)
  cmake_parse_arguments(T "RUNS_IRSLAM" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    IRSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    IRSLAM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  irslam_warnings(${T_NAME})
  if(T_RUNS_IRSLAM)
    target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${T_NAME} PRIVATE IRSLAM_EXE="$<TARGET_FILE:irslam>")
    add_dependencies(${T_NAME} irslam)
  endif()
  if(T_LABELS)
    gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS "${T_LABELS}")
  else()
    gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
