add_library(irslam_render
  render.cc
)
add_library(irslam::render ALIAS irslam_render)
target_link_libraries(irslam_render PUBLIC irslam::worlds PRIVATE PkgConfig::OSMESA)
target_include_directories(irslam_render PRIVATE ${STB_INCLUDE_DIR})
target_compile_features(irslam_render PUBLIC cxx_std_20)
irslam_warnings(irslam_render)
