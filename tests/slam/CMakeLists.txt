add_library(irslam_slam_synthetic STATIC synthetic_sim.cc)
target_link_libraries(irslam_slam_synthetic PUBLIC irslam::slam)
irslam_warnings(irslam_slam_synthetic)

irslam_test(NAME slam_test
  SOURCES
    association_evaluation_test.cc
    chi_square_test.cc
    contact_slip_test.cc
    corner_model_test.cc
    delayed_wall_init_test.cc
    ekf_compressed_test.cc
    ekf_slam_test.cc
    feature_init_test.cc
    map_evaluation_test.cc
    rectilinear_test.cc
    motion_model_test.cc
    oracle_ekf_test.cc
    trajectory_evaluation_test.cc
    wall_model_test.cc
  LIBS irslam_slam_synthetic)

# Scenario based data association on constructed scans (pure Eigen, no engine).
irslam_test(NAME scenario_test
  SOURCES scenario/branch_merge_test.cc scenario/scenario_estimator_test.cc
    scenario/scenario_replay_test.cc
  LIBS irslam::slam)
