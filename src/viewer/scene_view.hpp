// The viewer's scene drawing: the MuJoCo model of the current scenario posed from the session's frame, drawn
// from the view camera with the renderer's overlays (render::Overlays), the key help and the stylus widget.
// Needs the window's OpenGL context current.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>

#include "camera.hpp"
#include "conav/core/params.hpp"
#include "conav/render/overlays.hpp"
#include "conav/sim/mujoco_scene.hpp"
#include "conav/viewer/session.hpp"
#include "input_devices.hpp"

namespace conav::viewer {

/// Which overlays are on: the renderer's, plus the viewer's own stylus widget, status box and key help.
struct Toggles {
  render::OverlayToggles r;
  bool stylus = true;
  bool status = true;
  bool help = false;
};

/// render::parseOverlayToggles' spec plus the viewer's own `stylus`, `status` and `help`.
Toggles parseToggles(const std::string& spec);

class SceneView {
 public:
  explicit SceneView(const core::Params& params);
  ~SceneView();
  SceneView(const SceneView&) = delete;
  SceneView& operator=(const SceneView&) = delete;

  /// The model of `scenario` and its GL resources (freeing the last ones); the camera is reset to it.
  void build(const io::Scenario& scenario, ViewCamera& camera);
  bool built() const { return display_ != nullptr; }
  const mjModel* model() const { return display_->model(); }
  const mjvScene* scene() const { return &scn_; }
  const mjrContext* context() const { return &con_; }

  /// Draws `frame` into `viewport`: the scene from `camera`, the overlays that `toggles` has on, the key help
  /// and the stylus widget (the viewer's status box goes on top, after this).
  void render(const mjrRect& viewport, const FrameState& frame, ViewCamera& camera, const Toggles& toggles,
              const StylusMapping& mapping, const StylusTravel& stylus);

 private:
  void freeScene();
  /// The model posed as `frame` has it: the MuJoCo plant's qpos, or the robot at the plant's pose; the stylus
  /// at the tip's travel.
  void pose(const FrameState& frame, const StylusTravel& stylus);
  void fillOverlayState(const FrameState& frame);
  /// The force the device renders on the stylus tip, for the stylus camera.
  void addDeviceForceArrow(const FrameState& frame);

  core::Params params_;
  std::unique_ptr<sim::MujocoScene> display_;
  int stylus_x_ = 0, stylus_y_ = 0;
  mjvOption opt_{};
  mjvScene scn_{};
  mjrContext con_{};
  bool gl_ready_ = false;
  render::Overlays overlays_;
  render::OverlayState ostate_;
  std::uint64_t path_version_ = static_cast<std::uint64_t>(-1);
};

}  // namespace conav::viewer
