# Physics-plus-SLAM loop tests of scenario based data association (issue 5): its acceptance
# checks on seed 1 (about 1 s for all three rooms, so they run with `make test`). The spread
# over seeds 1–12 is measured by scripts/scenario_vs_oracle.py (README, "Scenario SLAM").
irslam_test(NAME scenario_loop_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario_loop_test.cc
  LIBS irslam::app)
# Diagnostics (not a test): scenario association scored beam by beam against ground truth
# (`build/tests/apps/association_audit WORLD.json --seed N`, issue 10).
add_executable(association_audit ${CMAKE_CURRENT_LIST_DIR}/association_audit.cc)
target_link_libraries(association_audit PRIVATE irslam::app)
irslam_warnings(association_audit)
