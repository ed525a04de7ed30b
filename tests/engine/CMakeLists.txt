irslam_test(NAME engine_test
  SOURCES kinematics_test.cc slip_test.cc
  LIBS irslam::engine)
