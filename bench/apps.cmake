# apps_bench: the real-time factor of the whole loop (physics → sensors → estimator).
add_executable(apps_bench ${CMAKE_CURRENT_LIST_DIR}/apps_bench.cc)
target_link_libraries(apps_bench PRIVATE irslam::app benchmark::benchmark)
target_compile_definitions(apps_bench PRIVATE IRSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
irslam_warnings(apps_bench)
