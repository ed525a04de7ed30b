// WriteAllToPipe: every byte arrives through a pipe smaller than the payload, and a reader
// that has gone is an EPIPE the caller sees — the process lives on and no SIGPIPE is left
// pending to kill it once the mask is restored.
#include "core/pipe_write.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace irslam {
namespace {

TEST(PipeWriteTest, AllBytesOfAPayloadLargerThanThePipeArriveInOrder) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  std::vector<unsigned char> payload(3 * 1024 * 1024 + 17);  // the pipe holds 64 KiB
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<unsigned char>(i * 131 + 7);
  std::vector<unsigned char> received;
  std::thread reader([&] {
    unsigned char buffer[4096];
    for (;;) {
      const ssize_t n = read(fds[0], buffer, sizeof buffer);
      if (n <= 0) break;
      received.insert(received.end(), buffer, buffer + n);
    }
  });
  EXPECT_TRUE(WriteAllToPipe(fds[1], payload.data(), payload.size()));
  close(fds[1]);
  reader.join();
  close(fds[0]);
  EXPECT_EQ(received, payload);
}

TEST(PipeWriteTest, AGoneReaderIsEpipeAndLeavesNoSigpipePending) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  close(fds[0]);
  const char text[] = "go\n";
  errno = 0;
  EXPECT_FALSE(WriteAllToPipe(fds[1], text, 3));
  EXPECT_EQ(errno, EPIPE);
  sigset_t pending;
  sigpending(&pending);
  EXPECT_EQ(sigismember(&pending, SIGPIPE), 0);
  sigset_t mask;
  pthread_sigmask(SIG_SETMASK, nullptr, &mask);
  EXPECT_EQ(sigismember(&mask, SIGPIPE), 0) << "the thread's signal mask was not restored";
  close(fds[1]);
}

}  // namespace
}  // namespace irslam
