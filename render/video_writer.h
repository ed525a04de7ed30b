// Encodes a stream of Images into a video file by piping raw frames to the ffmpeg program
// (H.264 .mp4 or palette-optimised .gif), on a thread of its own.
//
// AddFrame() copies the frame into one of a few hand-off buffers and returns; the writer's
// thread converts and writes it to ffmpeg's stdin while the caller draws the next frame. For
// .mp4 the thread converts RGB to yuv420p itself (BT.709, limited range, chroma the mean of
// each 2×2 block; only the 16×16 blocks that changed since the previous frame), and ffmpeg
// reads `-f rawvideo -pix_fmt yuv420p -s WxH -framerate FPS -i -` and encodes it with libx264,
// tagged BT.709, with `-movflags +faststart` (plays in browsers). .gif gets the RGB frames
// (`-pix_fmt rgb24`) and goes through palettegen/paletteuse. Call CheckFfmpeg() before a long
// run so a missing or broken ffmpeg is reported before the run, not after it.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <sys/types.h>
#include <thread>
#include <vector>

#include "render/image.h"

namespace irslam::render {

enum class VideoFormat { kMp4, kGif };

struct VideoOptions {
  std::string path;                 // output file, .mp4 or .gif (overwritten)
  int width_px{1280};
  int height_px{720};
  double fps{30.0};                 // frames per video second
  std::string ffmpeg{"ffmpeg"};     // program name (looked up in PATH) or path
  int crf{20};                      // x264 constant rate factor: 18 ≈ visually lossless
  // x264 speed/size trade-off, chosen for a simulation picture (flat colours, a still
  // background, thin moving lines and text). Measured on 300 frames of the rectangle run
  // (README, "Video"): "ultrafast" with tune "animation" costs about a third of the CPU of
  // "veryfast" and decodes closer to the frames (PSNR 58 vs 48 dB), for files 2.5× larger.
  std::string x264_preset{"ultrafast"};
  std::string x264_tune{"animation"};  // empty: none
  // x264's threads; 0: its own choice (1.5 per core, frame-parallel). One is faster here:
  // frames arrive one by one from the renderer, which holds the cores, and x264 at
  // "ultrafast" needs about 2 ms a frame, so its frame threads only wake and wait (README,
  // "Speed": the 10-minute run 8.24 → 7.53 s wall, 12.2 → 11.7 CPU s).
  int x264_threads{1};
  int queue_frames{3};              // hand-off buffers between the caller and the writer
};

class VideoWriter {
 public:
  // The format an output path asks for, from its extension (case-insensitive). Throws
  // RenderError for anything but .mp4 and .gif.
  static VideoFormat FormatForPath(const std::string& path);

  // Runs `ffmpeg` on two tiny frames with the encoder a VideoWriter would use and throws
  // RenderError (naming the program and quoting ffmpeg's message) when the program is
  // missing, fails, or lacks the encoder.
  static void CheckFfmpeg(const std::string& ffmpeg = "ffmpeg",
                          VideoFormat format = VideoFormat::kMp4);

  // Starts ffmpeg. Throws RenderError when the options are bad or ffmpeg cannot be started.
  explicit VideoWriter(const VideoOptions& options);
  // Closes the stream if Close() was not called (errors are then not reported).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Queues one frame (copied; it blocks only while all hand-off buffers wait for ffmpeg).
  // Throws RenderError when its size differs from the options or ffmpeg stopped reading (it
  // failed: its message is on stderr).
  void AddFrame(const Image& frame);

  // Writes the queued frames, ends the stream and waits for ffmpeg; throws RenderError when
  // a write failed or ffmpeg exited with an error.
  void Close();

  std::int64_t frames_written() const { return frames_; }
  VideoFormat format() const { return format_; }

 private:
  void WriterLoop();
  // Converts `rgb` to yuv420p in yuv_, only in the 16×16 blocks where it differs from
  // last_rgb_ (which it then equals).
  void ConvertChanged(const std::vector<std::uint8_t>& rgb);
  // Stops the writer thread after the queued frames, closes the pipe and waits for ffmpeg;
  // returns ffmpeg's exit status.
  int Finish();

  VideoOptions options_;
  VideoFormat format_;
  int stdin_fd_{-1};
  pid_t pid_{-1};
  std::int64_t frames_{0};

  // Hand-off between AddFrame (the caller's thread) and WriterLoop.
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::vector<std::uint8_t>> free_;  // buffers ready to be filled
  std::deque<std::vector<std::uint8_t>> queue_;  // frames waiting for the writer
  bool closing_{false};
  bool failed_{false};
  int write_errno_{0};
  std::thread writer_;

  // The writer thread's own state.
  std::vector<std::uint8_t> last_rgb_, yuv_;
  bool have_last_{false};
};

}  // namespace irslam::render
