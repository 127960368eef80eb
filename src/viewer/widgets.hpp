// The viewer's own 2-D parts, drawn after render::Overlays::drawHud: the
// stylus widget (the hand's intent and where the device pushed the stylus),
// the status box, the key help. Current OpenGL context, MuJoCo's mjr_* calls.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "conav/viewer/live_input.hpp"

namespace conav::viewer {

/// One key binding, as the help overlay and docs/viewer.md list it.
struct KeyHelp {
  const char* keys;
  const char* action;
};
/// All bindings, in help order.
const KeyHelp* keyHelp(int& count);

/// A square of the stylus travel seen from above (forward up, left left): the
/// hand (white, q̇_u), the stylus tip (yellow, the command q̇_u + f) and the
/// push between them (the feedback force as the person feels it).
void drawStylusWidget(mjrRect rect, const StylusMapping& mapping, double hand_x, double hand_y, double tip_x,
                      double tip_y, const mjrContext* context);

/// Two-column text box at the top right.
void drawStatus(mjrRect viewport, const std::string& labels, const std::string& values, const mjrContext* context);

/// The key help, top left.
void drawHelp(mjrRect viewport, const mjrContext* context);

}  // namespace conav::viewer
