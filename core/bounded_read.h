// Reads a whole input file with a size limit, for every loader of user files (worlds, plans,
// run configurations, scripts): a file larger than the limit, /dev/zero or a FIFO never fills
// the memory before the size check, and a read error is told apart from a short file.
#pragma once

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace irslam {

struct BoundedRead {
  enum class Status {
    kOk,          // text is the whole file
    kCannotOpen,  // missing, or no permission
    kDirectory,   // the path names a directory
    kTooLarge,    // more than max_bytes: text holds the first max_bytes + 1
    kReadError,   // the stream failed part way (an I/O error)
  };
  Status status{Status::kOk};
  std::string text;
};

// The first max_bytes + 1 bytes of the file at most, read in 64 KiB chunks.
inline BoundedRead ReadFileAtMost(const std::string& path, std::size_t max_bytes) {
  BoundedRead r;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    r.status = BoundedRead::Status::kDirectory;
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.status = BoundedRead::Status::kCannotOpen;
    return r;
  }
  char chunk[1 << 16];
  while (r.text.size() <= max_bytes) {
    const std::size_t want = std::min(sizeof chunk, max_bytes + 1 - r.text.size());
    in.read(chunk, static_cast<std::streamsize>(want));
    if (in.gcount() <= 0) break;
    r.text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) {
    r.status = BoundedRead::Status::kReadError;
  } else if (r.text.size() > max_bytes) {
    r.status = BoundedRead::Status::kTooLarge;
  }
  return r;
}

}  // namespace irslam
