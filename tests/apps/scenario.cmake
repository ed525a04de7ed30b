# Physics-plus-SLAM loop tests of scenario based data association (issue 5).
irslam_test(NAME scenario_loop_test
  SOURCES scenario_loop_test.cc
  LIBS irslam::app)
