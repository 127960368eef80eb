#include "conav/render/overlays.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace conav::render {

namespace {

// Heights above the floor (z = 0): lines just above it, arrows above the
// Jetbot (0.09 m tall) so that the top and chase views both see them.
constexpr double kLineZ = 0.006;
constexpr double kMarkerZ = 0.004;
constexpr double kArrowZ = 0.13;
constexpr int kMaxPathSegments = 160;
constexpr int kMaxTrajectorySegments = 480;
constexpr int kRingSegments = 40;  // sagitta of a 1.5 m ring: 4.6 mm, under half a pixel at 480 lines
constexpr int kMaxMarks = 120;
constexpr double kArrowConnectorFactor = 2.0;

struct GeomSink {
  mjvScene* scene;
  mjvGeom* next() const {
    if (scene->ngeom >= scene->maxgeom) return nullptr;
    mjvGeom* g = scene->geoms + scene->ngeom;
    ++scene->ngeom;
    return g;
  }
};

void decor(mjvGeom* g, int type, const mjtNum size[3], const mjtNum pos[3], const mjtNum mat[9],
           const std::array<float, 4>& rgba) {
  mjv_initGeom(g, type, size, pos, mat, rgba.data());
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
  g->emission = 0.35f;  // flat, saturated colours that read well on the grey floor
  g->specular = 0.0f;
  g->shininess = 0.0f;
  g->reflectance = 0.0f;
}

void line(const GeomSink& sink, const core::Vec2& a, const core::Vec2& b, double z, double width_px,
          const std::array<float, 4>& rgba) {
  if ((b - a).norm() < 1e-6) return;
  mjvGeom* g = sink.next();
  if (g == nullptr) return;
  decor(g, mjGEOM_LINE, nullptr, nullptr, nullptr, rgba);
  mjv_makeConnector(g, mjGEOM_LINE, width_px, a.x(), a.y(), z, b.x(), b.y(), z);
}

void arrow(const GeomSink& sink, const core::Vec2& from, const core::Vec2& vec, double z, double width,
           const std::array<float, 4>& rgba) {
  if (vec.norm() < 0.01) return;  // shorter than 1 cm: nothing to show
  mjvGeom* g = sink.next();
  if (g == nullptr) return;
  decor(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
  // MuJoCo 2.2.2 draws an arrow half as long as its size[2] (= the connector's
  // length; measured: a 4 m connector shows 2 m beside a 4 m line), so the
  // connector runs to twice the vector for the arrow to end at from + vec.
  const core::Vec2 to = from + kArrowConnectorFactor * vec;
  mjv_makeConnector(g, mjGEOM_ARROW, width, from.x(), from.y(), z, to.x(), to.y(), z);
}

void ring(const GeomSink& sink, const core::Vec2& c, double r, double z, double width_px,
          const std::array<float, 4>& rgba) {
  if (!(r > 0.0) || !std::isfinite(r)) return;
  for (int i = 0; i < kRingSegments; ++i) {
    const double a0 = 2.0 * core::kPi * i / kRingSegments, a1 = 2.0 * core::kPi * (i + 1) / kRingSegments;
    line(sink, c + r * core::Vec2(std::cos(a0), std::sin(a0)), c + r * core::Vec2(std::cos(a1), std::sin(a1)), z,
         width_px, rgba);
  }
}

void disc(const GeomSink& sink, const core::Vec2& c, double r, double z, const std::array<float, 4>& rgba) {
  mjvGeom* g = sink.next();
  if (g == nullptr) return;
  const mjtNum size[3] = {r, r, 0.003};
  const mjtNum pos[3] = {c.x(), c.y(), z};
  const mjtNum mat[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  decor(g, mjGEOM_CYLINDER, size, pos, mat, rgba);
}

void sphere(const GeomSink& sink, const core::Vec2& c, double r, double z, const std::array<float, 4>& rgba) {
  mjvGeom* g = sink.next();
  if (g == nullptr) return;
  const mjtNum size[3] = {r, r, r};
  const mjtNum pos[3] = {c.x(), c.y(), z};
  const mjtNum mat[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  decor(g, mjGEOM_SPHERE, size, pos, mat, rgba);
}

void cross(const GeomSink& sink, const core::Vec2& c, double half, double z, const std::array<float, 4>& rgba) {
  for (double a : {0.25 * core::kPi, -0.25 * core::kPi}) {
    mjvGeom* g = sink.next();
    if (g == nullptr) return;
    const double ca = std::cos(a), sa = std::sin(a);
    const mjtNum size[3] = {half, 0.16 * half, 0.004};
    const mjtNum pos[3] = {c.x(), c.y(), z};
    const mjtNum mat[9] = {ca, -sa, 0, sa, ca, 0, 0, 0, 1};
    decor(g, mjGEOM_BOX, size, pos, mat, rgba);
  }
}

// Ramer–Douglas–Peucker: keeps the points a polyline needs to stay within
// `tolerance` of the original (llvmpipe pays ~6 µs per line geom, so a smooth
// 3000-point trajectory drawn as 60 segments saves milliseconds per frame).
template <class PointAt>
void simplify(PointAt at, std::size_t first, std::size_t last, double tolerance, std::vector<char>& keep) {
  // Iterative, with an explicit stack: trajectories can hold thousands of points.
  std::vector<std::pair<std::size_t, std::size_t>> stack{{first, last}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const core::Vec2 pa = at(a), pb = at(b), ab = pb - pa;
    const double len = ab.norm();
    double worst = -1.0;
    std::size_t index = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const core::Vec2 ap = at(i) - pa;
      const double d = len > 1e-12 ? std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / len : ap.norm();
      if (d > worst) {
        worst = d;
        index = i;
      }
    }
    if (worst > tolerance) {
      keep[index] = 1;
      stack.push_back({a, index});
      stack.push_back({index, b});
    }
  }
}

// Draws the polyline simplified to within 3 mm, then (if still too long)
// through every stride-th kept point; the ends are always kept.
template <class PointAt>
void polyline(const GeomSink& sink, std::size_t n, int max_segments, PointAt at, double z, double width_px,
              const std::array<float, 4>& rgba) {
  if (n < 2) return;
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  simplify(at, 0, n - 1, 0.003, keep);
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i] != 0) idx.push_back(i);
  const std::size_t segments = idx.size() - 1;
  const std::size_t stride = std::max<std::size_t>(1, (segments + max_segments - 1) / static_cast<std::size_t>(max_segments));
  std::size_t prev = 0;
  for (std::size_t k = stride; prev < segments; k += stride) {
    const std::size_t j = std::min(k, segments);
    line(sink, at(idx[prev]), at(idx[j]), z, width_px, rgba);
    prev = j;
  }
}

void formatDistance(char* buf, std::size_t size, double v) {
  if (std::isfinite(v)) std::snprintf(buf, size, "%.3f m", v);
  else std::snprintf(buf, size, "-");
}

}  // namespace

