# Scenario based data association (SPEC §5.5), part of irslam_slam.
target_sources(irslam_slam PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/scenario_estimator.cc
  ${CMAKE_CURRENT_LIST_DIR}/scenario_hypothesis.cc
)
