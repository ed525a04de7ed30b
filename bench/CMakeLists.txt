# Google Benchmark targets, one file per module (bench/<module>.cmake) once it exists.
foreach(module engine slam render scenario apps video)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake OPTIONAL)
endforeach()
