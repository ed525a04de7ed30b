# render_bench: frames per second of the OSMesa renderer at 1280×720 (issue 4).
add_executable(render_bench ${CMAKE_CURRENT_SOURCE_DIR}/render_bench.cc)
target_link_libraries(render_bench PRIVATE irslam::render benchmark::benchmark)
irslam_warnings(render_bench)
