#include "skeleton/verification.hpp"

#include "skeleton/node_rays.hpp"

namespace skelgraph::detail {

std::optional<Vec3> verifyFrontierDirection(const ObstacleField& field,
                                            const PolyhedronStore& polyhedra,
                                            const SkeletonParams& params, const Vec3& origin,
                                            const Vec3& dir) {
  const double m = params.search_margin;
  const Vec3 start = origin + 2 * m * dir;
  if (field.distanceUpTo(start, 2 * m) < m || polyhedra.near(start, m)) return std::nullopt;
  const double cutoff = params.max_expansion_ray_length;
  const RayVertex ray = castOneRay(field, polyhedra, start, dir, cutoff - 2 * m);
  Vec3 candidate;
  if (!ray.black) {
    candidate = origin + dir * (0.5 * cutoff);
  } else {
    const double hit_distance = 2 * m + ray.length;
    if (hit_distance <= params.frontier_creation_threshold) return std::nullopt;
    candidate = origin + dir * (0.5 * hit_distance);
  }
  if (!field.bounds().contains(candidate) || !field.isClear(candidate) ||
      polyhedra.near(candidate, 0.0)) {
    return std::nullopt;
  }
  return candidate;
}

}  // namespace skelgraph::detail
