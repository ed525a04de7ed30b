# World authoring tests: R2V importer, apartment generator, geometry lint.
irslam_test(NAME authoring_test
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/r2v_import_test.cc
    ${CMAKE_CURRENT_LIST_DIR}/world_generator_test.cc
    ${CMAKE_CURRENT_LIST_DIR}/world_lint_test.cc
  LIBS irslam::worlds)
