#include "input_devices.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>

#include "conav/core/log.hpp"

namespace conav::viewer {

InputDevices::InputDevices(Session& session, const core::Params& params, double mouse_travel_px, Notice notice)
    : session_(session),
      notice_(std::move(notice)),
      mapping_(StylusMapping::fromModel(params)),
      mouse_(mapping_, mouse_travel_px),
      keys_(params.pilot),
      pad_(params),
      kind_(session.config().input) {}

void InputDevices::checkGamepad() {
  if (kind_ != InputKind::Gamepad || findGamepad() >= 0) return;
  log::warning("conav-view",
               "--input gamepad: no gamepad or joystick found (GLFW sees none); falling back to the keyboard "
               "(arrows/WASD). Connect one and press I to switch.");
  kind_ = InputKind::Keyboard;
  notice_("no gamepad: keyboard input (arrows/WASD)");
}

bool InputDevices::key(int glfw_key, bool press) {
  if (kind_ != InputKind::Keyboard || !keys_.key(glfw_key, press)) return false;
  session_.setIntent(keys_.intent());
  return true;
}

void InputDevices::button(int glfw_button, bool press) {
  if (glfw_button == GLFW_MOUSE_BUTTON_LEFT) {
    left_ = press;
    if (kind_ == InputKind::Mouse) {
      if (press) mouse_.press(cursor_x_, cursor_y_);
      else mouse_.release();
      session_.setIntent(mouse_.intent());
    }
  } else if (glfw_button == GLFW_MOUSE_BUTTON_RIGHT) {
    right_ = press;
  } else if (glfw_button == GLFW_MOUSE_BUTTON_MIDDLE) {
    middle_ = press;
  }
}

void InputDevices::cursor(double x, double y, double& dx, double& dy) {
  dx = x - cursor_x_;
  dy = y - cursor_y_;
  cursor_x_ = x;
  cursor_y_ = y;
  if (left_ && kind_ == InputKind::Mouse) {
    mouse_.move(x, y);
    session_.setIntent(mouse_.intent());
  }
}

void InputDevices::pollGamepad() {
  if (kind_ != InputKind::Gamepad || joystick_ < 0) return;
  float ax = 0.0f, ay = 0.0f;
  GLFWgamepadstate state;
  if (glfwJoystickIsGamepad(joystick_) == GLFW_TRUE && glfwGetGamepadState(joystick_, &state) == GLFW_TRUE) {
    ax = state.axes[GLFW_GAMEPAD_AXIS_LEFT_X];
    ay = state.axes[GLFW_GAMEPAD_AXIS_LEFT_Y];
  } else {
    int n = 0;
    const float* axes = glfwGetJoystickAxes(joystick_, &n);
    if (axes != nullptr && n >= 2) {
      ax = axes[0];
      ay = axes[1];
    }
  }
  session_.setIntent(pad_.intentOf(ax, ay));
}

void InputDevices::joystick(int jid, int event) {
  if (event == GLFW_CONNECTED) {
    notice_(std::string("gamepad connected: ") + (glfwGetJoystickName(jid) ? glfwGetJoystickName(jid) : "?"));
  } else if (event == GLFW_DISCONNECTED && jid == joystick_) {
    joystick_ = -1;
    if (kind_ == InputKind::Gamepad) {
      notice_("gamepad disconnected: keyboard input (arrows/WASD)");
      setKind(InputKind::Keyboard);
    }
  }
}

void InputDevices::cycle() {
  InputKind k = static_cast<InputKind>((static_cast<int>(kind_) + 1) % 4);
  if (k == InputKind::Gamepad && findGamepad() < 0) {
    notice_("no gamepad found: skipping gamepad input");
    k = InputKind::Pilot;
  }
  setKind(k);
  notice_(std::string("input: ") + toString(k));
}

StylusTravel InputDevices::stylusTravel(const FrameState& frame) const {
  StylusTravel t;
  if (kind_ == InputKind::Mouse) {
    t.hand_x = mouse_.travelX();
    t.hand_y = mouse_.travelY();
  } else {
    mapping_.travelOf(frame.user, t.hand_x, t.hand_y);
  }
  mapping_.travelOf(frame.command, t.tip_x, t.tip_y);
  t.tip_x = std::clamp(t.tip_x, -mapping_.range_x, mapping_.range_x);
  t.tip_y = std::clamp(t.tip_y, -mapping_.range_y, mapping_.range_y);
  return t;
}

int InputDevices::findGamepad() {
  for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid)
    if (glfwJoystickPresent(jid) == GLFW_TRUE) return joystick_ = jid;
  return joystick_ = -1;
}

void InputDevices::setKind(InputKind k) {
  keys_.releaseAll();
  mouse_.release();
  session_.setIntent({});
  kind_ = k;
  session_.setInput(k);
}

}  // namespace conav::viewer
