add_library(irslam_engine
  bounce_controller.cc
  controller.cc
  convex_pieces.cc
  ir_sensor.cc
  scripted_controller.cc
  simulation.cc
  wall_follower.cc
  wheel.cc
)
add_library(irslam::engine ALIAS irslam_engine)
target_link_libraries(irslam_engine PUBLIC irslam::worlds PRIVATE box2d::box2d)
target_compile_features(irslam_engine PUBLIC cxx_std_20)
irslam_warnings(irslam_engine)
