// Starting a helper program (ffmpeg for video, Python for mc's plots) with a pipe on its
// standard input, without a shell (nothing in an argument is interpreted), and waiting for it.
// Every descriptor made here is close-on-exec, so no child holds another's pipe open.
// POSIX only, like the rest of the project's process handling (core/pipe_write.h).
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <vector>

extern char** environ;

namespace irslam {

struct ChildOptions {
  bool stdout_to_null{false};     // else inherited
  bool capture_stderr{false};     // a pipe whose read end is returned; else inherited
  // A process group of its own: Ctrl-C at a terminal then reaches the parent alone, which
  // stops and closes the pipe, rather than the child too (which would stop reading while
  // the parent's write waits on the pipe).
  bool own_process_group{false};
};

struct Child {
  pid_t pid{-1};
  int stdin_fd{-1};   // the write end of the child's standard input
  int stderr_fd{-1};  // the read end of its standard error, when captured
};

struct SpawnResult {
  enum class Failure { kNone, kPipe, kSpawn };
  Child child;
  Failure failure{Failure::kNone};
  int error{0};  // errno of the failing call (std::strerror names it)
  bool ok() const { return failure == Failure::kNone; }
};

// Starts args[0] (looked up on PATH) with args as its argv. On failure nothing is left open.
inline SpawnResult SpawnWithStdinPipe(const std::vector<std::string>& args, const ChildOptions& options) {
  SpawnResult r;
  int in[2] = {-1, -1}, err[2] = {-1, -1};
  if (pipe2(in, O_CLOEXEC) != 0) {
    r.failure = SpawnResult::Failure::kPipe;
    r.error = errno;
    return r;
  }
  if (options.capture_stderr && pipe2(err, O_CLOEXEC) != 0) {
    r.failure = SpawnResult::Failure::kPipe;
    r.error = errno;
    close(in[0]);
    close(in[1]);
    return r;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);
  if (options.stdout_to_null) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  }
  if (options.capture_stderr) posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  if (options.own_process_group) {
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
  }
  std::vector<char*> argv;
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = args.empty() ? EINVAL
                              : posix_spawnp(&pid, argv[0], &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  close(in[0]);
  if (options.capture_stderr) close(err[1]);
  if (rc != 0) {
    close(in[1]);
    if (options.capture_stderr) close(err[0]);
    r.failure = SpawnResult::Failure::kSpawn;
    r.error = rc;
    return r;
  }
  r.child = {pid, in[1], options.capture_stderr ? err[0] : -1};
  return r;
}

// Waits for the child (retrying EINTR): its exit status, 128 + the signal when a signal
// ended it, -1 when it cannot be waited for.
inline int WaitForChild(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace irslam
