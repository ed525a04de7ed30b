# video_bench: frames per second of the video path of a real run (issue 14), the renderer
# alone and `irslam run --video` end to end.
add_executable(video_bench ${CMAKE_CURRENT_LIST_DIR}/video_bench.cc)
target_link_libraries(video_bench PRIVATE irslam::app benchmark::benchmark)
target_compile_definitions(video_bench PRIVATE IRSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
irslam_warnings(video_bench)
