# Physics-plus-SLAM loop tests of scenario based data association (issue 5): its acceptance
# targets, not all met yet (the L-room's ATE is 2.4× the oracle's, the target 2×), so they run
# under `make targets`, not `make test`.
irslam_test(NAME scenario_loop_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario_loop_test.cc
  LIBS irslam::app
  LABELS target)
