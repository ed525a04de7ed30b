irslam_test(NAME core_test SOURCES angle_test.cc random_test.cc LIBS irslam::core)
