irslam_test(NAME core_test SOURCES angle_test.cc bounded_read_test.cc random_test.cc LIBS irslam::core)
