# engine_bench: physics steps per second and the real-time factor of a 10-minute
# wall-following run (Google Benchmark; not a test, speed is never asserted).
add_executable(engine_bench ${CMAKE_CURRENT_LIST_DIR}/engine_bench.cc)
target_link_libraries(engine_bench PRIVATE irslam::engine benchmark::benchmark)
target_compile_definitions(engine_bench PRIVATE IRSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
irslam_warnings(engine_bench)
