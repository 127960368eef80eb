// A live person at an input device, behind the Operator seam. The device
// (mouse as the stylus, keyboard, gamepad) only forms the person's intent q̇_u
// on the UI thread; the LiveOperator hands it to the force loop wait-free and
// returns command = q̇_u + f: the person follows the felt force (Assumption 3,
// eq. 9), as the virtual pilot does. Nothing here touches a window: the
// window's callbacks and the input script call the same device methods.
#pragma once

#include <string>
#include <vector>

#include "conav/core/operator.hpp"
#include "conav/core/params.hpp"
#include "conav/core/triple_buffer.hpp"

namespace conav::viewer {

/// Who steers in the viewer: a live device, or the virtual pilot of Section V.
enum class InputKind { Mouse, Keyboard, Gamepad, Pilot };
const char* toString(InputKind kind);
const std::vector<std::string>& inputNames();
/// Throws std::invalid_argument naming the value and the accepted names.
InputKind parseInputKind(const std::string& name);

/// Stylus travel ↔ command, the virtual Touch's mapping (sim::StylusOperator):
/// v = v_at_limit · x / range_x, ω = w_at_limit · y / range_y; x forward, y left.
struct StylusMapping {
  double range_x = 0.08;  ///< full forward travel (m), from models/stylus.xml
  double range_y = 0.08;  ///< full left travel (m)
  double v_at_limit = 2.0;
  double w_at_limit = 10.0;
  /// Reads the travel ranges from models/stylus.xml (through sim::StylusOperator).
  static StylusMapping fromModel(const core::Params& params);
  core::Twist commandOf(double x, double y) const;
  void travelOf(const core::Twist& command, double& x, double& y) const;
};

/// The person at the device as an Operator. reset() keeps the intent: the hand
/// stays where it is when the episode restarts.
class LiveOperator final : public core::Operator {
 public:
  LiveOperator() = default;
  void reset(const core::Pose2& /*start*/, const core::Pose2& /*goal*/) override {}
  /// Force-loop thread: user = the newest intent, command = user + f (eq. 9).
  core::OperatorOutput act(const core::OperatorInput& input) override;
  const char* name() const override { return name_; }
  /// Force-loop thread: the device's name for logs ("mouse", "keyboard", "gamepad").
  void setName(const char* name) { name_ = name; }
  /// UI thread only (one producer): the person's intent q̇_u.
  void setIntent(const core::Twist& intent);

 private:
  core::TripleBuffer<core::Twist> intent_;
  const char* name_ = "mouse";
};

/// The mouse as the stylus: pressing grabs it, dragging moves the tip (up =
/// forward = v, left = turn left = ω), releasing lets the centring springs
/// bring it back to zero. `pixels_full_travel` pixels of drag = full travel.
class MouseStylus {
 public:
  explicit MouseStylus(StylusMapping mapping, double pixels_full_travel = 150.0);
  void press(double x, double y);
  void move(double x, double y);
  void release();
  bool held() const { return held_; }
  double travelX() const { return tx_; }  ///< hand's tip travel (m), + forward
  double travelY() const { return ty_; }  ///< + left
  core::Twist intent() const { return mapping_.commandOf(tx_, ty_); }
  const StylusMapping& mapping() const { return mapping_; }

 private:
  StylusMapping mapping_;
  double px_per_travel_;
  bool held_ = false;
  double x0_ = 0.0, y0_ = 0.0, tx_ = 0.0, ty_ = 0.0;
};

/// Arrows or WASD: forward/back give ±pilot.speed, left/right ±pilot.max_turn_rate
/// (the virtual pilot's own figures, so a keyboard user drives like the pilot).
class KeyboardDrive {
 public:
  explicit KeyboardDrive(const core::PilotParams& pilot);
  /// A GLFW key code pressed (true) or released (false); returns true when it is a driving key.
  bool key(int glfw_key, bool pressed);
  void releaseAll();
  core::Twist intent() const;

 private:
  double speed_, turn_;
  bool forward_ = false, back_ = false, left_ = false, right_ = false;
};

/// A gamepad's left stick (GLFW axes: x right +, y down +): stick up = v up to
/// robot.v_max, stick left = ω up to pilot.max_turn_rate; a 0.12 dead zone.
class GamepadDrive {
 public:
  explicit GamepadDrive(const core::Params& params);
  core::Twist intentOf(float axis_x, float axis_y) const;

 private:
  double v_, w_;
};

}  // namespace conav::viewer
