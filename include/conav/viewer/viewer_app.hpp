// conav-view: a GLFW window on a live episode (viewer::Session). The window
// renders at the display's rate (vsync; capped at --fps-cap where swaps do not
// block, as under Xvfb), draws the MuJoCo scene with the renderer's overlays
// (render::Overlays: path, goals, forces, detection radius, trajectory, HUD,
// |f| plot) plus the stylus widget and the key help, and turns keys, mouse and
// gamepad into session requests and the live operator's intent. Input-script
// events (viewer::ScriptEvent) enter through the same handlers as the GLFW
// callbacks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "conav/core/guidance.hpp"
#include "conav/io/episode_spec.hpp"

namespace conav::viewer {

/// Exit codes of conav-view.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;     ///< a failure while running (model, OpenGL, output)
inline constexpr int kExitBadInput = 2;    ///< config, scenario, options, input script
inline constexpr int kExitNoDisplay = 3;   ///< no X display / no window could be opened

struct ViewerOptions {
  std::string config, scenario;
  std::vector<std::string> sets;  ///< --set KEY=VALUE, applied to the config in order
  std::int64_t seed = -1;
  io::PlantKind plant = io::PlantKind::Kinematic;
  io::PlannerKind planner = io::PlannerKind::NhRrt;
  core::GuidanceMode condition = core::GuidanceMode::Proposed;
  std::string input = "mouse", schedule = "realtime";
  double speed = 1.0;
  double timeout = 0.0;          ///< episode time limit (sim s); 0: none
  std::string record;            ///< record the first episode into this folder
  std::string record_dir = "recordings";  ///< where R puts recordings
  std::string screenshot;        ///< PNG of the last frame, written at exit
  std::string input_script;
  std::string camera = "top";    ///< top | chase | stylus | free
  std::string overlays = "all";  ///< render::parseOverlayToggles spec, plus `stylus`, `help`
  double exit_after = -1.0;      ///< exit after this much session sim time, or once the episode ended and the
                                 ///< input script has no events left (< 0: never)
  bool exit_on_end = false;      ///< exit when the first episode ends
  bool bench = false;            ///< print sim rate, force-loop rate and frame rate at exit
  bool paused = false;
  int width = 1024, height = 768;
  double fps_cap = 60.0;
  double mouse_travel_px = 150.0;  ///< drag distance for full stylus travel
  int rt_priority = 0;             ///< SCHED_FIFO priority of the force loop (0: none)
};

/// Runs the viewer; returns the exit code. Messages go to conav::log (standard error by default), the bench
/// line to stdout.
int runViewer(const ViewerOptions& options);

}  // namespace conav::viewer
