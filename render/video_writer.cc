#include "render/video_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/child_process.h"
#include "core/pipe_write.h"
#include "render/render_error.h"

namespace irslam::render {
namespace {

std::string FormatNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// yuv420p subsamples chroma 2×2: odd sizes are padded by one black pixel.
int EvenUp(int n) { return n + (n % 2); }

// Bytes of one frame on ffmpeg's stdin.
std::size_t PipeFrameBytes(VideoFormat format, int w, int h) {
  if (format == VideoFormat::kGif) return static_cast<std::size_t>(w) * h * 3;
  const std::size_t y = static_cast<std::size_t>(EvenUp(w)) * EvenUp(h);
  return y + y / 2;
}

// The ffmpeg command line reading raw frames from stdin (yuv420p for .mp4, rgb24 for .gif)
// and writing `output` (`output_format` forces a muxer, e.g. "null" for the check).
std::vector<std::string> FfmpegArgs(const std::string& ffmpeg, VideoFormat format, int w, int h,
                                    double fps, int crf, const std::string& preset,
                                    const std::string& tune, int threads, const std::string& output,
                                    const std::string& output_format) {
  const bool mp4 = format == VideoFormat::kMp4;
  const int pw = mp4 ? EvenUp(w) : w, ph = mp4 ? EvenUp(h) : h;
  std::vector<std::string> a = {ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                "-f", "rawvideo", "-pix_fmt", mp4 ? "yuv420p" : "rgb24",
                                "-s", std::to_string(pw) + "x" + std::to_string(ph),
                                "-framerate", FormatNumber(fps), "-i", "-", "-an"};
  if (mp4) {
    a.insert(a.end(), {"-c:v", "libx264", "-preset", preset});
    if (!tune.empty()) a.insert(a.end(), {"-tune", tune});
    if (threads > 0) a.insert(a.end(), {"-threads", std::to_string(threads)});
    // The frames are BT.709 limited range (ConvertChanged); say so, so players do not guess.
    a.insert(a.end(), {"-crf", std::to_string(crf), "-pix_fmt", "yuv420p", "-color_range", "tv",
                       "-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc", "bt709",
                       "-movflags", "+faststart"});
  } else {
    a.insert(a.end(), {"-filter_complex",
                       "[0:v]split[a][b];[a]palettegen=stats_mode=full[p];"
                       "[b][p]paletteuse=dither=bayer:bayer_scale=3",
                       "-c:v", "gif", "-loop", "0"});
  }
  if (!output_format.empty()) a.insert(a.end(), {"-f", output_format});
  a.push_back(output);
  return a;
}

// Starts the program with a pipe on its stdin, stdout to /dev/null and stderr either
// inherited or captured, in a process group of its own (core/child_process.h: Ctrl-C reaches
// irslam alone, which stops and closes the pipe). Throws RenderError when it cannot be started.
Child Spawn(const std::vector<std::string>& args, bool capture_stderr) {
  ChildOptions options;
  options.stdout_to_null = true;
  options.capture_stderr = capture_stderr;
  options.own_process_group = true;
  const SpawnResult r = SpawnWithStdinPipe(args, options);
  if (r.failure == SpawnResult::Failure::kPipe) {
    throw RenderError(std::string("video: pipe() failed: ") + std::strerror(r.error));
  }
  if (!r.ok()) {
    throw RenderError("video: cannot run '" + args[0] + "': " + std::strerror(r.error) +
                      " (is ffmpeg installed and on PATH? Debian: apt-get install ffmpeg)");
  }
  return r.child;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

VideoFormat VideoWriter::FormatForPath(const std::string& path) {
  const std::string p = Lower(path);
  auto ends_with = [&](const std::string& ext) {
    return p.size() > ext.size() && p.compare(p.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (ends_with(".mp4")) return VideoFormat::kMp4;
  if (ends_with(".gif")) return VideoFormat::kGif;
  throw RenderError(path + ": unknown video format, expected a file name ending in .mp4 "
                    "(H.264) or .gif");
}

void VideoWriter::CheckFfmpeg(const std::string& ffmpeg, VideoFormat format) {
  constexpr int kSize = 16;
  const std::vector<std::string> args =
      FfmpegArgs(ffmpeg, format, kSize, kSize, 10.0, 20, "ultrafast", "", 1, "-", "null");
  Child child = Spawn(args, /*capture_stderr=*/true);
  std::vector<unsigned char> frame(PipeFrameBytes(format, kSize, kSize));
  for (std::size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<unsigned char>(i * 7);
  bool wrote = true;
  for (int k = 0; k < 2 && wrote; ++k) wrote = WriteAllToPipe(child.stdin_fd, frame.data(), frame.size());
  close(child.stdin_fd);
  std::string message;
  char buf[512];
  for (;;) {
    const ssize_t r = read(child.stderr_fd, buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    if (message.size() < 4000) message.append(buf, static_cast<std::size_t>(r));
  }
  close(child.stderr_fd);
  const int status = WaitForChild(child.pid);
  if (status != 0 || !wrote) {
    while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back()))) {
      message.pop_back();
    }
    const char* encoder = format == VideoFormat::kMp4 ? "H.264 (libx264)" : "GIF";
    throw RenderError("video: '" + ffmpeg + "' cannot encode " + encoder + " (exit status " +
                      std::to_string(status) + ")" +
                      (message.empty() ? std::string() : ": " + message));
  }
}

VideoWriter::VideoWriter(const VideoOptions& options)
    : options_(options), format_(FormatForPath(options.path)) {
  if (options.width_px <= 0 || options.height_px <= 0) {
    throw RenderError(options.path + ": video size must be positive, got " +
                      std::to_string(options.width_px) + "x" + std::to_string(options.height_px));
  }
  if (!(std::isfinite(options.fps) && options.fps > 0.0)) {
    throw RenderError(options.path + ": fps must be positive, got " + FormatNumber(options.fps));
  }
  if (options.x264_threads < 0) {
    throw RenderError(options.path + ": x264_threads must be 0 (x264's choice) or more, got " +
                      std::to_string(options.x264_threads));
  }
  if (options.queue_frames < 1) {
    throw RenderError(options.path + ": queue_frames must be at least 1, got " +
                      std::to_string(options.queue_frames));
  }
  const std::vector<std::string> args =
      FfmpegArgs(options.ffmpeg, format_, options.width_px, options.height_px, options.fps,
                 options.crf, options.x264_preset, options.x264_tune, options.x264_threads,
                 options.path, "");
  const Child child = Spawn(args, /*capture_stderr=*/false);
  pid_ = child.pid;
  stdin_fd_ = child.stdin_fd;
  // A pipe of one frame or more lets ffmpeg read a whole frame while the next is converted
  // (the default is 64 KiB; Linux allows up to /proc/sys/fs/pipe-max-size, 1 MiB).
  fcntl(stdin_fd_, F_SETPIPE_SZ, static_cast<int>(std::min<std::size_t>(
      1 << 20, PipeFrameBytes(format_, options.width_px, options.height_px))));
  const std::size_t frame_bytes = static_cast<std::size_t>(options.width_px) * options.height_px * 3;
  for (int k = 0; k < options.queue_frames; ++k) free_.emplace_back(frame_bytes);
  writer_ = std::thread([this] { WriterLoop(); });
}

VideoWriter::~VideoWriter() {
  if (writer_.joinable() || pid_ > 0) Finish();
}

void VideoWriter::AddFrame(const Image& frame) {
  if (closing_) throw RenderError(options_.path + ": video already closed");
  if (frame.width != options_.width_px || frame.height != options_.height_px ||
      frame.rgb.size() != static_cast<std::size_t>(frame.width) * frame.height * 3) {
    throw RenderError(options_.path + ": frame is " + std::to_string(frame.width) + "x" +
                      std::to_string(frame.height) + ", the video is " +
                      std::to_string(options_.width_px) + "x" + std::to_string(options_.height_px));
  }
  std::vector<std::uint8_t> buffer;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !free_.empty() || failed_; });
    if (!failed_) {
      buffer = std::move(free_.back());
      free_.pop_back();
    }
  }
  if (buffer.empty()) {
    const int e = write_errno_;
    const int status = Finish();
    throw RenderError(options_.path + ": ffmpeg stopped reading frames (" + std::strerror(e) +
                      ", exit status " + std::to_string(status) + "; its message is above)");
  }
  std::memcpy(buffer.data(), frame.rgb.data(), buffer.size());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(buffer));
  }
  cv_.notify_all();
  ++frames_;
}

