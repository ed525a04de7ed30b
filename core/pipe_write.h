// Writes to a pipe whose reader (ffmpeg, a plot process) may have died: SIGPIPE is blocked in
// the calling thread while writing, so a dead reader is an EPIPE the caller reports, not the
// end of the process; a SIGPIPE the write raised is consumed before the mask is restored.
#pragma once

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <ctime>

namespace irslam {

// Writes all n bytes (retrying short writes and EINTR). Returns false on failure, with errno
// set (EPIPE when the reader has gone).
inline bool WriteAllToPipe(int fd, const void* data, std::size_t n) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  const char* p = static_cast<const char*>(data);
  int saved_errno = 0;
  while (n > 0) {
    const ssize_t w = write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      saved_errno = errno;
      break;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  if (saved_errno == EPIPE) {
    // The pending SIGPIPE this write raised (unless one was pending already for another
    // reason and blocked by the caller; then it stays blocked in `old` as before).
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE) == 1 && sigismember(&old, SIGPIPE) != 1) {
      const timespec zero{0, 0};
      sigtimedwait(&pipe_set, nullptr, &zero);
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  errno = saved_errno;
  return saved_errno == 0;
}

}  // namespace irslam
