add_library(irslam_slam_synthetic STATIC synthetic_sim.cc)
target_link_libraries(irslam_slam_synthetic PUBLIC irslam::slam)
irslam_warnings(irslam_slam_synthetic)

irslam_test(NAME slam_test
  SOURCES
    chi_square_test.cc
    corner_model_test.cc
    ekf_slam_test.cc
    evaluation_test.cc
    feature_init_test.cc
    motion_model_test.cc
    oracle_ekf_test.cc
    wall_model_test.cc
  LIBS irslam_slam_synthetic)

include(${CMAKE_CURRENT_SOURCE_DIR}/scenario.cmake OPTIONAL)
