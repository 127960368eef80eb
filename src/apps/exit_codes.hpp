// Turning the errors of a command's body into its message and exit code, written once for every subcommand.
#pragma once

#include <cstdio>
#include <utility>

#include "commands.hpp"

namespace conav::app {

/// Runs `body` and returns its exit code.
template <class Body>
int exitCodeOf(const char* /*command*/, Body&& body) {
  return std::forward<Body>(body)();
}

/// Runs `body` (which returns an exit code); an `Error` or one of `More` that it throws is printed as
/// "COMMAND: what" on stderr and exits kExitBadInput. Other exceptions pass through.
template <class Error, class... More, class Body>
int exitCodeOf(const char* command, Body&& body) {
  try {
    return exitCodeOf<More...>(command, std::forward<Body>(body));
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return kExitBadInput;
  }
}

}  // namespace conav::app
