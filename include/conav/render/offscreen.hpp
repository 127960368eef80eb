// Off-screen rendering of a scenario's MuJoCo scene with conav's overlays, on
// OSMesa (Mesa's llvmpipe: no X server, no GPU). Shadows and multisampling
// are off (too slow on llvmpipe). Never links GLFW: OSMesa and GLFW both
// provide OpenGL and live in different executables.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "conav/core/params.hpp"
#include "conav/render/overlays.hpp"
#include "conav/sim/mujoco_scene.hpp"
#include "conav/io/scenario.hpp"

namespace conav::render {

/// Bad render options, an unusable output, an OpenGL/OSMesa or encoder
/// failure. The text names the value and how to fix it.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// top: the arena from above, in the style of the paper's Fig. 5(a) (default);
/// chase: behind and above the robot, following it; stylus: the virtual
/// haptic stylus (models/stylus.xml) and the force it renders.
enum class Camera { Top, Chase, Stylus };
const std::vector<std::string>& cameraNames();
const char* toString(Camera camera);
/// Throws std::invalid_argument naming the value and the accepted names.
Camera parseCamera(const std::string& name);

/// Resolution limits: H.264 in yuv420p needs even sizes; 3840×2160 (4K UHD) is
/// the largest frame we render (llvmpipe needs ~20 ms per megapixel).
inline constexpr int kMinImageSize = 16;
inline constexpr int kMaxImageWidth = 3840;
inline constexpr int kMaxImageHeight = 2160;
/// Throws RenderError ("--width 0 ...: must be an even number in [16, 3840]").
void checkResolution(int width, int height);

/// An RGB image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  const std::uint8_t* at(int x, int y) const { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
};

class OffscreenRenderer {
 public:
  /// Builds the scene (sim::MujocoScene), an OSMesa context and MuJoCo's
  /// renderer for `width` × `height` frames. Throws RenderError.
  OffscreenRenderer(const io::Scenario& scenario, const core::StylusParams& stylus, const sim::PhysicsStep& physics,
                    int width, int height, const std::string& models_dir = sim::modelsDir());
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Poses the robot and the stylus as `state` says (kinematic state, no
  /// dynamics) and renders it with the overlays from `camera`.
  void render(const OverlayState& state, Camera camera, const OverlayToggles& toggles);

  /// The last frame, RGB, rows bottom to top (OpenGL order), width·height·3 bytes.
  const std::uint8_t* pixelsBottomUp() const { return pixels_.data(); }
  /// The last frame as an image (rows top to bottom).
  Image image() const;

  int width() const { return width_; }
  int height() const { return height_; }
  sim::MujocoScene& scene() { return *scene_; }
  Overlays& overlays() { return overlays_; }

  /// Where a world point appears in `camera`'s image (column, row from the top,
  /// in pixels) for the scene as last rendered. False when it is behind the camera.
  bool project(Camera camera, double x, double y, double z, double& column, double& row) const;

  /// The stylus travel (m) the renderer shows for a command: the device's mapping
  /// x = v / v_at_limit · range_x, y = ω / ω_at_limit · range_y, clipped to the travel.
  void stylusTravel(const core::Twist& command, double& x, double& y) const;

 private:
  struct Gl;
  struct FloorRect {
    double cx, cy, hx, hy;
  };
  int cameraId(Camera camera) const;
  void addFloorGrid(mjvScene* scene) const;

  core::StylusParams stylus_;
  int width_, height_;
  std::unique_ptr<sim::MujocoScene> scene_;
  std::unique_ptr<Gl> gl_;
  Overlays overlays_;
  std::vector<std::uint8_t> pixels_;
  std::vector<FloorRect> floor_;
  int cam_top_ = -1, cam_chase_ = -1, cam_stylus_ = -1, stylus_tip_ = -1;
  double range_x_ = 0.08, range_y_ = 0.08;
};

}  // namespace conav::render
