// Tests render/video_writer.h: real encodes checked with ffprobe, and clear errors when
// ffmpeg is missing or fails.
#include "render/video_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "render/demo_scene.h"
#include "render/frame_clock.h"
#include "render/render_error.h"
#include "render/renderer.h"

namespace irslam::render {
namespace {

// `ffprobe` key=value output for the first video stream, frames counted by decoding.
std::map<std::string, std::string> Probe(const std::string& path) {
  const std::string cmd =
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,pix_fmt,nb_read_frames -of default=noprint_wrappers=1 '" +
      path + "' 2>&1";
  std::map<std::string, std::string> out;
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    const auto eq = s.find('=');
    if (eq != std::string::npos) out[s.substr(0, eq)] = s.substr(eq + 1);
  }
  pclose(p);
  return out;
}

// Runs a fake 200 Hz physics loop for `duration_s` and writes every frame the clock asks for.
std::int64_t WriteRun(const std::string& path, double duration_s, double fps, double speedup,
                      int w, int h) {
  RendererOptions ro;
  ro.width_px = w;
  ro.height_px = h;
  Renderer renderer(ro);
  VideoOptions vo;
  vo.path = path;
  vo.width_px = w;
  vo.height_px = h;
  vo.fps = fps;
  VideoWriter video(vo);
  FrameClock clock(fps, speedup);
  Image frame;
  const double dt_s = 0.005;
  const int steps = static_cast<int>(std::lround(duration_s / dt_s));
  for (int n = 0; n <= steps; ++n) {
    const double t = n * dt_s;
    while (clock.Due(t)) {
      renderer.Render(MakeDemoScene(t / duration_s), &frame);
      video.AddFrame(frame);
      clock.Advance();
    }
  }
  video.Close();
  return video.frames_written();
}

TEST(VideoWriterTest, Mp4IsH264Yuv420pWithOneFramePerClockTick) {
  VideoWriter::CheckFfmpeg("ffmpeg", VideoFormat::kMp4);
  const std::string path = ::testing::TempDir() + "render_video_test.mp4";
  // 3 s simulated at speed-up 1.5, 10 fps: frames at 0, 0.15, …, 3.0 s ⇒ 3 / 0.15 + 1 = 21.
  const std::int64_t written = WriteRun(path, 3.0, 10.0, 1.5, 320, 180);
  EXPECT_EQ(written, 21);
  const auto probe = Probe(path);
  EXPECT_EQ(probe.count("codec_name") ? probe.at("codec_name") : "", "h264");
  EXPECT_EQ(probe.count("pix_fmt") ? probe.at("pix_fmt") : "", "yuv420p");
  EXPECT_EQ(probe.count("width") ? probe.at("width") : "", "320");
  EXPECT_EQ(probe.count("height") ? probe.at("height") : "", "180");
  EXPECT_EQ(probe.count("nb_read_frames") ? probe.at("nb_read_frames") : "", "21");
}

TEST(VideoWriterTest, GifHasTheSameFrameCount) {
  VideoWriter::CheckFfmpeg("ffmpeg", VideoFormat::kGif);
  const std::string path = ::testing::TempDir() + "render_video_test.gif";
  // 2 s at speed-up 4, 5 fps: one frame per 0.8 s ⇒ 0, 0.8, 1.6 ⇒ 3 frames.
  EXPECT_EQ(WriteRun(path, 2.0, 5.0, 4.0, 160, 90), 3);
  const auto probe = Probe(path);
  EXPECT_EQ(probe.count("codec_name") ? probe.at("codec_name") : "", "gif");
  EXPECT_EQ(probe.count("width") ? probe.at("width") : "", "160");
  EXPECT_EQ(probe.count("nb_read_frames") ? probe.at("nb_read_frames") : "", "3");
}

TEST(VideoWriterTest, MissingFfmpegIsAClearErrorBeforeAnyFrame) {
  try {
    VideoWriter::CheckFfmpeg("/nonexistent/bin/ffmpeg");
    FAIL() << "no exception";
  } catch (const RenderError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/nonexistent/bin/ffmpeg"), std::string::npos) << m;
    EXPECT_NE(m.find("cannot run"), std::string::npos) << m;
  }
  VideoOptions o;
  o.path = ::testing::TempDir() + "never.mp4";
  o.ffmpeg = "/nonexistent/bin/ffmpeg";
  EXPECT_THROW(VideoWriter{o}, RenderError);
}

TEST(VideoWriterTest, FfmpegThatFailsIsReported) {
  // `false` runs but exits 1: the check must not pass it.
  try {
    VideoWriter::CheckFfmpeg("false");
    FAIL() << "no exception";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot encode"), std::string::npos) << e.what();
  }
}

TEST(VideoWriterTest, UnwritableOutputFailsAtTheLatestOnClose) {
  VideoOptions o;
  o.path = "/nonexistent-dir/out.mp4";
  o.width_px = 64;
  o.height_px = 36;
  Image frame{64, 36, std::vector<std::uint8_t>(64 * 36 * 3, 128)};
  EXPECT_THROW(
      {
        VideoWriter w(o);
        for (int k = 0; k < 3; ++k) w.AddFrame(frame);
        w.Close();
      },
      RenderError);
}

TEST(VideoWriterTest, RejectsWrongFrameSizeAndUnknownFormat) {
  EXPECT_EQ(VideoWriter::FormatForPath("out/RUN.MP4"), VideoFormat::kMp4);
  EXPECT_EQ(VideoWriter::FormatForPath("a.gif"), VideoFormat::kGif);
  EXPECT_THROW(VideoWriter::FormatForPath("a.avi"), RenderError);
  VideoOptions o;
  o.path = ::testing::TempDir() + "size.mp4";
  o.width_px = 64;
  o.height_px = 36;
  VideoWriter w(o);
  Image wrong{32, 36, std::vector<std::uint8_t>(32 * 36 * 3, 0)};
  EXPECT_THROW(w.AddFrame(wrong), RenderError);
  w.AddFrame(Image{64, 36, std::vector<std::uint8_t>(64 * 36 * 3, 0)});
  w.Close();
  EXPECT_EQ(w.frames_written(), 1);
}

}  // namespace
}  // namespace irslam::render
