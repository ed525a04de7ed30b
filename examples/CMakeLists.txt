# Examples: one file, one idea (examples/README.md); the list is required.
include(${CMAKE_CURRENT_SOURCE_DIR}/examples.cmake)
