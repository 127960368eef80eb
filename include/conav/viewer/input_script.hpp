// Timed input events for tests and demos (`conav-view --input-script FILE`).
// The window feeds them to the same handlers its GLFW callbacks call, so a
// script drives exactly what a person would. One event per line:
//
//     # comment
//     TIME EVENT [ARGS]
//
// TIME: `1.5` = 1.5 s of session sim time (all episodes, pauses excluded),
// `f30` = the 30th rendered frame, `w2.0` = 2 s of wall time after start.
// Events fire in file order, each once its time has come.
// EVENT: `key NAME` (press and release), `key_down NAME`, `key_up NAME`,
// `mouse_down [left|right|middle] X Y`, `mouse_move X Y`, `mouse_up [button]`,
// `scroll DY`, `close` (as the window manager's close button).
// NAME: a letter or digit, UP DOWN LEFT RIGHT SPACE ESCAPE ENTER BACKSPACE TAB
// PERIOD COMMA MINUS EQUAL LEFT_BRACKET RIGHT_BRACKET F1..F12 LEFT_SHIFT.
// X, Y: window pixels from the top-left corner.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace conav::viewer {

class ScriptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ScriptEvent {
  enum class Clock { Sim, Frame, Wall };
  enum class Type { Key, KeyDown, KeyUp, MouseDown, MouseUp, MouseMove, Scroll, Close };
  Clock clock = Clock::Sim;
  double at = 0.0;   ///< seconds (Sim, Wall) or frame number (Frame)
  Type type = Type::Key;
  int key = -1;      ///< GLFW key code
  int button = 0;    ///< GLFW mouse button
  double x = 0.0, y = 0.0;
  int line = 0;
};

/// GLFW key code of a NAME above, −1 if unknown.
int keyFromName(const std::string& name);

/// Throws ScriptError naming `source`, the line and what is wrong.
std::vector<ScriptEvent> parseInputScript(const std::string& text, const std::string& source = "<script>");
std::vector<ScriptEvent> loadInputScript(const std::string& path);

}  // namespace conav::viewer
