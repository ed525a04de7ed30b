irslam_test(NAME slam_test
  SOURCES
    motion_model_test.cc
    corner_model_test.cc
    feature_init_test.cc
    wall_model_test.cc
  LIBS irslam::slam)
