# Physics-plus-SLAM loop tests and program tests: they drive exactly what `irslam run` runs.
# Each list is required: a missing one fails the configure instead of dropping its tests.
include(${CMAKE_CURRENT_SOURCE_DIR}/apps.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/workflow.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/video.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/mc_threads.cmake)
# Floor coverage and the robot-vacuum controller in the trap worlds (issue 11).
irslam_test(NAME apps_coverage_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/coverage_test.cc
  LIBS irslam::app)
irslam_test(NAME apps_coverage_target_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/coverage_targets_test.cc
  LIBS irslam::app
  LABELS target)
# The estimator with other IR layouts than the default right-side pair (issue 11).
irslam_test(NAME apps_sensor_layout_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/sensor_layout_test.cc
  LIBS irslam::app)
irslam_test(NAME apps_sensor_layout_target_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/sensor_layout_test.cc
  LIBS irslam::app
  LABELS target)
target_compile_definitions(apps_sensor_layout_target_test PRIVATE IRSLAM_LAYOUT_TARGETS)
# Long-run health (issue 13): streamed steps, covariance at every step, memory over duration.
irslam_test(NAME apps_long_run_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/long_run_test.cc
  LIBS irslam::app
  RUNS_IRSLAM)
