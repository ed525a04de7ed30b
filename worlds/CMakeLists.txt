add_library(irslam_worlds
  world.cc
)
add_library(irslam::worlds ALIAS irslam_worlds)
target_link_libraries(irslam_worlds
  PUBLIC irslam::core
  PRIVATE nlohmann_json::nlohmann_json Boost::headers)
target_compile_features(irslam_worlds PUBLIC cxx_std_20)
irslam_warnings(irslam_worlds)
# World authoring (importers, generator, lint) lives in its own list.
include(${CMAKE_CURRENT_SOURCE_DIR}/authoring.cmake OPTIONAL)
