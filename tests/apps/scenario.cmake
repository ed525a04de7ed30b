# Physics-plus-SLAM loop tests of scenario based data association (issue 5): its acceptance
# checks on seed 1 (about 1 s for all three rooms, so they run with `make test`). The spread
# over seeds 1–12 is measured by scripts/scenario_vs_oracle.py (README, "Scenario SLAM").
irslam_test(NAME scenario_loop_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario_loop_test.cc
  LIBS irslam::app)
