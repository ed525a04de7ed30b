irslam_test(NAME core_test SOURCES angle_test.cc bounded_read_test.cc number_text_test.cc pipe_write_test.cc child_process_test.cc random_test.cc
  LIBS irslam::core)
