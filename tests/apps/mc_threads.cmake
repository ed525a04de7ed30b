# `irslam mc` on several threads (issue 14): byte-identical to one thread.
irslam_test(NAME apps_mc_threads_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/mc_threads_test.cc
  LIBS irslam::app
  RUNS_IRSLAM)
