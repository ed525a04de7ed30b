# The researcher's workflow (issue 12): evo-ready trajectories, Monte Carlo results, shards,
# reproducible runs. Program-level tests run the irslam executable as a user would.
irslam_test(NAME apps_workflow_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/tum_trajectory_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/mc_sums_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/mc_command_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/mc_report_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/cli_hints_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/reproducibility_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/run_config_io_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/run_config_hostile_test.cc
  LIBS irslam::app
  RUNS_IRSLAM)

# The library as a package (cmake/IrslamInstall.cmake): an out-of-tree example builds against
# `cmake --install` output and runs.
add_test(NAME InstallPackageTest.OutOfTreeExampleBuildsAgainstTheInstalledPackage
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/install_package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(apps_workflow_test PRIVATE nlohmann_json::nlohmann_json)
