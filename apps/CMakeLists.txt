add_executable(irslam main.cc)
target_link_libraries(irslam PRIVATE irslam::engine irslam::slam irslam::render CLI11::CLI11 nlohmann_json::nlohmann_json)
irslam_warnings(irslam)
