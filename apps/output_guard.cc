#include "apps/output_guard.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>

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
    temporary_ = TemporaryPath(path_, ::getpid());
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

fs::path TemporaryPath(const fs::path& target, long pid, bool keep_extension) {
  std::string name = ".";  // built by appending: GCC 12 warns falsely on "." + string
  name += (keep_extension ? target.stem() : target.filename()).string();
  name += ".tmp-";
  name += std::to_string(pid);
  if (keep_extension) name += target.extension().string();
  return target.parent_path() / name;
}

namespace {

// True while process `pid` exists and is not a zombie (a killed writer that nobody has
// reaped yet holds no file open).
bool ProcessRuns(long pid) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return true;  // no /proc: trust kill()
  const std::size_t paren = text.rfind(')');
  return paren == std::string::npos || paren + 2 >= text.size() || text[paren + 2] != 'Z';
}

// The writer's pid when `name` is a temporary of `output` (either form of TemporaryPath),
// else -1.
long TemporaryPid(const std::string& name, const std::string& output) {
  const fs::path target(output);
  for (const bool keep_extension : {false, true}) {
    std::string head = ".";  // built by appending: GCC 12 warns falsely on "." + string
    head += (keep_extension ? target.stem() : target.filename()).string();
    head += ".tmp-";
    const std::string tail = keep_extension ? target.extension().string() : "";
    if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
        name.compare(name.size() - tail.size(), tail.size(), tail) != 0) {
      continue;
    }
    const std::string digits = name.substr(head.size(), name.size() - head.size() - tail.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    return std::stol(digits);
  }
  return -1;
}

}  // namespace

int RemoveStaleTemporaries(const fs::path& dir, const std::vector<std::string>& outputs) {
  int removed = 0;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] != '.' || !entry.is_regular_file(ec)) continue;
    for (const std::string& output : outputs) {
      const long pid = TemporaryPid(name, output);
      if (pid < 0) continue;
      if (pid != ::getpid() && !ProcessRuns(pid) && fs::remove(entry.path(), ec)) ++removed;
      break;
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
