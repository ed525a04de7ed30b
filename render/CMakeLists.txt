# irslam::render — OSMesa offscreen drawing of Scenes, PNG and video output, world previews.
add_library(irslam_render
  demo_scene.cc
  draw_list.cc
  layout.cc
  png.cc
  png_writer_pool.cc
  renderer.cc
  scene_painter.cc
  video_writer.cc
  world_preview.cc
)
add_library(irslam::render ALIAS irslam_render)
find_package(Threads REQUIRED)
target_link_libraries(irslam_render PUBLIC irslam::worlds Threads::Threads PRIVATE PkgConfig::OSMESA)
target_include_directories(irslam_render PRIVATE ${STB_INCLUDE_DIR})
target_compile_features(irslam_render PUBLIC cxx_std_20)
irslam_warnings(irslam_render)
