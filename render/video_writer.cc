#include "render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "render/render_error.h"

extern char** environ;

namespace irslam::render {
namespace {

std::string FormatNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The ffmpeg command line reading raw RGB frames from stdin and writing `output`
// (`output_format` forces a muxer, e.g. "null" for the check).
std::vector<std::string> FfmpegArgs(const std::string& ffmpeg, VideoFormat format, int w, int h,
                                    double fps, int crf, const std::string& preset,
                                    const std::string& output,
                                    const std::string& output_format) {
  std::vector<std::string> a = {ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                "-f", "rawvideo", "-pix_fmt", "rgb24",
                                "-s", std::to_string(w) + "x" + std::to_string(h),
                                "-framerate", FormatNumber(fps), "-i", "-", "-an"};
  if (format == VideoFormat::kMp4) {
    // yuv420p subsamples chroma 2×2: pad odd sizes by one pixel.
    if (w % 2 || h % 2) {
      a.insert(a.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"});
    }
    a.insert(a.end(), {"-c:v", "libx264", "-preset", preset, "-crf", std::to_string(crf),
                       "-pix_fmt", "yuv420p", "-movflags", "+faststart"});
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

struct Child {
  pid_t pid{-1};
  int stdin_fd{-1};
  int stderr_fd{-1};  // when captured
};

// Starts the program with a pipe on its stdin, stdout to /dev/null and stderr either
// inherited or captured. Throws RenderError when it cannot be started.
Child Spawn(const std::vector<std::string>& args, bool capture_stderr) {
  int in[2] = {-1, -1}, err[2] = {-1, -1};
  if (pipe2(in, O_CLOEXEC) != 0) throw RenderError("video: pipe() failed");
  if (capture_stderr && pipe2(err, O_CLOEXEC) != 0) {
    close(in[0]);
    close(in[1]);
    throw RenderError("video: pipe() failed");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  if (capture_stderr) posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);

  std::vector<char*> argv;
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(in[0]);
  if (capture_stderr) close(err[1]);
  if (rc != 0) {
    close(in[1]);
    if (capture_stderr) close(err[0]);
    throw RenderError("video: cannot run '" + args[0] + "': " + std::strerror(rc) +
                      " (is ffmpeg installed and on PATH? Debian: apt-get install ffmpeg)");
  }
  return {pid, in[1], capture_stderr ? err[0] : -1};
}

// Writes everything, with SIGPIPE blocked in this thread so a dead reader yields EPIPE
// instead of killing the process. Returns false on failure (errno set).
bool WriteAll(int fd, const unsigned char* data, std::size_t n) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  bool ok = true;
  int saved_errno = 0;
  while (n > 0) {
    const ssize_t w = write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      ok = false;
      saved_errno = errno;
      break;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  if (!ok && saved_errno == EPIPE) {
    // Consume the SIGPIPE this write raised so it does not fire when unblocked.
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  errno = saved_errno;
  return ok;
}

// Waits for the child; returns its exit status, or 128 + signal when it was killed.
int Wait(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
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
      FfmpegArgs(ffmpeg, format, kSize, kSize, 10.0, 20, "ultrafast", "-", "null");
  Child child = Spawn(args, /*capture_stderr=*/true);
  std::vector<unsigned char> frame(kSize * kSize * 3);
  for (std::size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<unsigned char>(i * 7);
  bool wrote = true;
  for (int k = 0; k < 2 && wrote; ++k) wrote = WriteAll(child.stdin_fd, frame.data(), frame.size());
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
  const int status = Wait(child.pid);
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
  const std::vector<std::string> args =
      FfmpegArgs(options.ffmpeg, format_, options.width_px, options.height_px, options.fps,
                 options.crf, options.x264_preset, options.path, "");
  const Child child = Spawn(args, /*capture_stderr=*/false);
  pid_ = child.pid;
  stdin_fd_ = child.stdin_fd;
}

VideoWriter::~VideoWriter() {
  if (stdin_fd_ >= 0) close(stdin_fd_);
  if (pid_ > 0) Wait(pid_);
}

void VideoWriter::AddFrame(const Image& frame) {
  if (stdin_fd_ < 0) throw RenderError(options_.path + ": video already closed");
  if (frame.width != options_.width_px || frame.height != options_.height_px ||
      frame.rgb.size() != static_cast<std::size_t>(frame.width) * frame.height * 3) {
    throw RenderError(options_.path + ": frame is " + std::to_string(frame.width) + "x" +
                      std::to_string(frame.height) + ", the video is " +
                      std::to_string(options_.width_px) + "x" + std::to_string(options_.height_px));
  }
  if (!WriteAll(stdin_fd_, frame.rgb.data(), frame.rgb.size())) {
    const int e = errno;
    close(stdin_fd_);
    stdin_fd_ = -1;
    const int status = Wait(pid_);
    pid_ = -1;
    throw RenderError(options_.path + ": ffmpeg stopped reading frames (" + std::strerror(e) +
                      ", exit status " + std::to_string(status) + "; its message is above)");
  }
  ++frames_;
}

void VideoWriter::Close() {
  if (stdin_fd_ >= 0) {
    close(stdin_fd_);
    stdin_fd_ = -1;
  }
  if (pid_ <= 0) return;
  const int status = Wait(pid_);
  pid_ = -1;
  if (status != 0) {
    throw RenderError(options_.path + ": ffmpeg exited with status " + std::to_string(status) +
                      " after " + std::to_string(frames_) + " frames (its message is above)");
  }
}

}  // namespace irslam::render