void VideoWriter::WriterLoop() {
  for (;;) {
    std::vector<std::uint8_t> rgb;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;  // closing, everything written
      rgb = std::move(queue_.front());
      queue_.pop_front();
    }
    bool ok = true;
    if (format_ == VideoFormat::kMp4) {
      ConvertChanged(rgb);
      ok = WriteAllToPipe(stdin_fd_, yuv_.data(), yuv_.size());
    } else {
      ok = WriteAllToPipe(stdin_fd_, rgb.data(), rgb.size());
    }
    const int e = errno;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_.push_back(std::move(rgb));
      if (!ok) {
        failed_ = true;
        write_errno_ = e;
        queue_.clear();
      }
    }
    cv_.notify_all();
    if (!ok) return;
  }
}

namespace {

// BT.709 limited range in 16-bit fixed point (ITU-R BT.709-6 Table 4, 8-bit quantisation):
//   Y  = 16  + 219/255 · (0.2126 R + 0.7152 G + 0.0722 B)
//   Cb = 128 + 224/255 · (B − Y₀) / 1.8556,  Cr = 128 + 224/255 · (R − Y₀) / 1.5748
// with Y₀ = 0.2126 R + 0.7152 G + 0.0722 B (R, G, B in 0…255).
constexpr int Fix(double c) { return static_cast<int>(c * 65536.0 + (c < 0 ? -0.5 : 0.5)); }
constexpr double kYs = 219.0 / 255.0, kCs = 224.0 / 255.0;
constexpr int kYr = Fix(kYs * 0.2126), kYg = Fix(kYs * 0.7152), kYb = Fix(kYs * 0.0722);
constexpr int kUr = Fix(kCs * -0.2126 / 1.8556), kUg = Fix(kCs * -0.7152 / 1.8556),
              kUb = Fix(kCs * 0.5);
constexpr int kVr = Fix(kCs * 0.5), kVg = Fix(kCs * -0.7152 / 1.5748),
              kVb = Fix(kCs * -0.0722 / 1.5748);

std::uint8_t ToY(int r, int g, int b) {
  return static_cast<std::uint8_t>((kYr * r + kYg * g + kYb * b + (16 << 16) + (1 << 15)) >> 16);
}
// From the sums of a 2×2 block's four samples (the mean, so scaled by 1/4).
std::uint8_t ToCb(int r4, int g4, int b4) {
  return static_cast<std::uint8_t>((kUr * r4 + kUg * g4 + kUb * b4 + (128 << 18) + (1 << 17)) >> 18);
}
std::uint8_t ToCr(int r4, int g4, int b4) {
  return static_cast<std::uint8_t>((kVr * r4 + kVg * g4 + kVb * b4 + (128 << 18) + (1 << 17)) >> 18);
}

}  // namespace

