# Scenario based data association on constructed scans (pure Eigen, no engine).
irslam_test(NAME scenario_test
  SOURCES scenario_estimator_test.cc
  LIBS irslam::slam)
