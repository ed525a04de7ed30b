irslam_test(NAME apps_loop_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/slam_loop_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/consistency_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/odometry_calibration_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/worlds_loop_test.cc
  LIBS irslam::app)
irslam_test(NAME apps_cli_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/cli_test.cc
  LIBS irslam::app
  RUNS_IRSLAM)
