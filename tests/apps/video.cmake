# The video path of `irslam run` on a real run (issue 14).
irslam_test(NAME apps_video_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/video_frames_test.cc
  LIBS irslam::app)
