# `irslam mc` on several threads (issue 14): byte-identical to one thread.
irslam_test(NAME apps_mc_threads_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/mc_threads_test.cc
  LIBS irslam::app)
target_include_directories(apps_mc_threads_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(apps_mc_threads_test PRIVATE IRSLAM_EXE="$<TARGET_FILE:irslam>")
add_dependencies(apps_mc_threads_test irslam)
