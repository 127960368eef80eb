// conav-view: drive the Jetbot live, with haptic guidance, in a window.
//   conav-view --config configs/paper.yaml --scenario configs/scenarios/showcase_gap.yaml
//   conav-view --config configs/paper.yaml --seed 7 --plant mujoco --input keyboard
// Exit codes: 0 done, 1 failure while running, 2 bad input, 3 no display.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "choice_option.hpp"
#include "conav/version.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/viewer/live_input.hpp"
#include "conav/viewer/viewer_app.hpp"

int main(int argc, char** argv) {
  using conav::viewer::ViewerOptions;
  ViewerOptions o;
  CLI::App app{
      "conav-view: drive the Jetbot live with haptic guidance (after \"Reactive and Safe Co-Navigation with Haptic "
      "Guidance\", IROS 2023). Physics and the force loop run at sim.dt paced to the wall clock, the NH-RRT* in its "
      "own thread, the window at the display's rate. Press H in the window for the keys.\n"
      "Example: conav-view --config configs/paper.yaml --scenario configs/scenarios/showcase_gap.yaml --input mouse"};
  app.set_version_flag("--version", "conav-view " CONAV_VERSION);
  app.add_option("--config", o.config, "parameter file (YAML), e.g. configs/paper.yaml")->required();
  app.add_option("--set", o.sets,
                 "KEY=VALUE: override one parameter of --config (repeatable, applied in order, validated like the "
                 "file), e.g. --set guidance.k=4 --set latency.force_rate=350")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--scenario", o.scenario, "scenario file (YAML); ] and [ step through the other files of its folder");
  app.add_option("--seed", o.seed,
                 "seeds the planner; without --scenario also draws a random scenario by the paper's protocol "
                 "(] and [ step through the seeds)")
      ->check(CLI::NonNegativeNumber);
  conav::app::addChoiceOption(&app, "--plant", o.plant, conav::io::parsePlant, conav::io::plantNames(),
                              "what is driven: kinematic (eq. 8) or mujoco (Jetbot physics)");
  app.add_option("--input", o.input,
                 "who steers: mouse (drag = the stylus), keyboard (arrows/WASD), gamepad (left stick; falls back to "
                 "the keyboard when none is connected), pilot (the virtual pilot of Section V)")
      ->check(CLI::IsMember(conav::viewer::inputNames()))
      ->capture_default_str();
  conav::app::addChoiceOption(&app, "--condition", o.condition, conav::io::parseCondition,
                              conav::io::conditionNames(),
                              "feedback at start: proposed (f_c + f_o), collision-only, none (G cycles)");
  conav::app::addChoiceOption(&app, "--planner", o.planner, conav::io::parsePlanner, conav::io::plannerNames(),
                              "local planner: nh-rrt, rs-rrt, direct");
  app.add_option("--schedule", o.schedule,
                 "planner schedule: realtime (own thread, planner.time_budget of wall time per plan) or "
                 "deterministic (conav run's: planner.iterations every sim.replan_period inside the force loop, "
                 "unless Algorithm 2 would discard the path, so a pilot recording equals conav run's log)")
      ->check(CLI::IsMember({"realtime", "deterministic"}))
      ->capture_default_str();
  app.add_option("--speed", o.speed, "sim seconds per wall second (+/- change it), in (0, 16]")->capture_default_str();
  app.add_option("--timeout", o.timeout, "episode time limit in sim seconds (0: none)")->check(CLI::NonNegativeNumber);
  app.add_option("--record", o.record, "record the first episode into DIR (the files of `conav run`: log.csv, plans.csv, paths.csv, config.yaml, scenario.yaml, summary.json)");
  app.add_option("--record-dir", o.record_dir, "where the R key puts recordings")->capture_default_str();
  app.add_option("--camera", o.camera, "top, chase, stylus or free (C cycles)")
      ->check(CLI::IsMember({"top", "chase", "stylus", "free"}))
      ->capture_default_str();
  app.add_option("--overlays", o.overlays,
                 "all, none, or a comma list applied in order (NAME on, -NAME off) of: path, goals, "
                 "detection_radius, forces, trajectory, markers, hud, force_plot, force_marks, stylus, status, help")
      ->capture_default_str();
  app.add_option("--width", o.width, "window width (pixels)")->capture_default_str();
  app.add_option("--height", o.height, "window height (pixels)")->capture_default_str();
  app.add_option("--fps-cap", o.fps_cap, "frame-rate cap where swaps do not wait for vsync (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--mouse-travel", o.mouse_travel_px, "pixels of mouse drag for full stylus travel")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--paused", o.paused, "start paused (Space resumes)");
  app.add_option("--rt-priority", o.rt_priority,
                 "run the force loop as SCHED_FIFO with this priority (1-99; needs CAP_SYS_NICE or an rtprio "
                 "limit; 0: leave the scheduler alone)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  // Testing and measuring.
  app.add_option("--screenshot", o.screenshot, "write the last frame to FILE.png at exit");
  app.add_option("--exit-after", o.exit_after,
                 "exit after SECONDS of sim time (or when the episode ends and the input script has nothing left)")->check(CLI::NonNegativeNumber);
  app.add_flag("--exit-on-end", o.exit_on_end, "exit when the first episode ends (goal, collision, timeout)");
  app.add_option("--input-script", o.input_script,
                 "timed key/mouse events fed to the window's handlers (see include/conav/viewer/input_script.hpp)");
  app.add_flag("--bench", o.bench, "print the achieved sim rate, force-loop rate and frame rate at exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : conav::viewer::kExitBadInput;
  }
  return conav::viewer::runViewer(o);
}
