add_library(irslam_engine
  bounce_controller.cc
  convex_pieces.cc
  ir_sensor.cc
  make_controller.cc
  scripted_controller.cc
  simulation.cc
  swept_floor_memory.cc
  trap_detector.cc
  vacuum_controller.cc
  wall_follow_law.cc
  wall_follower.cc
  wheel.cc
  wheel_command.cc
)
add_library(irslam::engine ALIAS irslam_engine)
target_link_libraries(irslam_engine PUBLIC irslam::worlds PRIVATE box2d::box2d)
target_compile_features(irslam_engine PUBLIC cxx_std_20)
irslam_warnings(irslam_engine)
