#include "conav/core/path.hpp"

#include <limits>
#include <utility>

namespace conav::core {

Path::Path(std::vector<Pose2> poses) { assign(Span<Pose2>(poses)); }

void Path::assign(Span<Pose2> poses) {
  clear();
  for (const Pose2& p : poses) push_back(p);
}

void Path::push_back(const Pose2& pose) {
  const double s = poses_.empty() ? 0.0 : arc_.back() + (pose.position() - poses_.back().position()).norm();
  poses_.push_back(pose);
  arc_.push_back(s);
}

void Path::clear() {
  poses_.clear();
  arc_.clear();
}

void Path::reserve(std::size_t n) {
  poses_.reserve(n);
  arc_.reserve(n);
}

PathProjection projectOntoPath(const Path& path, const Vec2& point) {
  PathProjection best;
  if (path.empty()) return best;
  best.valid = true;
  double best_d2 = std::numeric_limits<double>::infinity();
  if (path.size() == 1) {
    best.point = path[0].position();
    best_d2 = (best.point - point).squaredNorm();
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 a = path[i].position();
    const Vec2 ab = path[i + 1].position() - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (point - a).dot(ab) / len2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    const Vec2 q = a + t * ab;
    const double d2 = (q - point).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.point = q;
      best.segment = i;
      best.arc = path.arcLength(i) + t * std::sqrt(len2);
    }
  }
  best.distance = std::sqrt(best_d2);
  best.toward = best.distance > 1e-12 ? Vec2((best.point - point) / best.distance) : Vec2::Zero();
  return best;
}

double remainingLength(const Path& path, const PathProjection& projection) {
  return projection.valid ? path.length() - projection.arc : 0.0;
}

}  // namespace conav::core
