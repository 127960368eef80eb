// Runs the `conav` program the tests were built with and captures what a user
// would see: the exit code and stdout + stderr together. For the CLI tests.
#pragma once

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace conav::test {

struct CliResult {
  int code;            ///< exit status (−1 if it did not exit normally)
  std::string output;  ///< stdout and stderr, interleaved
};

/// `exe args 2>&1` through the shell; `args` is pasted as is (quote paths with spaces).
inline CliResult runConav(const std::string& exe, const std::string& args) {
  const std::string cmd = exe + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return {-1, "popen failed: " + cmd};
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// A refusal of bad input as a user sees it: exit 2 and a message naming `named`; given `out`, nothing there.
inline void expectRefused(const CliResult& r, const std::string& named, const std::filesystem::path& out = {}) {
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(named), std::string::npos) << "no '" << named << "' in: " << r.output;
  if (!out.empty()) EXPECT_FALSE(std::filesystem::exists(out)) << out << ": nothing is written for bad input";
}

}  // namespace conav::test