const std::vector<std::string>& overlayNames() {
  static const std::vector<std::string> n{"path", "goals", "detection_radius", "forces", "trajectory",
                                          "markers", "hud", "force_plot", "force_marks"};
  return n;
}

OverlayToggles parseOverlayToggles(const std::string& spec) {
  OverlayToggles t;
  bool* flags[] = {&t.path, &t.goals, &t.detection_radius, &t.forces, &t.trajectory,
                   &t.markers, &t.hud, &t.force_plot, &t.force_marks};
  const auto& names = overlayNames();
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = spec.find(',', start);
    std::string item = spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    start = comma == std::string::npos ? spec.size() + 1 : comma + 1;
    if (item.empty()) continue;
    if (item == "all") {
      for (std::size_t i = 0; i + 1 < names.size(); ++i) *flags[i] = true;
      continue;
    }
    if (item == "none") {
      for (bool* f : flags) *f = false;
      continue;
    }
    const bool on = item[0] != '-';
    if (!on) item.erase(0, 1);
    const auto it = std::find(names.begin(), names.end(), item);
    if (it == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("unknown overlay '" + item + "' in '" + spec + "' (use all, none, or NAME / -NAME of: " +
                                  list + ")");
    }
    *flags[it - names.begin()] = on;
  }
  return t;
}

Overlays::Overlays(OverlayStyle style) : style_(style), figure_(std::make_unique<mjvFigure>()) {
  mjv_defaultFigure(figure_.get());
}

Overlays::~Overlays() = default;

int Overlays::maxGeoms() {
  // Path, trajectory, three rings (detection, goal stop circle, spare), marks, and the few single geoms.
  return kMaxPathSegments + kMaxTrajectorySegments + 3 * kRingSegments + kMaxMarks + 32;
}

