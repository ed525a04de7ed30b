# Physics-plus-SLAM loop tests and program tests: they drive exactly what `irslam run` runs.
include(${CMAKE_CURRENT_SOURCE_DIR}/apps.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/workflow.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/video.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mc_threads.cmake OPTIONAL)
