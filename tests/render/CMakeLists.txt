irslam_test(NAME render_frame_clock_test SOURCES frame_clock_test.cc LIBS irslam::render)
irslam_test(NAME render_layout_test SOURCES layout_test.cc LIBS irslam::render)
irslam_test(NAME render_renderer_test SOURCES renderer_test.cc LIBS irslam::render)
irslam_test(NAME render_video_writer_test SOURCES video_writer_test.cc LIBS irslam::render)
