#include "apps/output_guard.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace irslam::app {

namespace fs = std::filesystem;

namespace {

std::string Errno() { return std::strerror(errno); }

// True when `path` exists and is neither a regular file nor a directory (a device, FIFO).
bool IsSpecialFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  return !ec && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status);
}

// Throws UsageError unless a file can be created in `dir` (probes by creating one).
void CheckDirectoryWritable(const fs::path& dir, const std::string& what) {
  const fs::path probe = (dir.empty() ? fs::path(".") : dir) /
                         (".irslam-probe.tmp-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw UsageError(what + ": cannot write into " + dir.string() + ": " + Errno());
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

void CheckWritableFile(const fs::path& path, bool overwrite) {
  if (IsSpecialFile(path)) return;  // /dev/stdout, a FIFO: written in place
  if (fs::is_directory(path)) {
    throw UsageError(path.string() + ": is a directory, expected a file name");
  }
  if (fs::exists(path) && !overwrite) {
    throw UsageError(path.string() + ": already exists; pass --overwrite to replace it");
  }
  const fs::path parent = path.parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) {
    throw UsageError(path.string() + ": directory " + parent.string() + " does not exist");
  }
  CheckDirectoryWritable(parent, path.string());
}

void PrepareOutputDir(const fs::path& dir, const std::vector<std::string>& outputs,
                      bool overwrite) {
  if (fs::exists(dir) && !fs::is_directory(dir)) {
    throw UsageError(dir.string() + ": exists and is not a directory");
  }
  if (!overwrite) {
    for (const std::string& name : outputs) {
      if (fs::exists(dir / name)) {
        throw UsageError((dir / name).string() +
                         ": already exists; pass --overwrite to replace the outputs in " +
                         dir.string());
      }
    }
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw UsageError(dir.string() + ": cannot create directory: " + ec.message());
  CheckDirectoryWritable(dir, dir.string());
}

DirectoryLock::DirectoryLock(const fs::path& dir) {
  const fs::path lock = dir / ".irslam.lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw UsageError(lock.string() + ": cannot create the lock file: " + Errno());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw UsageError(dir.string() + ": another irslam run is writing into this directory "
                       "(it holds " + lock.string() + "); wait for it or choose another --out");
    }
    throw UsageError(lock.string() + ": cannot lock: " + std::strerror(error));
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock; the file stays (no unlink race)
}

OutputFile::OutputFile(fs::path path) : path_(std::move(path)) {
  in_place_ = IsSpecialFile(path_);
  if (in_place_) {
    temporary_ = path_;
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  } else {
    const fs::path dir = path_.parent_path();
    std::string name = ".";  // built by appending: GCC 12 warns falsely on "." + string
    name += path_.filename().string();
    name += ".tmp-";
    name += std::to_string(::getpid());
    temporary_ = dir / name;
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  }
  if (fd_ < 0) throw UsageError(path_.string() + ": cannot open for writing: " + Errno());
}

OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !in_place_) ::unlink(temporary_.c_str());
}

void OutputFile::Write(std::string_view bytes) {
  if (fd_ < 0) throw OutputError(path_.string() + ": write after the file was closed");
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(path_.string() + ": write failed: " + Errno());
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void OutputFile::Commit() {
  if (fd_ < 0) throw OutputError(path_.string() + ": committed twice");
  const int fd = fd_;
  fd_ = -1;
  // fsync: the data is on the disk before the name says the file is complete.
  if (!in_place_ && ::fsync(fd) != 0) {
    const std::string error = Errno();
    ::close(fd);
    throw OutputError(path_.string() + ": write failed: " + error);
  }
  if (::close(fd) != 0) throw OutputError(path_.string() + ": write failed: " + Errno());
  if (!in_place_ && std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    throw OutputError(path_.string() + ": cannot rename " + temporary_.string() + " to it: " +
                      Errno());
  }
  committed_ = true;
}

int RemoveStaleTemporaries(const fs::path& dir) {
  int removed = 0;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos &&
        entry.is_regular_file(ec)) {
      if (fs::remove(entry.path(), ec)) ++removed;
    }
  }
  return removed;
}

void WriteOutputFile(const fs::path& path, std::string_view bytes) {
  OutputFile file(path);
  file.Write(bytes);
  file.Commit();
}

}  // namespace irslam::app
