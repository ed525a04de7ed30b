#include "apps/output_guard.h"

namespace irslam::app {

namespace fs = std::filesystem;

void CheckWritableFile(const fs::path& path, bool overwrite) {
  if (fs::exists(path) && !overwrite) {
    throw UsageError(path.string() + ": already exists; pass --overwrite to replace it");
  }
  if (fs::is_directory(path)) {
    throw UsageError(path.string() + ": is a directory, expected a file name");
  }
  const fs::path parent = path.parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) {
    throw UsageError(path.string() + ": directory " + parent.string() + " does not exist");
  }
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
}

}  // namespace irslam::app
