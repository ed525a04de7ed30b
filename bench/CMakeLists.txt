# Google Benchmark targets, one file per module (bench/<module>.cmake), each required.
foreach(module engine slam render scenario apps video)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
endforeach()
