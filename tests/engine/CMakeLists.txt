irslam_test(NAME engine_test
  SOURCES controller_test.cc convex_pieces_test.cc determinism_test.cc ir_sensor_test.cc
    kinematics_test.cc simulation_test.cc slip_test.cc swept_floor_memory_test.cc
    trap_detector_test.cc vacuum_controller_test.cc wheel_test.cc
  LIBS irslam::engine)
# Ten simulated minutes of wall following in every shipped world.
irslam_test(NAME engine_wall_follow_test
  SOURCES wall_follow_test.cc
  LIBS irslam::engine)
