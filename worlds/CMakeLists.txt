# irslam::worlds — the world model: JSON loading and validation, the true map, and the
# authoring tools in authoring/ (R2V floor-plan importer, apartment generator, lint).
add_library(irslam_worlds
  polygon.cc
  reachable_floor.cc
  true_map.cc
  world.cc
  json_source.cc
  world_schema.cc
  world_loader.cc
  world_writer.cc
  authoring/r2v_import.cc
  authoring/world_generator.cc
  authoring/world_lint.cc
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
