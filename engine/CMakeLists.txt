add_library(irslam_engine
  engine.cc
)
add_library(irslam::engine ALIAS irslam_engine)
target_link_libraries(irslam_engine PUBLIC irslam::worlds PRIVATE box2d::box2d)
target_compile_features(irslam_engine PUBLIC cxx_std_20)
irslam_warnings(irslam_engine)
