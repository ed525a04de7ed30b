# scenario_bench: wall time of the same run with scenario vs oracle association (ratio).
add_executable(scenario_bench ${CMAKE_CURRENT_LIST_DIR}/scenario_bench.cc)
target_link_libraries(scenario_bench PRIVATE irslam::app benchmark::benchmark)
target_compile_definitions(scenario_bench PRIVATE IRSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
irslam_warnings(scenario_bench)
