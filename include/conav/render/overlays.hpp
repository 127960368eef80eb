// What conav draws on top of the MuJoCo scene: the guidance's current RRT*
// path P, the predicted and extended goal q_g (eq. 4, Algorithm 1), the
// detection radius d, the force arrows f_c, f_o and f (eqs. 2, 6, 7), the
// trajectory so far, start and goal markers (the paper's Fig. 5(a): blue dot
// to red cross), a HUD and a live |f| plot (Fig. 5(c)).
//
// Independent of how the OpenGL context was made: the off-screen renderer
// (OSMesa, conav_render) and the GLFW viewer both call these after
// mjv_updateScene (geoms) and after mjr_render (HUD, plot). Library target
// conav_render_overlays: MuJoCo and conav::sim only, no OSMesa, no GLFW.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "conav/core/forces.hpp"
#include "conav/core/geometry.hpp"
#include "conav/core/local_planner.hpp"

namespace conav::render {

/// Which overlays are drawn; each is switchable (`--overlays`).
struct OverlayToggles {
  bool path = true;              ///< the guidance's current path P (green, Fig. 3)
  bool goals = true;             ///< predicted q_g (eq. 4, hollow) and extended q_g (Alg. 1, solid, with heading)
  bool detection_radius = true;  ///< ring of radius d around the robot: obstacles inside are active
  bool forces = true;            ///< arrows f_c (blue), f_o (red), f (black) at the robot
  bool trajectory = true;        ///< the robot's path so far (blue, Fig. 5)
  bool markers = true;           ///< start (blue dot), goal (red cross, the pilot's stop circle), arena edge
  bool hud = true;               ///< time, |f|, λ_o, λ_p, planner status, legend
  bool force_plot = true;        ///< |f| over time, bottom right (Fig. 5(c))
  bool force_marks = false;      ///< f arrows at intervals along the trajectory (summary still)
};

/// The overlay names, in the order of OverlayToggles.
const std::vector<std::string>& overlayNames();

/// Parses "all", "none", or a comma list applied in order to the defaults:
/// "NAME" turns one on, "-NAME" off ("none,path,forces"; "-hud,-force_plot").
/// Throws std::invalid_argument naming the bad name and the accepted ones.
OverlayToggles parseOverlayToggles(const std::string& spec);

/// One f arrow along the trajectory (summary still).
struct ForceMark {
  core::Vec2 position = core::Vec2::Zero();
  core::Vec2 f_world = core::Vec2::Zero();
};

/// Everything the overlays show at one instant. Built by EpisodeTrace from a
/// log or a live episode (same inputs, same state).
struct OverlayState {
  // The step shown.
  double t = 0.0;
  std::int64_t step = 0;
  core::Pose2 pose;
  core::Twist command;                      ///< what reached the plant (stylus travel)
  core::Vec2 fc_world = core::Vec2::Zero();  ///< k·f_c in the world frame
  core::Vec2 fo_world = core::Vec2::Zero();  ///< k·f_o in the world frame
  core::Vec2 f_world = core::Vec2::Zero();   ///< f = k(f_o + f_c) in the world frame
  core::ForceCommand f;                      ///< f = [f_v, f_ω] as logged (what the operator feels)
  double f_norm = 0.0;                       ///< |f| in command space (summary.json's max_force)
  double lambda_o = 0.0, lambda_p = 0.0;
  core::Pose2 guidance_goal;                 ///< q_g the guidance used this tick
  bool has_path = false;
  double path_length = 0.0;
  std::vector<core::Pose2> path;             ///< P (empty: none)

  // The newest plan (Algorithm 1).
  bool has_plan = false;
  core::PlanStatus plan_status = core::PlanStatus::NoPath;
  double plan_t = 0.0;
  core::Pose2 predicted_goal;                ///< eq. 4 at the nominal look-ahead
  core::Pose2 extended_goal;                 ///< after extension out of obstacles
  int extensions = 0;
  int plans = 0, plan_failures = 0;

  // History.
  std::vector<core::Vec2> trajectory;        ///< sampled positions so far (the current pose is appended when drawn)
  std::vector<ForceMark> force_marks;
  std::vector<float> plot_t, plot_f;         ///< |f| samples over time

  // The episode.
  core::Pose2 start, goal;
  bool has_arena = false;                    ///< the scenario's arena, outlined with the markers
  double arena_xmin = 0.0, arena_xmax = 0.0, arena_ymin = 0.0, arena_ymax = 0.0;
  double stop_distance = 0.25;               ///< the pilot stops this close to the goal
  double detection_radius = 1.5;             ///< d
  double robot_radius = 0.09;
  double angular_gain = 1.0;
  std::string caption;                       ///< scenario / outcome line for stills
};

/// Colours (RGBA) and sizes. The arrow scale is one for all three forces, so
/// their lengths compare (|F| ≤ 2k(e^{λ_a} − 1) = 2.95 with the paper's values).
struct OverlayStyle {
  double force_scale = 0.5;   ///< metres of arrow per unit of world force
  double arrow_width = 0.025; ///< m
  double line_width_px = 2.0; ///< path/trajectory lines at 480 px image height (scaled with the height)
  std::array<float, 4> path{0.05f, 0.65f, 0.15f, 1.0f};
  std::array<float, 4> trajectory{0.1f, 0.3f, 0.95f, 1.0f};
  std::array<float, 4> fc{0.1f, 0.45f, 1.0f, 1.0f};
  std::array<float, 4> fo{0.9f, 0.1f, 0.1f, 1.0f};
  std::array<float, 4> f{0.05f, 0.05f, 0.05f, 1.0f};
  std::array<float, 4> predicted_goal{0.9f, 0.2f, 0.2f, 0.45f};
  std::array<float, 4> extended_goal{0.85f, 0.1f, 0.6f, 1.0f};
  std::array<float, 4> detection{0.2f, 0.2f, 0.2f, 0.55f};
  std::array<float, 4> start{0.1f, 0.3f, 0.95f, 1.0f};
  std::array<float, 4> goal{0.9f, 0.1f, 0.1f, 1.0f};
  std::array<float, 4> arena{0.25f, 0.25f, 0.25f, 1.0f};
};

/// Fills scenes and draws the 2-D parts. Holds the plot figure (mjvFigure is ~800 kB).
class Overlays {
 public:
  explicit Overlays(OverlayStyle style = {});
  ~Overlays();
  Overlays(const Overlays&) = delete;
  Overlays& operator=(const Overlays&) = delete;

  const OverlayStyle& style() const { return style_; }

  /// Appends the 3-D overlays to `scene` (call after mjv_updateScene). Stops
  /// quietly when the scene is full (size it with maxGeoms() more than the model's).
  /// `image_height` scales the pixel-wide lines.
  void addGeoms(const OverlayState& state, const OverlayToggles& toggles, int image_height, mjvScene* scene) const;

  /// A bound on the geoms addGeoms adds (long paths and trajectories are drawn decimated).
  static int maxGeoms();

  /// HUD, legend and |f| plot into `viewport` of the current buffer (call after mjr_render).
  void drawHud(const OverlayState& state, const OverlayToggles& toggles, mjrRect viewport, const mjrContext* context);

  /// The HUD's two columns (labels, values), as drawn.
  static void hudText(const OverlayState& state, std::string& labels, std::string& values);

  /// The plot's y-axis top for a maximum |f|: the next of 1, 2, 5 × 10^n.
  static double plotTop(double max_f);

 private:
  OverlayStyle style_;
  std::unique_ptr<mjvFigure> figure_;
};

}  // namespace conav::render
