// The viewer's cameras: the model's fixed ones (top, the Jetbot's chase camera, the stylus' view) and a free
// one over the arena that the mouse turns, pans and zooms.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "conav/io/scenario.hpp"

namespace conav::viewer {

enum class Cam { Top, Chase, Stylus, Free };
const char* camName(Cam c);
/// Throws std::invalid_argument naming the value and the accepted names.
Cam parseCam(const std::string& s);

class ViewCamera {
 public:
  explicit ViewCamera(Cam kind);

  Cam kind() const { return kind_; }
  mjvCamera* camera() { return &cam_; }

  /// A new model: the free camera looks down at the arena's centre; then the current kind is applied.
  void reset(const mjModel* m, const io::Scenario& scenario);
  /// The next kind (C), applied.
  void cycle(const mjModel* m);
  /// A drag in the free camera: rotate (right button) or pan (middle), `dx`, `dy` as fractions of the height.
  void drag(const mjModel* m, const mjvScene* scene, bool rotate, double dx, double dy);
  /// The scroll wheel in the free camera.
  void zoom(const mjModel* m, const mjvScene* scene, double dy);

 private:
  /// The kind's fixed camera, or the free one when the kind is free or the model lacks that camera.
  void apply(const mjModel* m);

  Cam kind_;
  mjvCamera cam_{}, free_cam_{};
};

}  // namespace conav::viewer