void VideoWriter::ConvertChanged(const std::vector<std::uint8_t>& rgb) {
  const int w = options_.width_px, h = options_.height_px;
  const int pw = EvenUp(w), ph = EvenUp(h);
  if (!have_last_) {
    // Black padding: Y 16, chroma 128 (what ffmpeg's pad filter gave before).
    yuv_.assign(PipeFrameBytes(format_, w, h), 128);
    std::fill(yuv_.begin(), yuv_.begin() + static_cast<std::ptrdiff_t>(pw) * ph, 16);
    last_rgb_.assign(rgb.size(), 0);
  }
  std::uint8_t* Y = yuv_.data();
  std::uint8_t* U = Y + static_cast<std::size_t>(pw) * ph;
  std::uint8_t* V = U + static_cast<std::size_t>(pw / 2) * (ph / 2);
  const std::size_t stride = static_cast<std::size_t>(w) * 3;
  constexpr int kBlock = 16;
  for (int by = 0; by < h; by += kBlock) {
    const int y1 = std::min(h, by + kBlock);
    for (int bx = 0; bx < w; bx += kBlock) {
      const int x1 = std::min(w, bx + kBlock);
      const std::size_t bytes = static_cast<std::size_t>(x1 - bx) * 3;
      bool same = have_last_;
      for (int y = by; same && y < y1; ++y) {
        const std::size_t o = y * stride + static_cast<std::size_t>(bx) * 3;
        same = std::memcmp(&rgb[o], &last_rgb_[o], bytes) == 0;
      }
      if (same) continue;
      for (int y = by; y < y1; ++y) {
        const std::size_t o = y * stride + static_cast<std::size_t>(bx) * 3;
        std::memcpy(&last_rgb_[o], &rgb[o], bytes);
        for (int x = bx; x < x1; ++x) {
          const std::uint8_t* p = &rgb[o + static_cast<std::size_t>(x - bx) * 3];
          Y[static_cast<std::size_t>(y) * pw + x] = ToY(p[0], p[1], p[2]);
        }
      }
      // Chroma of the 2×2 blocks (blocks start on even pixels; an odd last row or column is
      // paired with itself).
      for (int y = by; y < y1; y += 2) {
        const std::size_t r0 = y * stride, r1 = std::min(y + 1, h - 1) * stride;
        for (int x = bx; x < x1; x += 2) {
          const std::size_t c0 = static_cast<std::size_t>(x) * 3;
          const std::size_t c1 = static_cast<std::size_t>(std::min(x + 1, w - 1)) * 3;
          int s[3];
          for (int k = 0; k < 3; ++k) {
            s[k] = rgb[r0 + c0 + k] + rgb[r0 + c1 + k] + rgb[r1 + c0 + k] + rgb[r1 + c1 + k];
          }
          const std::size_t i = static_cast<std::size_t>(y / 2) * (pw / 2) + x / 2;
          U[i] = ToCb(s[0], s[1], s[2]);
          V[i] = ToCr(s[0], s[1], s[2]);
        }
      }
    }
  }
  have_last_ = true;
}

int VideoWriter::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();
  if (stdin_fd_ >= 0) {
    close(stdin_fd_);
    stdin_fd_ = -1;
  }
  int status = 0;
  if (pid_ > 0) {
    status = WaitForChild(pid_);
    pid_ = -1;
  }
  return status;
}

void VideoWriter::Close() {
  if (closing_ && pid_ <= 0) return;
  const int status = Finish();
  if (failed_) {
    throw RenderError(options_.path + ": ffmpeg stopped reading frames (" +
                      std::strerror(write_errno_) + ", exit status " + std::to_string(status) +
                      "; its message is above)");
  }
  if (status != 0) {
    throw RenderError(options_.path + ": ffmpeg exited with status " + std::to_string(status) +
                      " after " + std::to_string(frames_) + " frames (its message is above)");
  }
}

}  // namespace irslam::render
