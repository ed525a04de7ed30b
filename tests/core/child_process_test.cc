// core/child_process.h against what the child itself reports: the bytes it read on its
// standard input, what it wrote on its standard error, its exit status and its signal.
#include "core/child_process.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <cstring>
#include <string>

#include "core/pipe_write.h"

namespace irslam {
namespace {

std::string ReadAll(int fd) {
  std::string s;
  char buf[256];
  ssize_t r;
  while ((r = read(fd, buf, sizeof buf)) > 0) s.append(buf, static_cast<std::size_t>(r));
  return s;
}

TEST(ChildProcessTest, TheChildReadsThePipeAndItsExitStatusIsReturned) {
  // The shell exits 0 only when it read exactly "hello" (and 7 otherwise).
  const SpawnResult r =
      SpawnWithStdinPipe({"sh", "-c", "read x; [ \"$x\" = hello ] && exit 0; exit 7"}, ChildOptions{});
  ASSERT_TRUE(r.ok()) << std::strerror(r.error);
  ASSERT_TRUE(WriteAllToPipe(r.child.stdin_fd, "hello\n", 6));
  close(r.child.stdin_fd);
  EXPECT_EQ(WaitForChild(r.child.pid), 0);

  const SpawnResult wrong =
      SpawnWithStdinPipe({"sh", "-c", "read x; [ \"$x\" = hello ] && exit 0; exit 7"}, ChildOptions{});
  ASSERT_TRUE(wrong.ok());
  ASSERT_TRUE(WriteAllToPipe(wrong.child.stdin_fd, "bye\n", 4));
  close(wrong.child.stdin_fd);
  EXPECT_EQ(WaitForChild(wrong.child.pid), 7);
}

TEST(ChildProcessTest, CapturedStandardErrorIsReadBack) {
  ChildOptions options;
  options.capture_stderr = true;
  options.stdout_to_null = true;
  const SpawnResult r = SpawnWithStdinPipe({"sh", "-c", "echo out; echo oops >&2"}, options);
  ASSERT_TRUE(r.ok());
  close(r.child.stdin_fd);
  EXPECT_EQ(ReadAll(r.child.stderr_fd), "oops\n");  // stdout went to /dev/null
  close(r.child.stderr_fd);
  EXPECT_EQ(WaitForChild(r.child.pid), 0);
}

TEST(ChildProcessTest, AChildEndedByASignalReportsOneHundredTwentyEightPlusIt) {
  const SpawnResult r = SpawnWithStdinPipe({"sh", "-c", "kill -TERM $$"}, ChildOptions{});
  ASSERT_TRUE(r.ok());
  close(r.child.stdin_fd);
  EXPECT_EQ(WaitForChild(r.child.pid), 128 + SIGTERM);
}

TEST(ChildProcessTest, AProgramThatIsNotThereIsASpawnFailureNamingENOENT) {
  const SpawnResult r = SpawnWithStdinPipe({"irslam-no-such-program-here"}, ChildOptions{});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.failure, SpawnResult::Failure::kSpawn);
  EXPECT_EQ(r.error, ENOENT);
  const SpawnResult none = SpawnWithStdinPipe({}, ChildOptions{});
  EXPECT_EQ(none.failure, SpawnResult::Failure::kSpawn);
}

TEST(ChildProcessTest, OwnProcessGroupPutsTheChildInAGroupOfItsOwn) {
  ChildOptions options;
  options.own_process_group = true;
  // The child prints its process group id (ps is not everywhere; /proc/self/stat's fifth field is).
  options.capture_stderr = true;
  const SpawnResult r =
      SpawnWithStdinPipe({"sh", "-c", "read -r a b c d e rest < /proc/self/stat; echo $e >&2"}, options);
  ASSERT_TRUE(r.ok());
  close(r.child.stdin_fd);
  const std::string group = ReadAll(r.child.stderr_fd);
  close(r.child.stderr_fd);
  EXPECT_EQ(WaitForChild(r.child.pid), 0);
  // /proc/self/stat of `sh` itself after the read builtin: the shell's own group.
  EXPECT_EQ(group, std::to_string(r.child.pid) + "\n");
  EXPECT_NE(getpgrp(), r.child.pid);
}

}  // namespace
}  // namespace irslam
