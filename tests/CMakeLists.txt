# One folder per module, mirroring the source tree. A module's folder is added once it exists.
foreach(module core worlds engine slam render apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
