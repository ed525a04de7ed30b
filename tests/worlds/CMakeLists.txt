irslam_test(NAME worlds_world_loader_test SOURCES world_loader_test.cc LIBS irslam::worlds)
irslam_test(NAME worlds_true_map_test SOURCES true_map_test.cc LIBS irslam::worlds)
irslam_test(NAME worlds_polygon_test SOURCES polygon_test.cc LIBS irslam::worlds)
# World authoring (worlds/authoring/): R2V importer, apartment generator, geometry lint.
irslam_test(NAME authoring_test
  SOURCES
    authoring/r2v_import_test.cc
    authoring/world_generator_test.cc
    authoring/world_lint_test.cc
    authoring/world_lint_trap_test.cc
  LIBS irslam::worlds)
# Coverage geometry (issue 11): the floor a round robot can reach from its start.
irslam_test(NAME worlds_reachable_floor_test SOURCES reachable_floor_test.cc LIBS irslam::worlds)
