#pragma once
// The one interface through which the skeleton algorithm sees a map (paper Sec. I: "any map
// representation, as long as a collision checking interface is available"). Like OMPL's
// StateValidityChecker it has one required method.

#include "skelgraph/types.hpp"

#include <limits>

namespace skelgraph {

/// Result of a nearest-obstacle query.
struct NearestObstacle {
  /// Euclidean distance (m) from the query to the nearest obstacle; +infinity if the map
  /// has no obstacle at all.
  double distance = std::numeric_limits<double>::infinity();
  /// Position of that obstacle (undefined when distance is infinite). The direction from it to
  /// the query approximates the surface normal, which is how floors are recognised.
  Vec3 point = Vec3::Zero();
};

class DistanceMap {
 public:
  virtual ~DistanceMap() = default;

  /// Nearest obstacle to p. Must be exact, or a lower bound on the distance (conservative).
  virtual NearestObstacle nearest(const Vec3& p) const = 0;

  /// Distance only; backends may override it with something cheaper.
  virtual double distance(const Vec3& p) const { return nearest(p).distance; }
};

}  // namespace skelgraph
