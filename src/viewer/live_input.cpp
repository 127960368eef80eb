#include "conav/viewer/live_input.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "conav/sim/stylus_operator.hpp"

namespace conav::viewer {

const char* toString(InputKind kind) {
  switch (kind) {
    case InputKind::Mouse: return "mouse";
    case InputKind::Keyboard: return "keyboard";
    case InputKind::Gamepad: return "gamepad";
    case InputKind::Pilot: return "pilot";
  }
  return "unknown";
}

const std::vector<std::string>& inputNames() {
  static const std::vector<std::string> n{"mouse", "keyboard", "gamepad", "pilot"};
  return n;
}

InputKind parseInputKind(const std::string& name) {
  for (InputKind k : {InputKind::Mouse, InputKind::Keyboard, InputKind::Gamepad, InputKind::Pilot})
    if (name == toString(k)) return k;
  throw std::invalid_argument("unknown input '" + name + "' (expected one of: mouse, keyboard, gamepad, pilot)");
}

StylusMapping StylusMapping::fromModel(const core::Params& params) {
  const sim::StylusOperator stylus(params.stylus, params.pilot, params.sim.dt);
  StylusMapping m;
  m.range_x = stylus.rangeX();
  m.range_y = stylus.rangeY();
  m.v_at_limit = params.stylus.v_at_limit;
  m.w_at_limit = params.stylus.w_at_limit;
  return m;
}

core::Twist StylusMapping::commandOf(double x, double y) const {
  return {v_at_limit * x / range_x, w_at_limit * y / range_y};
}

void StylusMapping::travelOf(const core::Twist& c, double& x, double& y) const {
  x = c.v / v_at_limit * range_x;
  y = c.w / w_at_limit * range_y;
}

core::OperatorOutput LiveOperator::act(const core::OperatorInput& in) {
  intent_.update();
  core::OperatorOutput out;
  out.user = intent_.front();
  const double fv = std::isfinite(in.force.v) ? in.force.v : 0.0;
  const double fw = std::isfinite(in.force.w) ? in.force.w : 0.0;
  out.command = {out.user.v + fv, out.user.w + fw};  // eq. 9: the person goes along with f
  return out;
}

void LiveOperator::setIntent(const core::Twist& intent) {
  intent_.back() = intent;
  intent_.publish();
}

MouseStylus::MouseStylus(StylusMapping mapping, double pixels_full_travel)
    : mapping_(mapping), px_per_travel_(std::max(1.0, pixels_full_travel)) {}

void MouseStylus::press(double x, double y) {
  held_ = true;
  x0_ = x;
  y0_ = y;
  tx_ = ty_ = 0.0;
}

void MouseStylus::move(double x, double y) {
  if (!held_) return;
  // Window y grows downwards: dragging up is forward; dragging left is + (turn left).
  tx_ = std::clamp((y0_ - y) / px_per_travel_, -1.0, 1.0) * mapping_.range_x;
  ty_ = std::clamp((x0_ - x) / px_per_travel_, -1.0, 1.0) * mapping_.range_y;
}

void MouseStylus::release() {
  held_ = false;
  tx_ = ty_ = 0.0;
}

KeyboardDrive::KeyboardDrive(const core::PilotParams& pilot) : speed_(pilot.speed), turn_(pilot.max_turn_rate) {}

bool KeyboardDrive::key(int k, bool pressed) {
  switch (k) {
    case GLFW_KEY_UP: case GLFW_KEY_W: forward_ = pressed; return true;
    case GLFW_KEY_DOWN: case GLFW_KEY_S: back_ = pressed; return true;
    case GLFW_KEY_LEFT: case GLFW_KEY_A: left_ = pressed; return true;
    case GLFW_KEY_RIGHT: case GLFW_KEY_D: right_ = pressed; return true;
    default: return false;
  }
}

void KeyboardDrive::releaseAll() { forward_ = back_ = left_ = right_ = false; }

core::Twist KeyboardDrive::intent() const {
  return {speed_ * ((forward_ ? 1.0 : 0.0) - (back_ ? 1.0 : 0.0)),
          turn_ * ((left_ ? 1.0 : 0.0) - (right_ ? 1.0 : 0.0))};
}

GamepadDrive::GamepadDrive(const core::Params& params) : v_(params.robot.v_max), w_(params.pilot.max_turn_rate) {}

core::Twist GamepadDrive::intentOf(float ax, float ay) const {
  auto shaped = [](double a) {
    constexpr double dead = 0.12;
    if (!std::isfinite(a) || std::abs(a) < dead) return 0.0;
    return std::copysign((std::min(std::abs(a), 1.0) - dead) / (1.0 - dead), a);
  };
  return {-v_ * shaped(ay), -w_ * shaped(ax)};
}

}  // namespace conav::viewer
