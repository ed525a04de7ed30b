#include "render/png_writer_pool.h"

#include <algorithm>

#include "render/png.h"
#include "render/render_error.h"

namespace irslam::render {

PngWriterPool::PngWriterPool(const PngWriterPoolOptions& options) {
  if (options.threads < 0 || options.queue_frames < 0) {
    throw RenderError("png: threads and queue_frames must not be negative");
  }
  const int threads =
      options.threads > 0 ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  capacity_ = options.queue_frames > 0 ? std::max(options.queue_frames, 1) : 2 * threads;
  for (int k = 0; k < threads; ++k) workers_.emplace_back([this] { WorkerLoop(); });
}

PngWriterPool::~PngWriterPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void PngWriterPool::ThrowIfFailed() {
  if (!error_.empty()) throw RenderError(error_);
}

void PngWriterPool::Write(const Image& image, std::string path) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return in_flight_ < capacity_ || !error_.empty(); });
  ThrowIfFailed();
  Image copy;
  if (!free_.empty()) {
    copy = std::move(free_.back());
    free_.pop_back();
  }
  ++in_flight_;
  lock.unlock();
  copy.width = image.width;
  copy.height = image.height;
  copy.rgb.assign(image.rgb.begin(), image.rgb.end());
  lock.lock();
  queue_.emplace_back(std::move(copy), std::move(path));
  lock.unlock();
  cv_.notify_all();
}

void PngWriterPool::WorkerLoop() {
  for (;;) {
    std::pair<Image, std::string> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    std::string error;
    try {
      WritePng(job.first, job.second);
    } catch (const RenderError& e) {
      error = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error.empty() && error_.empty()) error_ = error;
      free_.push_back(std::move(job.first));
      --in_flight_;
    }
    cv_.notify_all();
  }
}

void PngWriterPool::Finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return in_flight_ == 0; });
  ThrowIfFailed();
}

}  // namespace irslam::render
