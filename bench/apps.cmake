# apps_bench: the real-time factor of the whole loop (physics → sensors → estimator).
add_executable(apps_bench ${CMAKE_CURRENT_LIST_DIR}/apps_bench.cc)
target_link_libraries(apps_bench PRIVATE irslam::app benchmark::benchmark)
target_compile_definitions(apps_bench PRIVATE IRSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
irslam_warnings(apps_bench)

# loop_profile: one world's loop for perf (prints CPU s, real-time factor, scenario counters).
add_executable(loop_profile ${CMAKE_CURRENT_LIST_DIR}/loop_profile.cc)
target_link_libraries(loop_profile PRIVATE irslam::app)
target_compile_definitions(loop_profile PRIVATE IRSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
irslam_warnings(loop_profile)