void Overlays::addGeoms(const OverlayState& s, const OverlayToggles& on, int image_height, mjvScene* scene) const {
  const GeomSink sink{scene};
  const double px = style_.line_width_px * std::max(1.0, image_height / 480.0);
  const core::Vec2 p = s.pose.position();

  if (on.markers) {
    if (s.has_arena) {
      const core::Vec2 c[4] = {{s.arena_xmin, s.arena_ymin}, {s.arena_xmax, s.arena_ymin},
                               {s.arena_xmax, s.arena_ymax}, {s.arena_xmin, s.arena_ymax}};
      for (int i = 0; i < 4; ++i) line(sink, c[i], c[(i + 1) % 4], kLineZ, px, style_.arena);
    }
    disc(sink, s.start.position(), 0.06, kMarkerZ, style_.start);
    cross(sink, s.goal.position(), 0.11, kMarkerZ, style_.goal);
    std::array<float, 4> stop = style_.goal;
    stop[3] = 0.5f;
    ring(sink, s.goal.position(), s.stop_distance, kLineZ, 0.75 * px, stop);
  }
  if (on.trajectory) {
    const auto& tr = s.trajectory;
    const std::size_t n = tr.size() + 1;  // + the current pose
    polyline(sink, n, kMaxTrajectorySegments, [&](std::size_t i) { return i < tr.size() ? tr[i] : p; }, kLineZ,
             px, style_.trajectory);
  }
  if (on.path && !s.path.empty()) {
    polyline(sink, s.path.size(), kMaxPathSegments, [&](std::size_t i) { return s.path[i].position(); },
             kLineZ + 0.001, 1.5 * px, style_.path);
  }
  if (on.detection_radius) ring(sink, p, s.detection_radius, kLineZ, 0.75 * px, style_.detection);
  if (on.goals && s.has_plan) {
    sphere(sink, s.predicted_goal.position(), 0.045, 0.05, style_.predicted_goal);
    if (s.extensions > 0)
      line(sink, s.predicted_goal.position(), s.extended_goal.position(), kLineZ + 0.002, px, style_.extended_goal);
    sphere(sink, s.extended_goal.position(), 0.035, 0.05, style_.extended_goal);
    arrow(sink, s.extended_goal.position(), 0.15 * s.extended_goal.heading(), 0.05, 0.012, style_.extended_goal);
  }
  if (on.force_marks) {
    const std::size_t n = s.force_marks.size();
    const std::size_t stride = std::max<std::size_t>(1, (n + kMaxMarks - 1) / kMaxMarks);
    for (std::size_t i = 0; i < n; i += stride)
      arrow(sink, s.force_marks[i].position, style_.force_scale * s.force_marks[i].f_world, kArrowZ,
            0.6 * style_.arrow_width, style_.f);
  }
  if (on.forces) {
    // Nested, so that none hides another when they point the same way: f the
    // widest and lowest, f_o over it, f_c the thinnest on top.
    const double w = style_.arrow_width;
    arrow(sink, p, style_.force_scale * s.f_world, kArrowZ, w, style_.f);
    arrow(sink, p, style_.force_scale * s.fo_world, kArrowZ + 0.01, 0.7 * w, style_.fo);
    arrow(sink, p, style_.force_scale * s.fc_world, kArrowZ + 0.02, 0.45 * w, style_.fc);
  }
}

