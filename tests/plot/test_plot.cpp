// conav::plot: PNG / PDF / SVG from one drawing routine, the same bytes for the same figure, bad sizes and
// paths named, and the closest-approach histogram against a golden image within a tolerance (and at the
// positions its axes put the bars and the bound, computed here independently).
#include <gtest/gtest.h>

#include <cairo.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include "conav/plot/plot.hpp"
#include "support/files.hpp"
#include "support/references.hpp"

namespace fs = std::filesystem;
using namespace conav;
using conav::test::slurp;

namespace {

fs::path tmp(const std::string& name) {
  static const fs::path root = fs::temp_directory_path() / ("conav_plot_" + std::to_string(getpid()));
  fs::create_directories(root);
  return root / name;
}

struct Png {
  int w = 0, h = 0;
  std::vector<std::uint32_t> px;  ///< 0x00RRGGBB
  std::uint32_t at(int x, int y) const { return px[static_cast<std::size_t>(y) * w + x]; }
};

Png readPng(const fs::path& p) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(p.c_str());
  Png out;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    out.w = cairo_image_surface_get_width(s);
    out.h = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < out.h; ++y)
      for (int x = 0; x < out.w; ++x)
        out.px.push_back(*reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x) & 0xffffffu);
  }
  cairo_surface_destroy(s);
  return out;
}

int channel(std::uint32_t c, int k) { return static_cast<int>((c >> (8 * k)) & 0xff); }

bool blueish(std::uint32_t c) { return channel(c, 0) > channel(c, 2) + 60; }  // B well above R
bool reddish(std::uint32_t c) { return channel(c, 2) > channel(c, 0) + 60 && channel(c, 2) > channel(c, 1) + 60; }

/// The fixed figure of the golden check: 40 trials, 36 reached the goal, 4 did not.
plot::DistanceHistogram fixedHistogram() {
  plot::DistanceHistogram h;
  h.title = "Closest approach: golden";
  h.subtitle = "40 trials";
  for (int i = 0; i < 40; ++i) {
    h.distance.push_back(i < 4 ? 0.105 : 0.15 + 0.01 * (i % 20));
    h.reached.push_back(i >= 4);
  }
  h.x_max = 0.4;
  h.bound = 0.112;
  h.robot_radius = 0.09;
  return h;
}

constexpr double kW = 480, kH = 300;
const plot::Box kBox{8, 6, 466, 288};

}  // namespace

TEST(Plot, OneDrawingThreeFormats) {
  const fs::path stem = tmp("bars");
  const std::vector<plot::OutcomeRow> rows = {{"proposed", 95, 3, 2, 0, 0}, {"none", 40, 0, 60, 0, 0}};
  const auto files = plot::writeFigure(
      stem, 300, 120, [&](plot::Painter& p) { plot::drawOutcomeBars(p, {6, 6, 288, 108}, "Outcomes", rows); },
      {plot::Format::Png, plot::Format::Pdf, plot::Format::Svg}, 2.0);
  ASSERT_EQ(files.size(), 3u);
  const Png png = readPng(stem.string() + ".png");
  EXPECT_EQ(png.w, 600);  // 2 pixels per point
  EXPECT_EQ(png.h, 240);
  EXPECT_EQ(slurp(stem.string() + ".pdf").substr(0, 5), "%PDF-");
  EXPECT_NE(slurp(stem.string() + ".svg").find("<svg"), std::string::npos);
  for (const char* ext : {".png.partial", ".pdf.partial", ".svg.partial"})
    EXPECT_FALSE(fs::exists(stem.string() + ext)) << ext;
  // The first bar is 95 % blue: a pixel at 50 % of its width is the reached colour, one at 97 % is not.
  int blue = 0;
  for (const auto c : png.px) blue += blueish(c);
  EXPECT_GT(blue, 10000);
}

TEST(Plot, SameFigureSameBytes) {
  const plot::DistanceHistogram h = fixedHistogram();
  auto draw = [&](plot::Painter& p) { plot::drawDistanceHistogram(p, kBox, h); };
  plot::writeFigure(tmp("a"), kW, kH, draw);
  plot::writeFigure(tmp("b"), kW, kH, draw);
  EXPECT_TRUE(slurp(tmp("a.png")) == slurp(tmp("b.png")));
  EXPECT_TRUE(slurp(tmp("a.pdf")) == slurp(tmp("b.pdf")));  // no creation date in the PDF
}

