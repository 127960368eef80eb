// The viewer's input devices in one place: the mouse as the stylus, the keyboard's driving keys and a
// gamepad's left stick, the choice between them (and the virtual pilot), and the mouse buttons the free
// camera uses. Each turns GLFW events into the person's intent for the session; nothing here draws.
#pragma once

#include <functional>
#include <string>

#include "conav/viewer/live_input.hpp"
#include "conav/viewer/session.hpp"

namespace conav::viewer {

/// The hand's and the stylus tip's travel (m), for the stylus widget and the displayed stylus.
struct StylusTravel {
  double hand_x = 0.0, hand_y = 0.0;  ///< the hand, at the intent q̇_u
  double tip_x = 0.0, tip_y = 0.0;    ///< the tip, where the device pushed it (the command q̇_u + f), clipped
};

class InputDevices {
 public:
  using Notice = std::function<void(const std::string&)>;

  /// `notice` reports what the window should show (a gamepad connected, the input switched).
  InputDevices(Session& session, const core::Params& params, double mouse_travel_px, Notice notice);

  InputKind kind() const { return kind_; }
  const StylusMapping& mapping() const { return mapping_; }

  /// At the start: --input gamepad without one falls back to the keyboard (and says so).
  void checkGamepad();
  /// A key pressed or released: true when it was a driving key of the keyboard input (then the intent changed).
  bool key(int glfw_key, bool press);
  /// A mouse button: the left one grabs the stylus (mouse input); right and middle are the camera's.
  void button(int glfw_button, bool press);
  /// The cursor moved to (x, y); `dx`, `dy` are the move in pixels. Drags the stylus with the left button.
  void cursor(double x, double y, double& dx, double& dy);
  bool rotating() const { return right_; }   ///< right button held
  bool panning() const { return middle_; }   ///< middle button held
  /// Once per frame: the gamepad's stick into the intent (gamepad input).
  void pollGamepad();
  /// A joystick connected or disconnected (GLFW_CONNECTED, GLFW_DISCONNECTED).
  void joystick(int jid, int event);
  /// The next input (I), skipping the gamepad when there is none.
  void cycle();
  StylusTravel stylusTravel(const FrameState& frame) const;

 private:
  int findGamepad();
  void setKind(InputKind k);

  Session& session_;
  Notice notice_;
  StylusMapping mapping_;
  MouseStylus mouse_;
  KeyboardDrive keys_;
  GamepadDrive pad_;
  InputKind kind_;
  int joystick_ = -1;
  double cursor_x_ = 0.0, cursor_y_ = 0.0;
  bool left_ = false, right_ = false, middle_ = false;
};

}  // namespace conav::viewer
