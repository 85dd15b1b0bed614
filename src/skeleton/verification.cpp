#include "skeleton/verification.hpp"

#include "skeleton/node_rays.hpp"

namespace skelgraph::detail {

std::optional<Vec3> verifyFrontierDirection(const ObstacleField& field,
                                            const PolyhedronStore& polyhedra,
                                            const SkeletonParams& params, const Vec3& origin,
                                            const Vec3& dir, std::vector<std::uint32_t>* blockers) {
  const double m = params.search_margin;
  const Vec3 start = origin + 2 * m * dir;
  if (field.distanceUpTo(start, 2 * m) < m) return std::nullopt;
  std::uint32_t which = 0;
  if (polyhedra.near(start, m, &which)) {
    if (blockers) blockers->push_back(which);
    return std::nullopt;
  }
  const double cutoff = params.max_expansion_ray_length;
  const RayVertex ray = castOneRay(field, polyhedra, start, dir, cutoff - 2 * m);
  // A polyhedron the ray met bounds the candidate: without it the candidate lies farther.
  if (blockers && ray.black && ray.target == HitTarget::Polyhedron)
    blockers->push_back(ray.polyhedron);
  Vec3 candidate;
  if (!ray.black) {
    candidate = origin + dir * (0.5 * cutoff);
  } else {
    const double hit_distance = 2 * m + ray.length;
    if (hit_distance <= params.frontier_creation_threshold) return std::nullopt;
    candidate = origin + dir * (0.5 * hit_distance);
  }
  if (!field.bounds().contains(candidate) || !field.isClear(candidate)) return std::nullopt;
  if (polyhedra.near(candidate, 0.0, &which)) {
    if (blockers) blockers->push_back(which);
    return std::nullopt;
  }
  return candidate;
}

}  // namespace skelgraph::detail
