// ReadFileAtMost (core/bounded_read.h): the one size-limited file reader of every loader.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/bounded_read.h"

namespace irslam {
namespace {

using Status = BoundedRead::Status;

std::string TempFile(const std::string& name, const std::string& content) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / ("irslam_bounded_" + name);
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

TEST(BoundedReadTest, AFileWithinTheLimitIsReadWholeAcrossChunks) {
  // Three 64 KiB chunks and a remainder, every byte value.
  std::string content;
  for (int k = 0; k < 3 * 65536 + 1234; ++k) content.push_back(static_cast<char>(k * 7 % 256));
  const std::string path = TempFile("whole", content);
  const BoundedRead at_limit = ReadFileAtMost(path, content.size());
  EXPECT_EQ(at_limit.status, Status::kOk);
  EXPECT_EQ(at_limit.text, content);
  EXPECT_EQ(ReadFileAtMost(path, content.size() + 100).text, content);
  EXPECT_EQ(ReadFileAtMost(TempFile("empty", ""), 10).status, Status::kOk);
}

TEST(BoundedReadTest, OneByteOverTheLimitIsTooLargeAndReadsOnlyLimitPlusOne) {
  const std::string path = TempFile("over", std::string(1001, 'x'));
  const BoundedRead r = ReadFileAtMost(path, 1000);
  EXPECT_EQ(r.status, Status::kTooLarge);
  EXPECT_EQ(r.text.size(), 1001u);
  // An endless source stops at limit + 1 bytes instead of filling the memory.
  const BoundedRead zero = ReadFileAtMost("/dev/zero", 100000);
  EXPECT_EQ(zero.status, Status::kTooLarge);
  EXPECT_EQ(zero.text, std::string(100001, '\0'));
}

TEST(BoundedReadTest, MissingDirectoryAndUnreadableAreToldApart) {
  EXPECT_EQ(ReadFileAtMost("/nonexistent/irslam/file.json", 10).status, Status::kCannotOpen);
  EXPECT_EQ(ReadFileAtMost(std::filesystem::temp_directory_path().string(), 10).status, Status::kDirectory);
  // Reading a process's own memory from address 0 fails with EIO after a successful open.
  EXPECT_EQ(ReadFileAtMost("/proc/self/mem", 10).status, Status::kReadError);
}

}  // namespace
}  // namespace irslam
