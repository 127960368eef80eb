// The one switch that turns the reference tests (render and plot goldens, the MuJoCo fidelity record) from
// checking their committed reference into rewriting it: CONAV_UPDATE_REFERENCES=1, set by
// scripts/update-references.sh (docs/testing.md). A run in that mode writes and reports; it never compares a
// reference with what it just wrote: the comparisons skip, and the next run without the switch checks.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace conav::test {

/// True when CONAV_UPDATE_REFERENCES=1: this run rewrites the references.
inline bool updatingReferences() {
  const char* env = std::getenv("CONAV_UPDATE_REFERENCES");
  return env != nullptr && std::string(env) == "1";
}

}  // namespace conav::test

/// In the update mode, ends the calling test (skipped) before it compares anything with `reference`.
#define CONAV_SKIP_WHILE_UPDATING(reference)                                                             \
  if (::conav::test::updatingReferences())                                                               \
  GTEST_SKIP() << "CONAV_UPDATE_REFERENCES=1: " << (reference) << " is rewritten by this run; run again " \
                  "without it to check"
