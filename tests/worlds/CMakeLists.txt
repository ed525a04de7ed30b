irslam_test(NAME worlds_world_loader_test SOURCES world_loader_test.cc LIBS irslam::worlds)
irslam_test(NAME worlds_true_map_test SOURCES true_map_test.cc LIBS irslam::worlds)
irslam_test(NAME worlds_polygon_test SOURCES polygon_test.cc LIBS irslam::worlds)
# World authoring tests (importer, generator, lint) live in their own list.
include(${CMAKE_CURRENT_SOURCE_DIR}/authoring.cmake OPTIONAL)
