// `conav report DIR... [--out DIR]`: report.md and PNG plots from batch
// outputs: the outcome table per plant and condition (the paper's row for
// comparison), histograms of the minimum obstacle distance with the
// Proposition 3 bound marked, trajectory montages, and the three conditions
// side by side on the same scenarios. Plots are drawn into an RGB buffer with
// a built-in 5×7 font and saved with lodepng.
#include <lodepng.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "conav/sim/batch.hpp"
#include "conav/sim/logs.hpp"
#include "conav/sim/scenario.hpp"
#include "conav/sim/sweep.hpp"

namespace fs = std::filesystem;

namespace conav::app {

namespace {

// ---- raster -----------------------------------------------------------------

struct Rgb {
  unsigned char r, g, b;
};
constexpr Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0}, kGrid{225, 225, 225}, kAxis{60, 60, 60},
    kBar{70, 120, 180}, kBarBad{210, 60, 50}, kBound{200, 30, 30}, kPaper{30, 110, 40}, kRobot{120, 120, 120},
    kObstacle{150, 150, 150}, kActivation{228, 228, 228}, kPath{30, 90, 200}, kStart{20, 150, 40},
    kGoal{200, 40, 40}, kArena{90, 90, 90};

/// 5×7 glyphs, one byte per row (bit 4 = leftmost column). Lower case prints as upper case.
const std::array<unsigned char, 7>* glyph(char c) {
  static const std::map<char, std::array<unsigned char, 7>> font = {
      {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
      {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
      {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
      {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
      {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
      {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
      {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
      {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
      {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
      {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
      {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
      {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
      {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
      {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
      {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
      {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
      {' ', {0, 0, 0, 0, 0, 0, 0}},                      {'.', {0, 0, 0, 0, 0, 0x0C, 0x0C}},
      {',', {0, 0, 0, 0, 0x0C, 0x04, 0x08}},             {'-', {0, 0, 0, 0x1F, 0, 0, 0}},
      {'+', {0, 0x04, 0x04, 0x1F, 0x04, 0x04, 0}},       {':', {0, 0x0C, 0x0C, 0, 0x0C, 0x0C, 0}},
      {'/', {0, 0x01, 0x02, 0x04, 0x08, 0x10, 0}},       {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
      {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}}, {'=', {0, 0, 0x1F, 0, 0x1F, 0, 0}},
      {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}}, {'_', {0, 0, 0, 0, 0, 0, 0x1F}},
      {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}}, {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
      {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}}, {'#', {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}},
      {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0, 0x04}},    {'!', {0x04, 0x04, 0x04, 0x04, 0x04, 0, 0x04}},
      {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}}, {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
      {'*', {0, 0x04, 0x15, 0x0E, 0x15, 0x04, 0}},       {'\'', {0x0C, 0x04, 0x08, 0, 0, 0, 0}},
  };
  const char u = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
  const auto it = font.find(u);
  return it == font.end() ? &font.at('?') : &it->second;
}

class Canvas {
 public:
  Canvas(int w, int h, Rgb bg = kWhite)
      : w_(w), h_(h), rgb_(static_cast<std::size_t>(w * h * 3)), clip_{0, 0, w, h} {
    rect(0, 0, w, h, bg);
  }
  int width() const { return w_; }
  int height() const { return h_; }

  /// Drawing outside [x0, x1) × [y0, y1) is dropped; clip() with no arguments resets it.
  void clip(int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
    clip_ = {x0, y0, x1 < 0 ? w_ : x1, y1 < 0 ? h_ : y1};
  }
  void px(int x, int y, Rgb c) {
    if (x < std::max(0, clip_[0]) || y < std::max(0, clip_[1]) || x >= std::min(w_, clip_[2]) ||
        y >= std::min(h_, clip_[3]))
      return;
    auto* p = &rgb_[static_cast<std::size_t>((y * w_ + x) * 3)];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  void rect(int x0, int y0, int x1, int y1, Rgb c) {  // filled, [x0, x1) × [y0, y1)
    for (int y = std::max(0, y0); y < std::min(h_, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(w_, x1); ++x) px(x, y, c);
  }
  void frame(int x0, int y0, int x1, int y1, Rgb c) {
    line(x0, y0, x1, y0, c);
    line(x1, y0, x1, y1, c);
    line(x1, y1, x0, y1, c);
    line(x0, y1, x0, y0, c);
  }
  void line(double x0, double y0, double x1, double y1, Rgb c, int thick = 1, int dash = 0) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int n = std::max(1, static_cast<int>(std::ceil(len * 2)));
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      if (dash > 0 && static_cast<int>(t * len / dash) % 2 == 1) continue;
      const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0))), y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
      rect(x - thick / 2, y - thick / 2, x - thick / 2 + thick, y - thick / 2 + thick, c);
    }
  }
  void disc(double cx, double cy, double r, Rgb c) {
    for (int y = static_cast<int>(std::floor(cy - r)); y <= static_cast<int>(std::ceil(cy + r)); ++y)
      for (int x = static_cast<int>(std::floor(cx - r)); x <= static_cast<int>(std::ceil(cx + r)); ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) px(x, y, c);
  }
  void ring(double cx, double cy, double r, Rgb c) {
    const int n = std::max(24, static_cast<int>(2 * M_PI * r * 1.5));
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
      line(cx + r * std::cos(a0), cy + r * std::sin(a0), cx + r * std::cos(a1), cy + r * std::sin(a1), c);
    }
  }
  static int textWidth(const std::string& s, int scale = 1) { return static_cast<int>(s.size()) * 6 * scale; }
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1) {  // top-left; 7·scale high
    for (const char ch : s) {
      const auto& g = *glyph(ch);
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (g[static_cast<std::size_t>(row)] & (0x10 >> col)) rect(x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale, c);
      x += 6 * scale;
    }
  }
  void save(const fs::path& path) const {
    unsigned char* png = nullptr;
    std::size_t size = 0;
    const unsigned err =
        lodepng_encode24(&png, &size, rgb_.data(), static_cast<unsigned>(w_), static_cast<unsigned>(h_));
    if (err != 0) {
      std::free(png);
      throw sim::OutputError("cannot encode '" + path.string() + "': " + lodepng_error_text(err));
    }
    const std::string bytes(reinterpret_cast<const char*>(png), size);
    std::free(png);
    sim::writeFileAtomic(path, bytes);
  }

 private:
  int w_, h_;
  std::vector<unsigned char> rgb_;
  std::array<int, 4> clip_;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// A "nice" tick step (1, 2 or 5 × 10^k) giving at most `max_ticks` ticks over `range`.
double niceStep(double range, int max_ticks) {
  if (!(range > 0)) return 1.0;
  const double raw = range / max_ticks;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

// ---- the batches -----------------------------------------------------------

struct Loaded {
  std::string dir, label;
  std::string cell;  ///< a sweep cell's axis labels ("eq5 lab"); empty for a plain batch
  sim::BatchResult batch;
  sim::BatchAggregate agg;
};

int conditionRank(const std::string& c) {
  return c == "proposed" ? 0 : c == "collision-only" ? 1 : c == "none" ? 2 : 3;
}

std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

// ---- histogram of the minimum obstacle distance -----------------------------

/// Bins of 1 cm on [0, x_max); larger distances count in the last bin.
void drawHistogram(const Loaded& l, double x_max, const fs::path& path) {
  constexpr int W = 640, H = 420, L = 60, R = 20, T = 58, B = 52;
  constexpr double kBin = 0.01;
  Canvas c(W, H);
  const int bins = static_cast<int>(std::ceil(x_max / kBin - 1e-9));
  std::vector<int> ok(static_cast<std::size_t>(bins), 0), bad(static_cast<std::size_t>(bins), 0);
  int beyond = 0, y_max = 1;
  for (const auto& t : l.batch.trials) {
    const double d = std::max(0.0, t.summary.min_obstacle_distance);
    beyond += d >= x_max ? 1 : 0;
    const auto b = static_cast<std::size_t>(std::min(bins - 1, static_cast<int>(d / kBin)));
    (t.summary.reached_goal ? ok : bad)[b] += 1;
    y_max = std::max(y_max, ok[b] + bad[b]);
  }
  const double ystep = niceStep(y_max, 6);
  const double y_top = std::ceil(y_max / ystep) * ystep;
  const int pw = W - L - R, ph = H - T - B;
  auto X = [&](double v) { return L + v / x_max * pw; };
  auto Y = [&](double v) { return T + ph - v / y_top * ph; };

  for (double v = 0; v <= y_top + 1e-9; v += ystep) {
    c.line(L, Y(v), L + pw, Y(v), kGrid);
    const std::string s = fmt("%.0f", v);
    c.text(L - 6 - Canvas::textWidth(s), static_cast<int>(Y(v)) - 3, s, kAxis);
  }
  const double xstep = x_max > 0.6 ? 0.1 : 0.05;
  for (double v = 0; v <= x_max + 1e-9; v += xstep) {
    c.line(X(v), T + ph, X(v), T + ph + 4, kAxis);
    const std::string s = fmt("%.2f", v);
    c.text(static_cast<int>(X(v)) - Canvas::textWidth(s) / 2, T + ph + 8, s, kAxis);
  }
  for (int b = 0; b < bins; ++b) {
    const int x0 = static_cast<int>(X(b * kBin)) + 1, x1 = static_cast<int>(X((b + 1) * kBin));
    const auto i = static_cast<std::size_t>(b);
    c.rect(x0, static_cast<int>(Y(ok[i])), x1, static_cast<int>(Y(0)), kBar);
    c.rect(x0, static_cast<int>(Y(ok[i] + bad[i])), x1, static_cast<int>(Y(ok[i])), kBarBad);
  }
  c.line(L, T + ph, L + pw, T + ph, kAxis);
  c.line(L, T, L, T + ph, kAxis);

  const double bound = l.agg.proposition3_bound, radius = l.batch.params.robot.radius;
  struct Mark {
    double x;
    Rgb color;
    std::string text;
    int dash;
  };
  const Mark marks[] = {{radius, kRobot, "ROBOT RADIUS R = " + fmt("%.2f", radius) + " (CONTACT)", 4},
                        {bound, kBound, "PROP. 3 BOUND " + fmt("%.3f", bound), 0},
                        {0.19, kPaper, "PAPER'S MINIMUM 0.19", 8}};
  int legend_w = 0;
  for (const Mark& m : marks) legend_w = std::max(legend_w, Canvas::textWidth(m.text));
  const int lx = L + pw - legend_w - 34, ly = T + 6;
  c.rect(lx - 6, ly - 5, L + pw - 4, ly + 3 * 12 + 1, kWhite);
  c.frame(lx - 6, ly - 5, L + pw - 4, ly + 3 * 12 + 1, kGrid);
  int row = 0;
  for (const Mark& m : marks) {
    if (m.x <= x_max) c.line(X(m.x), T, X(m.x), T + ph, m.color, 2, m.dash);
    const int y = ly + 12 * row++;
    c.line(lx, y + 3, lx + 22, y + 3, m.color, 2, m.dash > 0 ? 4 : 0);
    c.text(lx + 28, y, m.text, m.color);
  }
  c.text(L, 10, upper("min obstacle distance: " + l.label), kBlack, 2);
  c.text(L, 32,
         std::to_string(l.agg.trials) + " TRIALS: " + std::to_string(l.agg.reached_goal) + " REACHED THE GOAL (BLUE), " +
             std::to_string(l.agg.trials - l.agg.reached_goal) + " NOT (RED); MIN " +
             fmt("%.3f", l.agg.min_obstacle_distance) +
             (beyond > 0 ? "; " + std::to_string(beyond) + " > " + fmt("%.2f", x_max) + " IN LAST BIN" : ""),
         kAxis);
  const std::string xl = "MIN OVER THE EPISODE OF LAMBDA_O, ROBOT CENTRE TO NEAREST OBSTACLE EDGE (M)";
  c.text(L + pw / 2 - Canvas::textWidth(xl) / 2, H - 18, xl, kAxis);
  c.text(4, T - 14, "TRIALS", kAxis);
  c.save(path);
}

// ---- trajectory tiles --------------------------------------------------------

std::string outcomeWord(const sim::EpisodeSummary& s) {
  switch (s.outcome) {
    case sim::Outcome::ReachedGoal: return "REACHED " + fmt("%.1f S", s.duration_s);
    case sim::Outcome::Collided: return "COLLIDED";
    case sim::Outcome::Timeout: return "TIMEOUT";
    case sim::Outcome::OperatorStopped: return "STOPPED";
    case sim::Outcome::Error: return "ERROR";
  }
  return "?";
}

/// A scene file without an arena: the box around start, goal and obstacles, with a margin.
sim::Arena sceneBounds(const sim::Scenario& sc) {
  sim::Arena a{sc.start.x, sc.start.x, sc.start.y, sc.start.y};
  auto grow = [&](double x, double y, double r) {
    a.xmin = std::min(a.xmin, x - r);
    a.xmax = std::max(a.xmax, x + r);
    a.ymin = std::min(a.ymin, y - r);
    a.ymax = std::max(a.ymax, y + r);
  };
  grow(sc.goal.x, sc.goal.y, 0.0);
  for (const auto& o : sc.obstacles) grow(o.center.x(), o.center.y(), o.radius);
  constexpr double kMargin = 0.5;
  return {a.xmin - kMargin, a.xmax + kMargin, a.ymin - kMargin, a.ymax + kMargin};
}

void drawTile(Canvas& c, int x0, int y0, int size, const Loaded& l, const sim::TrialResult& t,
              const std::string& heading) {
  const sim::Scenario sc = sim::trialScenario(l.batch, t);  // the batch's own record of the scene
  const sim::Arena arena = sc.arena.value_or(sceneBounds(sc));
  const int top = 22, pad = 4;
  const double span = std::max(arena.xmax - arena.xmin, arena.ymax - arena.ymin);
  const double scale = (size - 2 * pad - top) / span;
  const double ox = x0 + pad + ((size - 2 * pad) - (arena.xmax - arena.xmin) * scale) / 2;
  const double oy = y0 + top + (size - top - pad) - ((size - top - pad) - (arena.ymax - arena.ymin) * scale) / 2;
  auto X = [&](double x) { return ox + (x - arena.xmin) * scale; };
  auto Y = [&](double y) { return oy - (y - arena.ymin) * scale; };  // y up

  c.clip(x0, y0, x0 + size, y0 + size);
  c.frame(x0, y0, x0 + size - 1, y0 + size - 1, kGrid);
  c.frame(static_cast<int>(X(arena.xmin)), static_cast<int>(Y(arena.ymax)), static_cast<int>(X(arena.xmax)),
          static_cast<int>(Y(arena.ymin)), kArena);
  const double la = l.batch.params.guidance.lambda_a;
  for (const auto& o : sc.obstacles) c.disc(X(o.center.x()), Y(o.center.y()), (o.radius + la) * scale, kActivation);
  for (const auto& o : sc.obstacles) c.disc(X(o.center.x()), Y(o.center.y()), o.radius * scale, kObstacle);
  c.ring(X(sc.goal.x), Y(sc.goal.y), l.batch.params.pilot.stop_distance * scale, kGoal);
  const auto& tr = t.trajectory;
  for (std::size_t i = 1; i < tr.size(); ++i) c.line(X(tr[i - 1].x), Y(tr[i - 1].y), X(tr[i].x), Y(tr[i].y), kPath, 2);
  c.disc(X(sc.start.x), Y(sc.start.y), 4, kStart);
  c.line(X(sc.start.x), Y(sc.start.y), X(sc.start.x + 0.35 * std::cos(sc.start.theta)),
         Y(sc.start.y + 0.35 * std::sin(sc.start.theta)), kStart, 2);
  c.line(X(sc.goal.x) - 4, Y(sc.goal.y) - 4, X(sc.goal.x) + 4, Y(sc.goal.y) + 4, kGoal, 2);
  c.line(X(sc.goal.x) - 4, Y(sc.goal.y) + 4, X(sc.goal.x) + 4, Y(sc.goal.y) - 4, kGoal, 2);
  if (!tr.empty() && !t.summary.reached_goal) {
    c.ring(X(tr.back().x), Y(tr.back().y), l.batch.params.robot.radius * scale + 2, kBarBad);
    c.ring(X(tr.back().x), Y(tr.back().y), l.batch.params.robot.radius * scale + 3, kBarBad);
  }
  c.text(x0 + 4, y0 + 3, heading, t.summary.reached_goal ? kBlack : kBarBad);
  c.text(x0 + 4, y0 + 12, outcomeWord(t.summary) + ", MIN " + fmt("%.3f", t.summary.min_obstacle_distance), kAxis);
  c.clip();
}

/// Up to `count` distinct trials: failures first (at most count − 3), then the
/// closest passes (up to count − 1 in all), then the first trials.
std::vector<std::size_t> pickTrials(const Loaded& l, std::size_t count) {
  std::vector<std::size_t> order, by_distance(l.batch.trials.size());
  std::set<std::size_t> seen;
  auto add = [&](std::size_t i, std::size_t limit) {
    if (order.size() < limit && seen.insert(i).second) order.push_back(i);
  };
  for (const int f : l.agg.failures) add(static_cast<std::size_t>(f), count > 3 ? count - 3 : count);
  for (std::size_t i = 0; i < by_distance.size(); ++i) by_distance[i] = i;
  std::stable_sort(by_distance.begin(), by_distance.end(), [&](std::size_t a, std::size_t b) {
    return l.batch.trials[a].summary.min_obstacle_distance < l.batch.trials[b].summary.min_obstacle_distance;
  });
  for (const std::size_t i : by_distance)
    if (l.batch.trials[i].summary.reached_goal) add(i, count > 1 ? count - 1 : count);
  for (std::size_t i = 0; i < l.batch.trials.size(); ++i) add(i, count);
  return order;
}

std::vector<std::size_t> drawMontage(const Loaded& l, const fs::path& path) {
  constexpr int kTile = 250, kCols = 3;
  const auto picked = pickTrials(l, 9);
  const int rows = std::max(1, static_cast<int>((picked.size() + kCols - 1) / kCols));
  Canvas c(kCols * kTile, rows * kTile + 28);
  c.text(6, 6, upper("trajectories: " + l.label), kBlack, 2);
  for (std::size_t k = 0; k < picked.size(); ++k) {
    const auto& t = l.batch.trials[picked[k]];
    drawTile(c, static_cast<int>(k % kCols) * kTile, 28 + static_cast<int>(k / kCols) * kTile, kTile, l, t,
             "SEED " + std::to_string(t.summary.seed));
  }
  c.save(path);
  return picked;
}

/// Same scenarios under each condition: rows = seeds, columns = conditions.
std::vector<std::uint64_t> drawComparison(const std::vector<const Loaded*>& cols, const fs::path& path) {
  std::vector<std::map<std::uint64_t, const sim::TrialResult*>> by_seed(cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c)
    for (const auto& t : cols[c]->batch.trials) by_seed[c][t.summary.seed] = &t;
  std::vector<std::uint64_t> common;
  for (const auto& [seed, t] : by_seed[0]) {
    bool everywhere = true;
    for (std::size_t c = 1; c < cols.size(); ++c) everywhere = everywhere && by_seed[c].count(seed) > 0;
    if (everywhere) common.push_back(seed);
  }
  if (common.empty()) return {};
  // Most telling first: seeds where the first column reached the goal and another did not.
  auto score = [&](std::uint64_t seed) {
    int s = 0;
    for (std::size_t c = 1; c < cols.size(); ++c) s += by_seed[c][seed]->summary.reached_goal ? 0 : 1;
    return (by_seed[0][seed]->summary.reached_goal ? 10 : 0) + s;
  };
  std::stable_sort(common.begin(), common.end(), [&](std::uint64_t a, std::uint64_t b) { return score(a) > score(b); });
  common.resize(std::min<std::size_t>(common.size(), 4));
  constexpr int kTile = 250;
  Canvas img(static_cast<int>(cols.size()) * kTile, static_cast<int>(common.size()) * kTile + 28);
  img.text(6, 6, upper("same scenarios, " + cols[0]->batch.meta.plant + " plant"), kBlack, 2);
  for (std::size_t r = 0; r < common.size(); ++r)
    for (std::size_t c = 0; c < cols.size(); ++c)
      drawTile(img, static_cast<int>(c) * kTile, 28 + static_cast<int>(r) * kTile, kTile, *cols[c],
               *by_seed[c][common[r]], upper(cols[c]->batch.meta.condition) + " SEED " + std::to_string(common[r]));
  img.save(path);
  return common;
}

// ---- report.md ------------------------------------------------------------------

std::string md(double v, const char* f = "%.3f") { return std::isfinite(v) && v >= 0 ? fmt(f, v) : "–"; }

std::string slug(const std::string& s) {
  std::string o;
  for (const char ch : s)
    if (std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '-') o += ch;
    else if (o.empty() || o.back() != '_') o += '_';
  return o;
}

/// report.md and the plots; throws OutputError.
void writeReport(std::vector<Loaded>& loaded, const std::vector<std::string>& dirs, const std::string& out,
                 const std::string& sweeps) {
  std::stable_sort(loaded.begin(), loaded.end(), [](const Loaded& a, const Loaded& b) {
    const auto& ma = a.batch.meta;
    const auto& mb = b.batch.meta;
    if (ma.plant != mb.plant) return ma.plant < mb.plant;
    if (ma.op != mb.op) return ma.op < mb.op;
    return conditionRank(ma.condition) < conditionRank(mb.condition);
  });
  std::map<std::string, int> label_count;
  for (auto& l : loaded)
    if (++label_count[l.label] > 1) l.label += " #" + std::to_string(label_count[l.label]);

  // One distance axis for every plot, so that the conditions compare at a glance; what lies
  // beyond 0.6 m (far from every obstacle) is not the interesting part.
  double x_max = 0.3;
  for (const auto& l : loaded)
    for (const auto& t : l.batch.trials) x_max = std::max(x_max, t.summary.min_obstacle_distance + 0.01);
  x_max = std::min(0.6, std::ceil(x_max / 0.05) * 0.05);

  std::string r = "# conav batch report\n\n";
  r += "Written by `conav report";
  for (const auto& d : dirs) r += " " + d;
  r += "`. Protocol: the paper's Section VI-A (5 random non-overlapping circles, start and goal at least "
       "lambda_a from every obstacle); trial i of a sweep with seed S is `conav run --seed S+i`.\n\n";
  r += sweeps;
  r += "## Outcomes\n\n";
  r += "| plant | operator | condition | trials | reached goal | collisions | timeouts | min obstacle distance (m): all "
       "(reached the goal) | Prop. 3 bound (m) | max final goal distance (m) | mean time to goal (s) | plan failures / plans | "
       "replanning p50 / p99 (ms) | \\|f\\| p99 / max | acceptance |\n";
  r += "|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|---|\n";
  r += "| paper (Sec. VI-A) | virtual pilot | proposed | 100 | 100 | – | – | 0.19 (0.19) | – | 0.25 | – | – | – | – | – |\n";
  for (const auto& l : loaded) {
    const auto& a = l.agg;
    const auto& m = l.batch.meta;
    r += "| " + (l.cell.empty() ? m.plant : l.cell + " " + m.plant) + " | " + m.op + " | " + m.condition + " | " +
         std::to_string(a.trials) + " | " +
         std::to_string(a.reached_goal) + " | " + std::to_string(a.collisions) + " | " + std::to_string(a.timeouts) +
         " | " + md(a.min_obstacle_distance) + " (" + md(a.min_obstacle_distance_reached) + ") | " +
         md(a.proposition3_bound) + " | " +
         md(a.max_final_goal_distance) + " | " + md(a.mean_time_to_goal, "%.2f") + " | " +
         (a.plans > 0 ? std::to_string(a.plan_failures) + " / " + std::to_string(a.plans) : "–") + " | " +
         (a.plans > 0 ? md(a.plan_time_p50 * 1e3, "%.1f") + " / " + md(a.plan_time_p99 * 1e3, "%.1f") : "–") + " | " +
         md(a.force_p99, "%.2f") + " / " + md(a.force_max, "%.2f") + " | " + (a.passed ? "passed" : "**failed**") +
         " |\n";
  }
  r += "\nThe paper's figures are over its 100 trials, all of which reached the goal.\n\n";
  r += "Acceptance (the paper's Section VI-A checks, meant for `proposed`): every trial reaches the goal, no collision, "
       "minimum obstacle distance (robot centre to the nearest obstacle edge) at least the Proposition 3 bound "
       "lambda_a - ln((v_u + k)/k), maximum final goal distance at most pilot.stop_distance. \\|f\\| is the force "
       "in command space over every force-loop step (percentiles within ±3 %, log-binned).\n\n";
  for (const auto& l : loaded) {
    std::string failed;
    for (const auto& c : l.agg.checks)
      if (!c.passed) failed += (failed.empty() ? "" : "; ") + c.detail;
    if (!failed.empty()) r += "- " + l.label + ": " + failed + "\n";
  }

  std::map<std::string, std::vector<const Loaded*>> by_plant;
  for (const auto& l : loaded)
    by_plant[l.batch.meta.plant + (l.batch.meta.op == "pilot" ? "" : " " + l.batch.meta.op)].push_back(&l);

  r += "\n## Minimum obstacle distance\n\n";
  r += "One count per trial (bins of 1 cm, the same distance axis in every plot, larger distances in the last "
       "bin). Red line: the Proposition 3 bound; grey dashed: "
       "the robot radius R (contact); green dashed: the paper's minimum, 0.19 m. Red bars: trials that did not reach "
       "the goal.\n\n";
  for (const auto& [plant, group] : by_plant) {
    r += "### " + plant + "\n\n|";
    for (const auto* l : group) r += " " + l->batch.meta.condition + " |";
    r += "\n|";
    for (std::size_t i = 0; i < group.size(); ++i) r += "---|";
    r += "\n|";
    for (const auto* l : group) {
      const std::string png = "hist-" + slug(l->label) + ".png";
      drawHistogram(*l, x_max, fs::path(out) / png);
      r += " ![" + l->label + "](" + png + ") |";
    }
    r += "\n\n";
  }

  r += "## Trajectories\n\n";
  r += "Top-down, y up. Grey discs: obstacles; light grey: the f_c activation band lambda_a around them; green: "
       "start and heading; red cross and circle: goal and the pilot's stop distance; blue: the robot's path; a red "
       "ring marks where a failed trial ended. Tiles: failures first, then the closest passes.\n\n";
  for (const auto& [plant, group] : by_plant) {
    if (group.size() > 1) {
      const std::string png = "compare-" + slug(plant) + ".png";
      const auto seeds = drawComparison(group, fs::path(out) / png);
      if (!seeds.empty()) {
        r += "### " + plant + ": the same scenarios under each condition\n\nColumns:";
        for (const auto* l : group) r += " " + l->batch.meta.condition;
        r += "; seeds";
        for (const auto s : seeds) r += " " + std::to_string(s);
        r += ".\n\n![" + plant + "](" + png + ")\n\n";
      }
    }
    for (const auto* l : group) {
      const std::string png = "montage-" + slug(l->label) + ".png";
      const auto picked = drawMontage(*l, fs::path(out) / png);
      r += "### " + l->label + "\n\nSeeds";
      for (const auto i : picked) r += " " + std::to_string(l->batch.trials[i].summary.seed);
      r += ".\n\n![" + l->label + "](" + png + ")\n\n";
    }
  }

  r += "## Failures\n\n";
  bool any = false;
  for (const auto& l : loaded) {
    if (l.agg.failures.empty()) continue;
    any = true;
    r += "### " + l.label + " (" + std::to_string(l.agg.failures.size()) + ")\n\n| seed | outcome | min obstacle "
         "distance (m) | final goal distance (m) | replay |\n|--:|---|--:|--:|---|\n";
    constexpr std::size_t kListed = 25;
    for (std::size_t k = 0; k < l.agg.failures.size() && k < kListed; ++k) {
      const auto& t = l.batch.trials[static_cast<std::size_t>(l.agg.failures[k])];
      r += "| " + std::to_string(t.summary.seed) + " | " + sim::toString(t.summary.outcome) + " | " +
           md(t.summary.min_obstacle_distance) + " | " + md(t.summary.final_goal_distance) + " | `" +
           sim::replayCommand(l.batch.meta, t) + "` |\n";
    }
    if (l.agg.failures.size() > kListed)
      r += "\n… and " + std::to_string(l.agg.failures.size() - kListed) + " more in `" + l.dir + "/summary.json`.\n";
    r += "\n";
  }
  if (!any) r += "None: every trial reached the goal.\n\n";

  r += "## Runs\n\n| directory | config (hash) | plant | operator | planner | condition | seeds | shard | wall | "
       "threads |\n|---|---|---|---|---|---|---|---|--:|--:|\n";
  for (const auto& l : loaded) {
    const auto& m = l.batch.meta;
    const sim::TrialRange tr = sim::shardTrials(m.trials, m.shard);
    r += "| " + l.dir + " | " + m.config_path + " (" + m.config_hash + ") | " + m.plant + " | " + m.op + " | " +
         m.planner + " | " + m.condition + " | " + std::to_string(sim::trialSeed(m.seed, tr.begin)) + ".." +
         std::to_string(sim::trialSeed(m.seed, tr.end - 1)) + " | " +
         (m.merged_from.empty() ? m.shard.str() : "merged from " + std::to_string(m.merged_from.size())) + " | " +
         (l.batch.elapsed_s >= 0 ? fmt("%.1f s", l.batch.elapsed_s) : "–") + " | " +
         (m.jobs > 0 ? std::to_string(m.jobs) : "–") + " |\n";
  }
  sim::writeFileAtomic(fs::path(out) / "report.md", r);
}

int runReport(const std::vector<std::string>& dirs, std::string out) {
  std::vector<Loaded> loaded;
  std::string sweeps;
  try {
    if (out.empty()) {
      if (dirs.size() > 1) throw sim::BatchError("several batch directories: say where the report goes with --out DIR");
      out = dirs.front();
    }
    // A sweep folder stands for its cells' batches, each labelled with its axes' values.
    std::vector<std::pair<std::string, std::string>> batches;  // directory, cell label
    for (const auto& d : dirs) {
      if (!sim::isSweepDir(d)) {
        batches.emplace_back(d, "");
        continue;
      }
      const sim::SweepManifest m = sim::readSweepManifest(d);
      sweeps += "## Sweep " + d + "\n\n```\n" + m.command + "\n```\n\nCells: the rows below whose plant column starts "
                "with the values of ";
      for (std::size_t i = 0; i < m.axes.size(); ++i) sweeps += (i > 0 ? ", " : "") + m.axes[i].name;
      sweeps += " (sweep.csv and sweep.md in " + d + " tabulate them).\n\n";
      for (const auto& c : m.cells) {
        std::string label;
        for (const auto& v : c.labels) label += (label.empty() ? "" : " ") + v;
        batches.emplace_back((fs::path(d) / c.dir).string(), label);
      }
    }
    for (const auto& [d, cell] : batches) {
      Loaded l;
      l.dir = d;
      l.cell = cell;
      l.batch = sim::readBatch(d);
      l.agg = sim::aggregate(l.batch);
      const auto& m = l.batch.meta;
      l.label = (cell.empty() ? "" : cell + " ") + m.plant + " " + m.condition;
      if (m.op != "pilot") l.label += " " + m.op;
      if (m.planner != "nh-rrt") l.label += " " + m.planner;
      loaded.push_back(std::move(l));
    }
    sim::prepareOutputDir(out);
    writeReport(loaded, dirs, out, sweeps);
  } catch (const sim::BatchError& e) {
    std::fprintf(stderr, "conav report: %s\n", e.what());
    return kExitBadInput;
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "conav report: %s\n", e.what());
    return kExitBadInput;
  }
  std::printf("conav report: wrote %s/report.md and its plots from %zu batch director%s\n", out.c_str(),
              loaded.size(), loaded.size() == 1 ? "y" : "ies");
  return 0;
}

}  // namespace

void addReportCommand(CLI::App& app, Registry& registry) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "report",
      "Write report.md and PNG plots (outcome table, minimum-distance histograms, trajectory montages) from "
      "`conav batch` outputs or `conav sweep` folders (every cell); give several to put conditions and plants side by "
      "side.\n"
      "Example: conav report out/kin-proposed out/kin-collision-only out/kin-none --out out/report");
  sub->add_option("dirs", *dirs, "batch output directories, or sweep folders")->required();
  sub->add_option("--out", *out, "report directory (default: the batch directory, when there is one)");
  registry.add(sub, [dirs, out]() { return runReport(*dirs, *out); });
}

}  // namespace conav::app
