# slam: Eigen only (SPEC §2). It never sees Box2D, JSON or OpenGL.
add_library(irslam_slam
  chi_square.cc
  corner_model.cc
  dead_reckoning.cc
  delayed_wall_init.cc
  ekf_slam.cc
  evaluation.cc
  feature_init.cc
  motion_model.cc
  oracle_ekf.cc
  wall_model.cc
)
add_library(irslam::slam ALIAS irslam_slam)
target_link_libraries(irslam_slam PUBLIC irslam::core Eigen3::Eigen)
target_compile_features(irslam_slam PUBLIC cxx_std_20)
irslam_warnings(irslam_slam)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario.cmake OPTIONAL)
