#include "skelgraph/distance_map.hpp"

#include <algorithm>
#include <cmath>

namespace skelgraph {

std::optional<RayContact> DistanceMap::castSphere(const Vec3& origin, const Vec3& dir, double max_t,
                                                  double radius, double tolerance) const {
  // A tolerance of zero would let the steps shrink forever near a tangent obstacle.
  const double stop = std::max(tolerance, 1e-9);
  double t = 0;
  for (;;) {
    const Vec3 p = origin + t * dir;
    const NearestObstacle n = nearest(p);
    const double slack = n.distance - radius;
    if (!(slack >= stop)) return RayContact{t, n.point};  // also catches NaN
    if (t >= max_t) return std::nullopt;
    // Sphere tracing: nothing within `slack` of p is closer than `radius` (1-Lipschitz).
    t = std::min(max_t, t + slack);
  }
}

void DistanceMap::castSpheres(std::span<const SphereCast> casts, double radius, double tolerance,
                              std::span<std::optional<RayContact>> out) const {
  for (std::size_t i = 0; i < casts.size(); ++i)
    out[i] = castSphere(casts[i].origin, casts[i].dir, casts[i].max_t, radius, tolerance);
}

void DistanceMap::classifyLattice(const Lattice& lattice, double radius,
                                  std::vector<std::uint8_t>& free) const {
  free.assign(lattice.size(), 0);
  const auto& dims = lattice.dims;
  for (std::size_t k = 0; k < dims[2]; ++k) {
    for (std::size_t j = 0; j < dims[1]; ++j) {
      const std::size_t row = dims[0] * (j + dims[1] * k);
      for (std::size_t i = 0; i < dims[0];) {
        const double d = distance(lattice.point(i, j, k));
        // The distance is 1-Lipschitz: points within |d - radius| along the row are on the
        // same side of the radius, so one query settles a run of them. (With a map that only
        // gives lower bounds the runs err on the safe side: free ones are truly free.)
        const bool is_free = d >= radius;
        const double slack = is_free ? d - radius : radius - d;
        std::size_t run = dims[0];  // an empty map (infinite distance) or a NaN: the row alike
        if (std::isfinite(slack)) {
          // Point i + n is n spacings away. Free: d - n s >= radius, so n <= slack / s.
          // Blocked: d + n s < radius, so n < slack / s. The 1e-9 keeps rounding from
          // claiming one point too many.
          const double ratio = slack / lattice.spacing - 1e-9;
          const double extra = is_free ? std::floor(ratio) : std::ceil(ratio) - 1;
          run = 1 + std::size_t(std::max(0.0, std::min(extra, double(dims[0]))));
        }
        const std::size_t end = std::min(dims[0], i + run);
        for (; i < end; ++i) free[row + i] = is_free ? 1 : 0;
      }
    }
  }
}

}  // namespace skelgraph
