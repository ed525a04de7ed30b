// Encodes a stream of Images into a video file by piping raw RGB frames to the ffmpeg
// program (H.264 .mp4 or palette-optimised .gif).
//
// ffmpeg reads `-f rawvideo -pix_fmt rgb24 -s WxH -framerate FPS -i -`; .mp4 is encoded with
// libx264 into yuv420p with `-movflags +faststart` (plays in browsers), .gif through
// palettegen/paletteuse. Call CheckFfmpeg() before a long run so a missing or broken ffmpeg
// is reported before the run, not after it.
#pragma once

#include <cstdint>
#include <string>
#include <sys/types.h>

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
  // x264 speed/size trade-off. "veryfast" encodes 1280×720 about twice as fast as "fast"
  // (11 vs 21 ms a frame on the loaded 2-core machine) for files about 1.5× larger.
  std::string x264_preset{"veryfast"};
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

  // Sends one frame. Throws RenderError when its size differs from the options or ffmpeg
  // stopped reading (it failed: its message is on stderr).
  void AddFrame(const Image& frame);

  // Ends the stream and waits for ffmpeg; throws RenderError when it exited with an error.
  void Close();

  std::int64_t frames_written() const { return frames_; }
  VideoFormat format() const { return format_; }

 private:
  VideoOptions options_;
  VideoFormat format_;
  int stdin_fd_{-1};
  pid_t pid_{-1};
  std::int64_t frames_{0};
};

}  // namespace irslam::render
