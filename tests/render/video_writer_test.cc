// Tests render/video_writer.h: real encodes checked with ffprobe, and clear errors when
// ffmpeg is missing or fails.
#include "render/video_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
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

// The frames of an .mp4, decoded by ffmpeg to rgb24.
std::vector<Image> DecodeFrames(const std::string& path, int w, int h) {
  const std::string cmd = "ffmpeg -v error -i '" + path + "' -f rawvideo -pix_fmt rgb24 - 2>/dev/null";
  std::vector<Image> frames;
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return frames;
  const std::size_t bytes = static_cast<std::size_t>(w) * h * 3;
  for (;;) {
    Image img{w, h, std::vector<std::uint8_t>(bytes)};
    if (std::fread(img.rgb.data(), 1, bytes, p) != bytes) break;
    frames.push_back(std::move(img));
  }
  pclose(p);
  return frames;
}

// A picture of six flat colour bands and a 32 px square of the seventh colour at column x0.
Image Bands(int w, int h, int square_x0) {
  const std::uint8_t colours[7][3] = {{255, 255, 255}, {0, 0, 0},     {213, 94, 0},   {0, 114, 178},
                                      {0, 158, 115},   {240, 228, 66}, {204, 121, 167}};
  Image img{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool square = x >= square_x0 && x < square_x0 + 32 && y >= 8 && y < 40;
      const std::uint8_t* c = colours[square ? 6 : (x * 6) / w];
      std::copy(c, c + 3, img.rgb.begin() + (static_cast<std::size_t>(y) * w + x) * 3);
    }
  }
  return img;
}

TEST(VideoWriterTest, Mp4FramesDecodeToTheirColoursWhereverTheyChanged) {
  // The writer converts to BT.709 yuv420p itself, only in the blocks that changed since the
  // last frame, and tags the stream: decoded, every frame must show its own colours — the
  // bands, and the square where it is now, not where it was.
  // Both with one x264 thread (the default) and with x264's own frame threads.
  VideoWriter::CheckFfmpeg("ffmpeg", VideoFormat::kMp4);
  for (const int threads : {1, 0}) {
    SCOPED_TRACE("x264_threads " + std::to_string(threads));
    const std::string path = ::testing::TempDir() + "render_video_colours.mp4";
    const int w = 192, h = 96;
    VideoOptions o;
    o.path = path;
    o.width_px = w;
    o.height_px = h;
    o.crf = 10;
    o.x264_threads = threads;
    std::vector<Image> sent;
    {
      VideoWriter video(o);
      for (int k = 0; k < 8; ++k) {
        sent.push_back(Bands(w, h, 8 + 16 * k));
        video.AddFrame(sent.back());
      }
      video.Close();
    }
    const std::vector<Image> got = DecodeFrames(path, w, h);
    ASSERT_EQ(got.size(), sent.size());
    for (std::size_t k = 0; k < got.size(); ++k) {
      int worst = 0;
      // Sample points inside the flat areas (chroma is shared by 2×2 blocks, and x264 smooths
      // edges): every 8th pixel at least 4 px from any colour edge.
      for (int y = 4; y < h - 4; y += 8) {
        for (int x = 4; x < w - 4; x += 8) {
          bool flat = true;
          const Rgb c = sent[k].at(x, y);
          for (int dy = -4; dy <= 4 && flat; ++dy) {
            for (int dx = -4; dx <= 4 && flat; ++dx) flat = sent[k].at(x + dx, y + dy) == c;
          }
          if (!flat) continue;
          const Rgb d = got[k].at(x, y);
          worst = std::max({worst, std::abs(d.r - c.r), std::abs(d.g - c.g), std::abs(d.b - c.b)});
        }
      }
      EXPECT_LE(worst, 6) << "frame " << k;
    }
  }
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
  VideoOptions negative_threads;
  negative_threads.path = ::testing::TempDir() + "threads.mp4";
  negative_threads.x264_threads = -1;
  EXPECT_THROW(VideoWriter{negative_threads}, RenderError);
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