double Overlays::plotTop(double max_f) {
  if (!(max_f > 1.0) || !std::isfinite(max_f)) return 1.0;
  const double e = std::pow(10.0, std::floor(std::log10(max_f)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * e >= max_f) return m * e;
  return 10.0 * e;
}

void Overlays::hudText(const OverlayState& s, std::string& labels, std::string& values) {
  char f_buf[32], lo[32], lp[32], plan[96], t[32], n[48];
  std::snprintf(t, sizeof t, "%.2f s", s.t);
  std::snprintf(f_buf, sizeof f_buf, "%.3f", s.f_norm);
  formatDistance(lo, sizeof lo, s.lambda_o);
  formatDistance(lp, sizeof lp, s.lambda_p);
  if (s.has_plan) {
    std::snprintf(plan, sizeof plan, "%s%s", core::toString(s.plan_status),
                  s.extensions > 0 ? " (goal extended)" : "");
  } else {
    std::snprintf(plan, sizeof plan, "no plan yet");
  }
  std::snprintf(n, sizeof n, "%d (%d failed)", s.plans, s.plan_failures);
  labels = "time\n|f|\nlambda_o\nlambda_p\nplanner\nplans";
  values = std::string(t) + "\n" + f_buf + "\n" + lo + "\n" + lp + "\n" + plan + "\n" + n;
}

void Overlays::drawHud(const OverlayState& s, const OverlayToggles& on, mjrRect vp, const mjrContext* con) {
  if (on.hud) {
    std::string labels, values;
    hudText(s, labels, values);
    // Shadowed text: legible on the light floor as well as on dark obstacles.
    mjr_overlay(mjFONT_SHADOW, mjGRID_TOPLEFT, vp, labels.c_str(), values.c_str(), con);
    if (!s.caption.empty()) mjr_overlay(mjFONT_SHADOW, mjGRID_TOPRIGHT, vp, s.caption.c_str(), nullptr, con);
    // Legend: one swatch per colour, bottom left.
    struct Item {
      const char* text;
      const std::array<float, 4>* rgba;
      bool shown;
    };
    const Item items[] = {{"f_c", &style_.fc, on.forces},        {"f_o", &style_.fo, on.forces},
                          {"f", &style_.f, on.forces || on.force_marks}, {"path P", &style_.path, on.path},
                          {"trajectory", &style_.trajectory, on.trajectory}, {"q_g", &style_.extended_goal, on.goals}};
    const int h = std::max(12, con->charHeight + 4);
    int x = vp.left + 4;
    for (const Item& it : items) {
      if (!it.shown) continue;
      int w = 8;
      for (const char* c = it.text; *c != '\0'; ++c) w += con->charWidth[static_cast<unsigned char>(*c)];
      const mjrRect r{x, vp.bottom + 4, w, h};
      const auto& c = *it.rgba;
      mjr_label(r, mjFONT_NORMAL, it.text, c[0], c[1], c[2], 1.0f, 1.0f, 1.0f, 1.0f, con);
      x += w + 3;
    }
  }
  if (on.force_plot && !s.plot_t.empty()) {
    mjvFigure& fig = *figure_;
    // Reset the whole figure every time: the same state always gives the same plot.
    mjv_defaultFigure(&fig);
    fig.flg_extend = 0;
    fig.flg_legend = 0;
    fig.flg_ticklabel[0] = 1;
    fig.flg_ticklabel[1] = 1;
    fig.gridsize[0] = 3;
    fig.gridsize[1] = 3;
    // Light, like the paper's Fig. 5(c): white pane, grey grid, dark text.
    const float figure[4] = {0.96f, 0.96f, 0.96f, 0.9f}, pane[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    std::copy(figure, figure + 4, fig.figurergba);
    std::copy(pane, pane + 4, fig.panergba);
    fig.gridrgb[0] = fig.gridrgb[1] = fig.gridrgb[2] = 0.65f;
    fig.textrgb[0] = fig.textrgb[1] = fig.textrgb[2] = 0.1f;
    fig.linewidth = 1.5f;
    fig.linergb[0][0] = 0.1f;
    fig.linergb[0][1] = 0.3f;
    fig.linergb[0][2] = 0.95f;
    std::snprintf(fig.title, sizeof fig.title, "|f|");
    std::snprintf(fig.xlabel, sizeof fig.xlabel, "t (s)");
    std::snprintf(fig.xformat, sizeof fig.xformat, "%%.0f");
    std::snprintf(fig.yformat, sizeof fig.yformat, "%%.1f");
    const std::size_t n = s.plot_t.size();
    const std::size_t stride = (n + mjMAXLINEPNT - 1) / mjMAXLINEPNT;
    float fmax = 0.0f;
    int k = 0;
    for (std::size_t i = 0; i < n && k < mjMAXLINEPNT; i += stride, ++k) {
      float v = 0.0f;  // the peak of each group keeps spikes visible
      for (std::size_t j = i; j < std::min(n, i + stride); ++j) v = std::max(v, s.plot_f[j]);
      fig.linedata[0][2 * k] = s.plot_t[i];
      fig.linedata[0][2 * k + 1] = v;
      fmax = std::max(fmax, v);
    }
    fig.linepnt[0] = k;
    const double tmax = 5.0 * std::max(1.0, std::ceil(s.t / 5.0));
    fig.range[0][0] = 0.0f;
    fig.range[0][1] = static_cast<float>(tmax);
    fig.range[1][0] = 0.0f;
    fig.range[1][1] = static_cast<float>(plotTop(fmax));
    const int w = std::max(120, vp.width * 3 / 8), h = std::max(90, vp.height * 3 / 10);
    const mjrRect r{vp.left + vp.width - w, vp.bottom, w, h};
    mjr_figure(r, &fig, con);
  }
}

}  // namespace conav::render
