// Progress of long work on stderr (conav batch, conav sweep).
#pragma once

#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include "conav/experiment/batch.hpp"

namespace conav::app {

inline std::string seconds(double s) {
  char buf[32];
  if (s < 100) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 6000) std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

/// Trials done, successes, collisions, time left. On a terminal it redraws one
/// line (at most 10 times a second); otherwise it prints a line every 10 %.
class ProgressBar {
 public:
  explicit ProgressBar(bool quiet, std::string who = "conav batch")
      : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0), who_(std::move(who)) {}

  void operator()(const experiment::BatchProgress& p) {
    if (quiet_ || p.total == 0) return;
    const int ran = p.done - p.resumed;  // the rate of this run only: resumed trials took no time here
    const double left = ran > 0 ? p.elapsed_s / ran * (p.total - p.done) : 0.0;
    char stats[160];
    std::snprintf(stats, sizeof stats, "%d/%d trials, %d reached the goal, %d collided, %s elapsed, ~%s left", p.done,
                  p.total, p.reached_goal, p.collisions, seconds(p.elapsed_s).c_str(), seconds(left).c_str());
    if (tty_) {
      const auto now = std::chrono::steady_clock::now();
      if (p.done < p.total && now - last_draw_ < std::chrono::milliseconds(100)) return;
      last_draw_ = now;
      constexpr int kWidth = 24;
      const int filled = p.done * kWidth / p.total;
      std::fprintf(stderr, "\r[%s%s] %s\x1b[K", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), stats);
      if (p.done == p.total) std::fputc('\n', stderr);
    } else {
      const int decile = p.done * 10 / p.total;
      if (decile <= last_decile_) return;
      last_decile_ = decile;
      std::fprintf(stderr, "%s: %s\n", who_.c_str(), stats);
    }
    std::fflush(stderr);
  }

 private:
  bool quiet_, tty_;
  std::string who_;
  int last_decile_ = 0;
  std::chrono::steady_clock::time_point last_draw_{};
};

/// SIGINT and SIGTERM for long work: the first asks it to stop between trials (stopRequests() > 0), another
/// more than a second later exits at once with 128 + the signal (what the folder holds stays consistent: rows
/// are whole).
inline std::atomic<int>& stopRequests() {
  static std::atomic<int> requests{0};
  return requests;
}
inline volatile sig_atomic_t& stopSignal() {
  static volatile sig_atomic_t sig = 0;
  return sig;
}
/// Seconds on the monotonic clock (async-signal-safe).
inline double monotonicSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
inline void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_flags = SA_RESTART;  // a write interrupted by the first signal goes on
  sa.sa_handler = [](int sig) {
    // One request often arrives twice (`timeout` signals the process and its group; a scheduler may signal
    // both the job and the step): a repeat within a second is the same request, a later one abandons the run.
    static volatile double first = 0.0;
    const double now = monotonicSeconds();
    stopSignal() = sig;
    if (stopRequests().load() == 0) {
      first = now;
      stopRequests().store(1);
    } else if (now - first > 1.0) {
      _exit(128 + sig);
    }
  };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
/// A test's signal at a chosen moment instead of after a wall-clock delay: with CONAV_TEST_SIGNAL_AFTER="SIG K"
/// (SIG: INT, TERM or KILL) the K-th trial this run finishes raises SIG in the process, from the progress
/// callback (after its rows are written), so a test of stopping and resuming knows how many trials were kept
/// on any machine. Unset (what every user sees): nothing.
class TestSignalAfter {
 public:
  TestSignalAfter() {
    const char* v = std::getenv("CONAV_TEST_SIGNAL_AFTER");
    if (v == nullptr) return;
    char name[8] = {};
    int k = 0;
    if (std::sscanf(v, "%7s %d", name, &k) != 2 || k < 1) return;
    const std::string n = name;
    signal_ = n == "INT" ? SIGINT : n == "TERM" ? SIGTERM : n == "KILL" ? SIGKILL : 0;
    after_ = k;
  }
  /// `finished`: the trials this run has finished so far.
  void operator()(int finished) {
    if (signal_ != 0 && finished == after_) std::raise(signal_);
  }

 private:
  int signal_ = 0, after_ = 0;
};

/// The exit status of work that a signal stopped: 130 (SIGINT), 143 (SIGTERM).
inline int stoppedExitCode() { return 128 + (stopSignal() != 0 ? static_cast<int>(stopSignal()) : SIGINT); }

}  // namespace conav::app
