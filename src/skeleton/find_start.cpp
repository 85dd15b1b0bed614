#include "skeleton/floor_check.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skelgraph/skeleton.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace skelgraph {

namespace {

// The 26 directions of the axes, edge and corner diagonals.
std::vector<Vec3> compassDirections() {
  std::vector<Vec3> dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x != 0 || y != 0 || z != 0) dirs.push_back(Vec3(x, y, z).normalized());
  return dirs;
}

}  // namespace

namespace detail {

bool enclosedByMap(const ObstacleField& field, const Vec3& p, double reach) {
  static const std::vector<Vec3> dirs = compassDirections();
  const auto allowed_misses = std::size_t(0.3 * double(dirs.size()));
  std::size_t misses = 0;
  for (const Vec3& dir : dirs) {
    if (field.castRay(p, dir, reach).target == HitTarget::None && ++misses > allowed_misses) {
      return false;
    }
  }
  return true;
}

}  // namespace detail

// Automatic start: the lattice point with the largest clearance, among those that are
// enclosed by the map and (with floor checks on) have a floor below. Largest clearance puts
// the root in the middle of a room or junction, where the first polyhedron sees the most.
std::optional<Vec3> findStart(const DistanceMap& map, const Aabb& bounds,
                              const SkeletonParams& params) {
  params.validate();
  const detail::ObstacleField field(map, bounds, params);
  const double spacing = std::max(0.5, 2 * params.resolution);
  const Vec3 size = bounds.extent();
  const int nx = std::max(1, int(size.x() / spacing));
  const int ny = std::max(1, int(size.y() / spacing));
  const int nz = std::max(1, int(size.z() / spacing));
  std::vector<std::pair<double, Vec3>> candidates;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        // Cell centres of a lattice spread evenly over the bounds.
        const Vec3 p = bounds.min + Vec3((ix + 0.5) * size.x() / nx, (iy + 0.5) * size.y() / ny,
                                         (iz + 0.5) * size.z() / nz);
        const double clearance = field.distance(p);
        // Farther than a ray from everything, no ray of the root could hit anything.
        if (clearance > params.search_margin + 1e-3 && clearance < params.max_ray_length) {
          candidates.emplace_back(clearance, p);
        }
      }
  // Best clearance first; the ray tests run only until one candidate passes them.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [clearance, p] : candidates) {
    if (params.floor_check && !detail::floorHeightBelow(field, p, params.max_ray_length)) {
      continue;
    }
    if (detail::enclosedByMap(field, p, params.max_ray_length)) return p;
  }
  return std::nullopt;
}

}  // namespace skelgraph
