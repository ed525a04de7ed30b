// Guards what a command writes: nothing a user has is replaced unless asked (--overwrite),
// a killed or failed run never leaves files that look complete, two runs cannot write into
// one directory at once, and every write is checked.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace irslam::app {

// Bad command-line input: the app prints the message and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A write to an output failed (full disk, I/O error): exit status 1, the file named.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws UsageError when `path` exists and `overwrite` is false (a device or FIFO such as
// /dev/stdout is written in place and needs no --overwrite), when it is a directory, or when
// its directory does not exist or cannot be written.
void CheckWritableFile(const std::filesystem::path& path, bool overwrite);

// Creates `dir` if needed. Throws UsageError when any of `outputs` already exists in it
// and `overwrite` is false, or when `dir` exists and is not a directory or cannot be written.
void PrepareOutputDir(const std::filesystem::path& dir, const std::vector<std::string>& outputs,
                      bool overwrite);

// An exclusive lock on an output directory for the life of the object (flock on
// DIR/.irslam.lock; the kernel releases it when the process ends, however it ends). Throws
// UsageError when another process holds it: two runs into one --out would interleave.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_{-1};
};

// One output file, written under a temporary name beside it (".NAME.tmp-PID") and renamed
// to NAME by Commit(), so that a run killed or failed before then leaves no file that looks
// complete (and what NAME held before stays until the new one is whole). A target that
// exists and is not a regular file (/dev/stdout, a FIFO, /dev/full) is written in place.
class OutputFile {
 public:
  // Creates the temporary file now: UsageError when it cannot be (before any work is done).
  explicit OutputFile(std::filesystem::path path);
  ~OutputFile();  // removes the temporary unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Appends bytes; OutputError naming the file when the system refuses them.
  void Write(std::string_view bytes);
  // Flushes, closes and renames; OutputError naming the file on any failure.
  void Commit();

  const std::filesystem::path& path() const { return path_; }
  // Where the bytes go until Commit() (the path itself for a device or FIFO).
  const std::filesystem::path& temporary_path() const { return temporary_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path temporary_;
  int fd_{-1};
  bool in_place_{false};
  bool committed_{false};
};

// The temporary name of `target` for process `pid`: ".NAME.tmp-PID" beside it, or with
// `keep_extension` ".STEM.tmp-PID.EXT" (for ffmpeg, which picks the container from it).
std::filesystem::path TemporaryPath(const std::filesystem::path& target, long pid,
                                    bool keep_extension = false);

// Removes the temporaries that irslam processes killed earlier left for `outputs` (file
// names in `dir`): only names TemporaryPath gives for one of them, only regular files, and
// only when the process named in them no longer runs; a user's own dot-files, another
// tool's temporaries and a live writer's files are never touched. Call it while holding the
// directory's lock. Returns how many were removed.
int RemoveStaleTemporaries(const std::filesystem::path& dir,
                           const std::vector<std::string>& outputs);

// Writes `bytes` to `path` through an OutputFile (checked, renamed when complete).
void WriteOutputFile(const std::filesystem::path& path, std::string_view bytes);

}  // namespace irslam::app
