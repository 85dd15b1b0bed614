#include "skeleton/floor_check.hpp"

#include <array>

namespace skelgraph::detail {

std::optional<double> floorHeightBelow(const ObstacleField& field, const Vec3& p,
                                       double max_length) {
  const Vec3 down(0, 0, -1);
  // The hole tolerance: 0.5 m covers the gaps an OctoMap or LiDAR floor typically has.
  constexpr double kOffset = 0.5;
  const std::array<Vec3, 5> offsets = {Vec3(0, 0, 0), Vec3(kOffset, 0, 0), Vec3(-kOffset, 0, 0),
                                       Vec3(0, kOffset, 0), Vec3(0, -kOffset, 0)};
  for (const Vec3& offset : offsets) {
    const Vec3 origin = p + offset;
    if (offset.squaredNorm() > 0 && field.distance(origin) < field.margin()) continue;
    const ObstacleHit hit = field.castRay(origin, down, max_length);
    // The ray stops a margin above the surface.
    if (hit.target != HitTarget::None) return origin.z() - hit.length - field.margin();
  }
  return std::nullopt;
}

}  // namespace skelgraph::detail
