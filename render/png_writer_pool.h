// Writes Images as PNG files on worker threads, so that the thread drawing them does not wait
// for the encoder.
//
// Write() copies the image into a queue and returns; the workers encode (render/png.h) and
// write the files in any order. A full queue makes Write() wait, so memory stays bounded
// when encoding is slower than drawing. The first failure (a file that cannot be written) is
// reported by the next Write() or by Finish(), naming the file.
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "render/image.h"

namespace irslam::render {

struct PngWriterPoolOptions {
  int threads{0};       // workers; 0: one per core
  int queue_frames{0};  // images waiting or being encoded at most; 0: twice the workers
};

class PngWriterPool {
 public:
  explicit PngWriterPool(const PngWriterPoolOptions& options = {});
  // Waits for the queued files (errors are then not reported: call Finish()).
  ~PngWriterPool();
  PngWriterPool(const PngWriterPool&) = delete;
  PngWriterPool& operator=(const PngWriterPool&) = delete;

  // Queues `image` for `path`. Throws RenderError when an earlier file failed.
  void Write(const Image& image, std::string path);

  // Waits until every queued file is written; throws RenderError for the first that failed.
  void Finish();

  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  void WorkerLoop();
  void ThrowIfFailed();

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<Image, std::string>> queue_;
  std::vector<Image> free_;  // spare images (their storage is reused)
  int in_flight_{0};         // queued or being encoded
  int capacity_{0};
  bool stopping_{false};
  std::string error_;        // the first failure's message
  std::vector<std::thread> workers_;
};

}  // namespace irslam::render
