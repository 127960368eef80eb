// Runs a program with a time limit and captures its output (stdout + stderr),
// for the conav-view tests: the window is a separate process, as a user runs it.
// A helper thread blocks until the child exits (waitid, without reaping it, so
// that its pid stays ours to signal); this thread waits on a condition variable
// until then or until the SIGTERM or the time limit is due: nothing polls.
#pragma once

#include <fcntl.h>
#include <errno.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <mutex>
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
  std::mutex m;
  std::condition_variable cv;
  bool exited = false;
  std::thread waiter([&] {
    siginfo_t info{};
    while (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) != 0 && errno == EINTR) {
    }
    std::lock_guard<std::mutex> lock(m);
    exited = true;
    cv.notify_all();
  });
  {
    std::unique_lock<std::mutex> lock(m);
    const auto seconds = [](double s) {
      return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
    };
    const bool term = o.sigterm_after_s >= 0.0 && o.sigterm_after_s < o.timeout_s;
    if (term && !cv.wait_until(lock, t0 + seconds(o.sigterm_after_s), [&] { return exited; })) kill(pid, SIGTERM);
    if (!cv.wait_until(lock, t0 + seconds(o.timeout_s), [&] { return exited; })) {
      kill(pid, SIGKILL);
      r.timed_out = true;
      cv.wait(lock, [&] { return exited; });
    }
  }
  waiter.join();
  int status = 0;
  waitpid(pid, &status, 0);  // reaps the child the waiter saw exit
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
