irslam_test(NAME engine_test
  SOURCES ir_sensor_test.cc kinematics_test.cc slip_test.cc
  LIBS irslam::engine)
