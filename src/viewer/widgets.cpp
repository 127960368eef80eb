#include "widgets.hpp"

#include <algorithm>
#include <cmath>

namespace conav::viewer {

namespace {

// mjr_overlay draws at most 500 characters per column: keep the actions short.
const KeyHelp kKeys[] = {
    {"W/Up  S/Down", "forward / back (keyboard)"},
    {"A/Left  D/Right", "turn left / right (keyboard)"},
    {"left drag", "stylus (mouse): up = v, left = w"},
    {"right/middle drag, scroll", "orbit/pan, zoom (free camera)"},
    {"Space", "pause / resume"},
    {".", "single step: one 1 ms tick"},
    {"Backspace", "reset the episode"},
    {"]  [", "next / previous scenario or seed"},
    {"G", "guidance: proposed, collision-only, off"},
    {"I", "input: mouse, keyboard, gamepad, pilot"},
    {"C", "camera: top, chase, stylus, free"},
    {"+  -", "speed x2 / x0.5"},
    {"R", "record (restarts the episode) / stop"},
    {"1 2 3 4 5", "path, goals, forces, radius, trajectory"},
    {"6 7 8 9 0", "markers, HUD, |f| plot, stylus, status"},
    {"H, F1", "this help"},
    {"F12", "screenshot (PNG)"},
    {"Esc", "quit"},
};

void box(int x, int y, int w, int h, float r, float g, float b, float a) {
  if (w > 0 && h > 0) mjr_rectangle(mjrRect{x, y, w, h}, r, g, b, a);
}

}  // namespace

const KeyHelp* keyHelp(int& count) {
  count = static_cast<int>(sizeof kKeys / sizeof kKeys[0]);
  return kKeys;
}

void drawStylusWidget(mjrRect r, const StylusMapping& m, double hx, double hy, double sx, double sy,
                      const mjrContext* con) {
  box(r.left, r.bottom, r.width, r.height, 0.1f, 0.1f, 0.12f, 0.75f);
  const int pad = 10;
  const int side = std::min(r.width, r.height - con->charHeight - 4) - 2 * pad;
  if (side < 20) return;
  const int x0 = r.left + (r.width - side) / 2, y0 = r.bottom + pad;
  // Travel square and crosshair.
  box(x0, y0, side, 1, 0.6f, 0.6f, 0.65f, 1.0f);
  box(x0, y0 + side - 1, side, 1, 0.6f, 0.6f, 0.65f, 1.0f);
  box(x0, y0, 1, side, 0.6f, 0.6f, 0.65f, 1.0f);
  box(x0 + side - 1, y0, 1, side, 0.6f, 0.6f, 0.65f, 1.0f);
  box(x0 + side / 2, y0, 1, side, 0.35f, 0.35f, 0.4f, 1.0f);
  box(x0, y0 + side / 2, side, 1, 0.35f, 0.35f, 0.4f, 1.0f);
  // Travel → pixels: forward (x) is up, left (y) is left.
  auto px = [&](double travel_x, double travel_y, int& u, int& v) {
    const double fx = std::clamp(travel_x / m.range_x, -1.0, 1.0), fy = std::clamp(travel_y / m.range_y, -1.0, 1.0);
    u = x0 + static_cast<int>(std::lround((0.5 - 0.5 * fy) * (side - 1)));
    v = y0 + static_cast<int>(std::lround((0.5 + 0.5 * fx) * (side - 1)));
  };
  int hu = 0, hv = 0, su = 0, sv = 0;
  px(hx, hy, hu, hv);
  px(sx, sy, su, sv);
  // The push: dots from the hand to the tip.
  const int steps = std::max(std::abs(su - hu), std::abs(sv - hv)) / 3;
  for (int i = 1; i < steps; ++i) {
    const double a = static_cast<double>(i) / steps;
    box(hu + static_cast<int>(std::lround(a * (su - hu))) - 1, hv + static_cast<int>(std::lround(a * (sv - hv))) - 1,
        2, 2, 0.95f, 0.55f, 0.1f, 1.0f);
  }
  box(hu - 4, hv - 4, 9, 9, 0.95f, 0.95f, 0.95f, 1.0f);
  box(su - 3, sv - 3, 7, 7, 0.95f, 0.8f, 0.1f, 1.0f);
  mjr_label(mjrRect{r.left, r.bottom + r.height - con->charHeight - 2, r.width, con->charHeight + 2}, mjFONT_NORMAL,
            "stylus: hand / tip", 0.1f, 0.1f, 0.12f, 0.0f, 0.9f, 0.9f, 0.9f, con);
}

void drawStatus(mjrRect vp, const std::string& labels, const std::string& values, const mjrContext* con) {
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, vp, labels.c_str(), values.c_str(), con);
}

void drawHelp(mjrRect vp, const mjrContext* con) {
  int n = 0;
  const KeyHelp* k = keyHelp(n);
  std::string keys, actions;
  for (int i = 0; i < n; ++i) {
    keys += std::string(i ? "\n" : "") + k[i].keys;
    actions += std::string(i ? "\n" : "") + k[i].action;
  }
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, keys.c_str(), actions.c_str(), con);
}

}  // namespace conav::viewer
