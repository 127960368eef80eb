// Runs a program with a time limit and captures its output (stdout + stderr),
// for the conav-view tests: the window is a separate process, as a user runs it.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace conav::test {

struct ProcessResult {
  int exit_code = -1;       ///< exit status; 128 + signal when killed by a signal
  bool timed_out = false;   ///< killed at the time limit
  double wall_s = 0.0;
  std::string output;
};

struct ProcessOptions {
  double timeout_s = 60.0;
  bool unset_display = false;
  double sigterm_after_s = -1.0;  ///< send SIGTERM this long after the start (< 0: never)
};

inline ProcessResult runProcess(const std::vector<std::string>& args, const ProcessOptions& o = {}) {
  using Clock = std::chrono::steady_clock;
  char path[] = "/tmp/conav-view-test-XXXXXX";
  const int out_fd = mkstemp(path);
  ProcessResult r;
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_fd, 1);
    dup2(out_fd, 2);
    if (o.unset_display) unsetenv("DISPLAY");
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out_fd);
  bool termed = false;
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!termed && o.sigterm_after_s >= 0.0 && t >= o.sigterm_after_s) {
      kill(pid, SIGTERM);
      termed = true;
    }
    if (t >= o.timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  r.output = os.str();
  unlink(path);
  return r;
}

}  // namespace conav::test
