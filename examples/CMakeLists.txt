# Examples: one file, one idea (examples/README.md). Added as they land.
include(${CMAKE_CURRENT_SOURCE_DIR}/examples.cmake OPTIONAL)
