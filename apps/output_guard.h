// Refuses to overwrite what a user already has unless asked (--overwrite).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace irslam::app {

// Bad command-line input: the app prints the message and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws UsageError when `path` exists and `overwrite` is false.
void CheckWritableFile(const std::filesystem::path& path, bool overwrite);

// Creates `dir` if needed. Throws UsageError when any of `outputs` already exists in it
// and `overwrite` is false, or when `dir` exists and is not a directory.
void PrepareOutputDir(const std::filesystem::path& dir, const std::vector<std::string>& outputs,
                      bool overwrite);

}  // namespace irslam::app
