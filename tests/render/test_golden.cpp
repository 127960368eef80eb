// Golden keyframes: the showcase episodes re-run deterministically and
// rendered, compared with renders/*.png at the stated per-pixel tolerance
// (render::kGoldenChannelTolerance, kGoldenMaxMismatchFraction). A failing
// frame is written with a diff image into the build tree. Regenerate the
// goldens on purpose with scripts/update-references.sh (CONAV_UPDATE_REFERENCES=1:
// each case writes its frames and skips the comparison) and review them
// before committing.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "conav/render/golden.hpp"

#include "support/references.hpp"

namespace fs = std::filesystem;
using namespace conav;

namespace conav::render {
// Readable test parameters in gtest's output.
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }
}  // namespace conav::render

namespace {

class Golden : public testing::TestWithParam<render::GoldenCase> {};

std::string caseName(const testing::TestParamInfo<render::GoldenCase>& info) { return info.param.name; }

}  // namespace

TEST_P(Golden, KeyframesMatchTheCommittedRenders) {
  const render::GoldenCase& c = GetParam();
  const fs::path goldens = fs::path(CONAV_SOURCE_DIR) / "renders";
  const fs::path failures = fs::path(CONAV_BINARY_DIR) / "tests/render/golden-failures";
  const std::vector<render::GoldenFrame> frames = render::renderGoldenCase(c, CONAV_SOURCE_DIR);
  ASSERT_EQ(frames.size(), c.times.size() + (c.summary ? 1 : 0));
  if (test::updatingReferences()) {
    std::string wrote;
    for (const auto& f : frames) {
      render::writePng(goldens / f.file, f.image);
      wrote += " " + f.file;
    }
    GTEST_SKIP() << "CONAV_UPDATE_REFERENCES=1: wrote" << wrote << " in " << goldens
                 << "; run again without it to compare";
  }
  for (const auto& f : frames) {
    SCOPED_TRACE(f.file);
    const fs::path golden = goldens / f.file;
    ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run scripts/update-references.sh";
    const render::Image expected = render::readPng(golden);
    const render::ImageDiff d = render::compareImages(expected, f.image, render::kGoldenChannelTolerance);
    const bool ok = d.same_size && d.fraction() <= render::kGoldenMaxMismatchFraction;
    if (!ok) {
      fs::create_directories(failures);
      const fs::path actual = failures / f.file;
      fs::path diff = actual;
      diff.replace_extension(".diff.png");
      render::writePng(actual, f.image);
      render::writePng(diff, d.visual);
      ADD_FAILURE() << f.file << ": " << d.mismatched << " of " << d.pixels << " pixels differ by more than "
                    << render::kGoldenChannelTolerance << "/255 (max " << d.max_channel_diff << "; allowed "
                    << render::kGoldenMaxMismatchFraction * 100 << " %)" << (d.same_size ? "" : ", sizes differ")
                    << ".\n  rendered: " << actual << "\n  diff (red = differs): " << diff << "\n  golden: "
                    << golden << "\n  if the change is intended: scripts/update-references.sh";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Showcases, Golden, testing::ValuesIn(render::goldenCases()), caseName);

TEST(GoldenCompare, HalvingAveragesTwoByTwoBlocks) {
  render::Image a;
  a.width = 4;
  a.height = 2;
  a.rgb = {0, 0, 0, 255, 255, 255, 10, 10, 10, 10, 10, 10,  //
           255, 255, 255, 0, 0, 0, 10, 10, 10, 11, 11, 11};
  const render::Image h = render::halve(a);
  ASSERT_EQ(h.width, 2);
  ASSERT_EQ(h.height, 1);
  EXPECT_EQ(h.at(0, 0)[0], 128);  // (0 + 255 + 255 + 0 + 2) / 4
  EXPECT_EQ(h.at(1, 0)[1], 10);   // (10 + 10 + 10 + 11 + 2) / 4
}

TEST(GoldenCompare, ToleranceIsPerPixelAndPerChannel) {
  render::Image a;
  a.width = 4;
  a.height = 2;
  a.rgb.assign(24, 100);
  render::Image b = a;
  b.rgb[0] = 100 + render::kGoldenChannelTolerance;      // within the tolerance
  b.rgb[5] = 100 + render::kGoldenChannelTolerance + 1;  // pixel 1, blue: beyond
  const render::ImageDiff d = render::compareImages(a, b, render::kGoldenChannelTolerance);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.pixels, 8);
  EXPECT_EQ(d.mismatched, 1);
  EXPECT_EQ(d.max_channel_diff, render::kGoldenChannelTolerance + 1);
  EXPECT_EQ(d.visual.rgb[3], 255);  // marked red
  EXPECT_EQ(d.visual.rgb[4], 0);
  render::Image c = a;
  c.width = 8;
  c.height = 1;
  EXPECT_FALSE(render::compareImages(a, c, 0).same_size);
}
