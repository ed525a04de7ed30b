// The SHA-256 of a file's bytes (OpenSSL), to name exactly which world a result came from.
#pragma once

#include <filesystem>
#include <string>

namespace irslam::app {

// 64 lower-case hex digits, as sha256sum prints them. Throws UsageError when the file cannot
// be read.
std::string Sha256OfFile(const std::filesystem::path& path);

}  // namespace irslam::app