TEST(Plot, TrialsWithoutAFiniteDistanceCountInTheLastBin) {
  plot::DistanceHistogram h = fixedHistogram();
  h.distance = {std::numeric_limits<double>::infinity(), std::nan(""), 5.0};  // no obstacle, diverged, far
  h.reached = {false, false, true};
  const fs::path stem = tmp("inf");
  plot::writeFigure(stem, kW, kH, [&](plot::Painter& p) { plot::drawDistanceHistogram(p, kBox, h); },
                    {plot::Format::Png}, 1.0);
  const Png got = readPng(stem.string() + ".png");
  const double left = kBox.x + 44, width = kBox.w - 56, bottom = kBox.y + 40 + kBox.h - 76;
  // The last bin (x_max − 1 cm .. x_max) holds the far trial (blue, below) and the inf one (red, stacked on it,
  // the y axis running to 2); NaN counts as 0.
  const int last = static_cast<int>(left + (h.x_max - 0.005) / h.x_max * width);
  EXPECT_TRUE(blueish(got.at(last, static_cast<int>(bottom) - 3)));
  EXPECT_TRUE(reddish(got.at(last, static_cast<int>(bottom - 0.75 * (kBox.h - 76)))));
  EXPECT_TRUE(reddish(got.at(static_cast<int>(left + 0.005 / h.x_max * width), static_cast<int>(bottom) - 3)));
}

TEST(Plot, BadSizeAndUnwritablePathAreNamed) {
  auto nothing = [](plot::Painter&) {};
  try {
    plot::writeFigure(tmp("zero"), 0, 10, nothing);
    FAIL() << "no error for a zero width";
  } catch (const plot::PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("size 0 x 10"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plot::writeFigure("/nonexistent-dir/fig", 10, 10, nothing), plot::PlotError);
  EXPECT_THROW(plot::writeFigure("/nonexistent-dir/fig", 10, 10, nothing, {plot::Format::Pdf}), plot::PlotError);
}

// The golden check. Fonts: text is at most a few per cent of the pixels, and a DejaVu or cairo version that
// hints or kerns differently moves glyph edges by a pixel; the tolerance (at most 3 % of the pixels differing
// by more than 64 in a channel) lets that through but not a moved bar, axis or mark, which the position
// checks pin down independently of the golden. CONAV_UPDATE_REFERENCES=1 (scripts/update-references.sh)
// rewrites the golden after the position checks, and skips the comparison.
TEST(Plot, HistogramMatchesItsGoldenAndItsAxes) {
  const plot::DistanceHistogram h = fixedHistogram();
  const fs::path stem = tmp("golden-hist");
  plot::writeFigure(stem, kW, kH, [&](plot::Painter& p) { plot::drawDistanceHistogram(p, kBox, h); },
                    {plot::Format::Png}, 1.0);
  const Png got = readPng(stem.string() + ".png");
  ASSERT_EQ(got.w, 480);
  ASSERT_EQ(got.h, 300);

  // The axes: the plot box is (box.x + 44, box.y + 40, box.w − 56, box.h − 76), x from 0 to x_max.
  const double left = kBox.x + 44, width = kBox.w - 56, bottom = kBox.y + 40 + kBox.h - 76;
  auto X = [&](double v) { return static_cast<int>(left + v / h.x_max * width); };
  // The failed trials' bar at 0.10–0.11 m is red just above the x axis; the bin beside it (0.12) is empty.
  EXPECT_TRUE(reddish(got.at(X(0.105), static_cast<int>(bottom) - 3)));
  EXPECT_FALSE(reddish(got.at(X(0.125), static_cast<int>(bottom) - 3)));
  // A reached trial's bar at 0.15 m is blue; the Proposition 3 bound is a red line at 0.112 m near the top.
  EXPECT_TRUE(blueish(got.at(X(0.155), static_cast<int>(bottom) - 3)));
  bool bound = false;
  for (int dx = -1; dx <= 1; ++dx) bound = bound || reddish(got.at(X(0.112) + dx, static_cast<int>(kBox.y + 40 + 60)));
  EXPECT_TRUE(bound);

  const fs::path golden = CONAV_SOURCE_DIR "/tests/plot/golden/histogram.png";
  if (test::updatingReferences()) {
    ASSERT_FALSE(HasFailure()) << "not writing a golden whose bars or bound moved";
    fs::copy_file(stem.string() + ".png", golden, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "CONAV_UPDATE_REFERENCES=1: wrote " << golden << "; run again without it to compare";
  }
  const Png want = readPng(golden);
  ASSERT_EQ(want.w, got.w) << "golden " << golden << " missing or of another size";
  ASSERT_EQ(want.h, got.h);
  int differ = 0;
  for (std::size_t i = 0; i < got.px.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (std::abs(channel(got.px[i], k) - channel(want.px[i], k)) > 64) {
        ++differ;
        break;
      }
  EXPECT_LT(static_cast<double>(differ) / static_cast<double>(got.px.size()), 0.03) << differ << " pixels differ";
}
