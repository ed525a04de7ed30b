# Physics-plus-SLAM loop tests and program tests: they drive exactly what `irslam run` runs.
# Each list is required: a missing one fails the configure instead of dropping its tests.
include(${CMAKE_CURRENT_SOURCE_DIR}/apps.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/workflow.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/video.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/mc_threads.cmake)
