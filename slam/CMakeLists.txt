# slam: Eigen only (SPEC §2). It never sees Box2D, JSON or OpenGL. The scenario/ folder is
# scenario based data association (SPEC §5.5, namespace irslam::slam::scenario), part of
# this target.
add_library(irslam_slam
  association_evaluation.cc
  chi_square.cc
  corner_init.cc
  corner_model.cc
  dead_reckoning.cc
  delayed_wall_init.cc
  ekf_slam.cc
  estimator_def.cc
  feature_init.cc
  map_conversion.cc
  map_evaluation.cc
  map_lines.cc
  motion_model.cc
  oracle_ekf.cc
  rectilinear.cc
  trajectory_evaluation.cc
  wall_model.cc
  scenario/branch.cc
  scenario/branch_merge.cc
  scenario/candidates.cc
  scenario/children.cc
  scenario/line_fusion.cc
  scenario/new_corner.cc
  scenario/scenario_estimator.cc
  scenario/wall_tracks.cc
)
add_library(irslam::slam ALIAS irslam_slam)
target_link_libraries(irslam_slam PUBLIC irslam::core Eigen3::Eigen)
target_compile_features(irslam_slam PUBLIC cxx_std_20)
irslam_warnings(irslam_slam)
