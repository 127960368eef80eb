#include "camera.hpp"

#include <stdexcept>

namespace conav::viewer {

const char* camName(Cam c) {
  switch (c) {
    case Cam::Top: return "top";
    case Cam::Chase: return "chase";
    case Cam::Stylus: return "stylus";
    case Cam::Free: return "free";
  }
  return "top";
}

Cam parseCam(const std::string& s) {
  for (Cam c : {Cam::Top, Cam::Chase, Cam::Stylus, Cam::Free})
    if (s == camName(c)) return c;
  throw std::invalid_argument("unknown camera '" + s + "' (expected one of: top, chase, stylus, free)");
}

ViewCamera::ViewCamera(Cam kind) : kind_(kind) { mjv_defaultCamera(&cam_); }

void ViewCamera::reset(const mjModel* m, const io::Scenario& sc) {
  mjv_defaultFreeCamera(m, &free_cam_);
  free_cam_.elevation = -50.0;
  free_cam_.azimuth = 90.0;
  free_cam_.distance = 0.9 * m->stat.extent;
  const double cx = 0.5 * ((sc.arena ? sc.arena->xmin : -3.0) + (sc.arena ? sc.arena->xmax : 3.0));
  const double cy = 0.5 * ((sc.arena ? sc.arena->ymin : -3.0) + (sc.arena ? sc.arena->ymax : 3.0));
  free_cam_.lookat[0] = cx;
  free_cam_.lookat[1] = cy;
  free_cam_.lookat[2] = 0.0;
  apply(m);
}

void ViewCamera::cycle(const mjModel* m) {
  kind_ = static_cast<Cam>((static_cast<int>(kind_) + 1) % 4);
  if (m != nullptr) apply(m);
}

void ViewCamera::apply(const mjModel* m) {
  const char* fixed = kind_ == Cam::Top ? "top" : kind_ == Cam::Chase ? "jetbot_chase" : "stylus_view";
  const int id = kind_ == Cam::Free ? -1 : mj_name2id(m, mjOBJ_CAMERA, fixed);
  if (id >= 0) {
    cam_.type = mjCAMERA_FIXED;
    cam_.fixedcamid = id;
  } else {
    cam_ = free_cam_;
    cam_.type = mjCAMERA_FREE;
    kind_ = Cam::Free;
  }
}

void ViewCamera::drag(const mjModel* m, const mjvScene* scene, bool rotate, double dx, double dy) {
  if (kind_ == Cam::Free) mjv_moveCamera(m, rotate ? mjMOUSE_ROTATE_V : mjMOUSE_MOVE_V, dx, dy, scene, &cam_);
}

void ViewCamera::zoom(const mjModel* m, const mjvScene* scene, double dy) {
  if (kind_ == Cam::Free) mjv_moveCamera(m, mjMOUSE_ZOOM, 0.0, -0.05 * dy, scene, &cam_);
}

}  // namespace conav::viewer
