add_library(irslam_worlds
  polygon.cc
  true_map.cc
  world.cc
  world_loader.cc
)
add_library(irslam::worlds ALIAS irslam_worlds)
target_link_libraries(irslam_worlds
  PUBLIC irslam::core
  PRIVATE nlohmann_json::nlohmann_json Boost::headers)
# Boost 1.74 rescales coordinates to an integer grid for robustness by default, which moves
# union vertices by ~1e-7 m; without it axis-aligned wall corners come out exact.
target_compile_definitions(irslam_worlds PRIVATE BOOST_GEOMETRY_NO_ROBUSTNESS)
target_compile_features(irslam_worlds PUBLIC cxx_std_20)
irslam_warnings(irslam_worlds)
# World authoring (importers, generator, lint) lives in its own list.
include(${CMAKE_CURRENT_SOURCE_DIR}/authoring.cmake OPTIONAL)
