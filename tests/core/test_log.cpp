#include "conav/core/log.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

struct Message {
  conav::log::Level level;
  std::string source, text;
};

TEST(Log, AnInstalledSinkReceivesEachMessageWithItsLevelAndSource) {
  std::vector<Message> got;
  {
    conav::log::ScopedSink sink([&](conav::log::Level l, std::string_view s, std::string_view t) {
      got.push_back({l, std::string(s), std::string(t)});
    });
    conav::log::warning("conav-ros", "waiting for the pose");
    conav::log::error("conav-view", conav::log::format("%d of %s", 3, "four"));
  }
  conav::log::info("conav", "after the guard: to the default sink, not to the vector");
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].level, conav::log::Level::warning);
  EXPECT_EQ(got[0].source, "conav-ros");
  EXPECT_EQ(got[0].text, "waiting for the pose");
  EXPECT_EQ(got[1].level, conav::log::Level::error);
  EXPECT_EQ(got[1].text, "3 of four");
}

TEST(Log, FormatIsNeverTruncated) {
  const std::string long_text(5000, 'x');
  EXPECT_EQ(conav::log::format("%s|%s", long_text.c_str(), "end"), long_text + "|end");
  EXPECT_EQ(conav::log::format("%s", ""), "");
}

}  // namespace
