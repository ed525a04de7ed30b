# The application layer: the run loop, metrics and output files, the subcommands. A library
# so the loop tests (tests/apps) drive exactly what the program runs.
add_library(irslam_app
  commands.cc
  value_checks.cc
  coverage.cc
  coverage_command.cc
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
  tum_trajectory.cc
  mc_sums.cc
  mc_report.cc
  file_hash.cc
  cli_hints.cc
  version.cc
  run_config_io.cc
  script_json.cc
)
add_library(irslam::app ALIAS irslam_app)
target_link_libraries(irslam_app
  PUBLIC irslam::engine irslam::slam irslam::render CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_compile_features(irslam_app PUBLIC cxx_std_20)
irslam_warnings(irslam_app)

# scripts/mc_plots.py is built into the program (apps/mc_plots_script.h.in), so `irslam mc`
# draws its plots wherever it is installed; editing the script re-runs CMake.
set(IRSLAM_MC_PLOTS_PY ${PROJECT_SOURCE_DIR}/scripts/mc_plots.py)
file(READ ${IRSLAM_MC_PLOTS_PY} IRSLAM_MC_PLOTS_SCRIPT)
configure_file(mc_plots_script.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/irslam_mc_plots_script.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${IRSLAM_MC_PLOTS_PY})
target_include_directories(irslam_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The version: `git describe` of the tree at every build (apps/version.h).
add_custom_target(irslam_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/irslam_version.h
          -P ${PROJECT_SOURCE_DIR}/cmake/IrslamVersion.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/irslam_version.h
  COMMENT "irslam version from git describe")
add_dependencies(irslam_app irslam_version)

add_executable(irslam main.cc)
target_link_libraries(irslam PRIVATE irslam::app)
irslam_warnings(irslam)
