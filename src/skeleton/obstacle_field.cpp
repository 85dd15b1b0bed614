#include "skeleton/obstacle_field.hpp"

#include <algorithm>
#include <cmath>

namespace skelgraph::detail {

namespace {
// A scanned surface counts as floor/ceiling when the direction from its nearest point to the
// hit is within 35 degrees of vertical. With points 0.1 m apart and a 0.2 m margin that
// direction is off the true normal by at most ~15 degrees, so walls never qualify.
constexpr double kHorizontalSurfaceCos = 0.819;  // cos(35 deg)
}  // namespace

ObstacleField::ObstacleField(const DistanceMap& map, const Aabb& bounds,
                             const SkeletonParams& params)
    : map_(map),
      bounds_(bounds),
      margin_(params.search_margin),
      tolerance_(0.05 * params.search_margin),
      floor_plane_(params.artificial_floor),
      detect_surfaces_(params.detect_scanned_floor) {}

double ObstacleField::distance(const Vec3& p) const {
  double d = map_.distance(p);
  d = std::min(d, bounds_.max.z() - p.z());
  if (floor_plane_) d = std::min(d, p.z() - bounds_.min.z());
  return d;
}

NearestObstacle ObstacleField::nearest(const Vec3& p) const {
  const Probe q = probe(p);
  switch (q.target) {
    case HitTarget::Ceiling:
      return {q.distance, Vec3(p.x(), p.y(), bounds_.max.z())};
    case HitTarget::Floor:
      return {q.distance, Vec3(p.x(), p.y(), bounds_.min.z())};
    default:
      return {q.distance, q.map_point};
  }
}

ObstacleField::Probe ObstacleField::probe(const Vec3& p) const {
  const NearestObstacle hit = map_.nearest(p);
  Probe out{hit.distance, HitTarget::Map, hit.point};
  const double to_ceiling = bounds_.max.z() - p.z();
  const double to_floor = floor_plane_ ? p.z() - bounds_.min.z() : HUGE_VAL;
  if (to_ceiling <= out.distance && to_ceiling <= to_floor) {
    out.distance = to_ceiling;
    out.target = HitTarget::Ceiling;
  } else if (to_floor <= out.distance) {
    out.distance = to_floor;
    out.target = HitTarget::Floor;
  }
  return out;
}

HitTarget ObstacleField::classify(const Vec3& p, const Probe& nearest) const {
  if (nearest.target != HitTarget::Map) return nearest.target;
  if (detect_surfaces_ && nearest.distance > 0) {
    const double up = (p.z() - nearest.map_point.z()) / nearest.distance;
    if (up > kHorizontalSurfaceCos) return HitTarget::Floor;
    if (up < -kHorizontalSurfaceCos) return HitTarget::Ceiling;
  }
  return HitTarget::Map;
}

ObstacleHit ObstacleField::castRay(const Vec3& origin, const Vec3& dir, double max_length) const {
  double t = 0;
  for (;;) {
    const Vec3 p = origin + t * dir;
    // One query per step: the nearest obstacle both sets the step and, at a hit, says what
    // was hit.
    const Probe nearest = probe(p);
    const double slack = nearest.distance - margin_;
    if (!(slack >= tolerance_)) return {classify(p, nearest), t};
    if (t >= max_length) return {HitTarget::None, max_length};
    // Sphere tracing: nothing within `slack` of p can be closer than the margin.
    t = std::min(max_length, t + slack);
  }
}

}  // namespace skelgraph::detail
