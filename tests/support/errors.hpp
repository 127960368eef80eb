// What the parsers and writers report when they refuse their input: the tests of the configs, scenarios, suites
// and output folders check that the message names the value and the rule.
#pragma once

#include <string>
#include <vector>

namespace conav::test {

/// The problems `Error` lists (Error::problems()) when `parse` throws it; an empty list when it succeeds.
template <class Error, class Parse>
std::vector<std::string> problemsOf(Parse parse) {
  try {
    parse();
  } catch (const Error& e) {
    return e.problems();
  }
  return {};
}

/// Whether one of the problems names both `a` and `b`.
inline bool mentions(const std::vector<std::string>& problems, const std::string& a, const std::string& b = "") {
  for (const auto& p : problems)
    if (p.find(a) != std::string::npos && p.find(b) != std::string::npos) return true;
  return false;
}

/// The message of the `Error` that `call` throws; "" when it throws none (another exception goes on up).
template <class Error, class Call>
std::string errorOf(Call call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace conav::test
