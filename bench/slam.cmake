# slam_bench: cost of one EKF update and one prediction versus the number of map features
# (issue 3: the update grows as O(n²), the prediction as O(n)); speed is never asserted.
add_executable(slam_bench ${CMAKE_CURRENT_LIST_DIR}/slam_bench.cc)
target_link_libraries(slam_bench PRIVATE irslam::slam benchmark::benchmark)
irslam_warnings(slam_bench)
