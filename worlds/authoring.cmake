# World authoring: the R2V floor-plan importer, the apartment generator and the geometry lint.
target_sources(irslam_worlds PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/r2v_import.cc
  ${CMAKE_CURRENT_LIST_DIR}/world_generator.cc
  ${CMAKE_CURRENT_LIST_DIR}/world_lint.cc
)
