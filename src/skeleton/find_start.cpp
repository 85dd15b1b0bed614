#include "skeleton/floor_check.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skelgraph/skeleton.hpp"

#include <algorithm>
#include <cmath>

namespace skelgraph {

// Automatic start: the lattice point with the largest clearance, among those with a floor
// below when floor checks are on. Largest clearance puts the root in the middle of a room or
// junction, which is where the first polyhedron sees the most.
std::optional<Vec3> findStart(const DistanceMap& map, const Aabb& bounds,
                              const SkeletonParams& params) {
  params.validate();
  const detail::ObstacleField field(map, bounds, params);
  const double spacing = std::max(0.5, 2 * params.resolution);
  std::optional<Vec3> best;
  double best_clearance = params.search_margin + 1e-3;
  const Vec3 size = bounds.extent();
  const int nx = std::max(1, int(size.x() / spacing));
  const int ny = std::max(1, int(size.y() / spacing));
  const int nz = std::max(1, int(size.z() / spacing));
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        // Cell centres of a lattice spread evenly over the bounds.
        const Vec3 p = bounds.min + Vec3((ix + 0.5) * size.x() / nx, (iy + 0.5) * size.y() / ny,
                                         (iz + 0.5) * size.z() / nz);
        const double clearance = field.distance(p);
        if (!(clearance > best_clearance)) continue;
        if (params.floor_check && !detail::floorHeightBelow(field, p, params.max_ray_length)) {
          continue;
        }
        best = p;
        best_clearance = clearance;
      }
  return best;
}

}  // namespace skelgraph
