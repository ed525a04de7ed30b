# The application layer: the run loop, metrics and output files, the subcommands. A library
# so the loop tests (tests/apps) drive exactly what the program runs.
add_library(irslam_app
  commands.cc
  output_guard.cc
  progress_bar.cc
  run_loop.cc
  run_metrics.cc
  run_outputs.cc
  run_command.cc
  mc_command.cc
  monte_carlo.cc
  calibrate_command.cc
  odometry_calibration.cc
  world_commands.cc
  scene_builder.cc
)
add_library(irslam::app ALIAS irslam_app)
target_link_libraries(irslam_app
  PUBLIC irslam::engine irslam::slam irslam::render CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_features(irslam_app PUBLIC cxx_std_20)
irslam_warnings(irslam_app)

add_executable(irslam main.cc)
target_link_libraries(irslam PRIVATE irslam::app)
irslam_warnings(irslam)
