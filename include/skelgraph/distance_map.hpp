#pragma once
// The one interface through which the skeleton algorithm sees a map (paper Sec. I: "any map
// representation, as long as a collision checking interface is available"). Like OMPL's
// StateValidityChecker it has one required method, nearest(); the others have correct
// default implementations built on it, which a backend may override with something faster
// (one tree traversal instead of many sphere-tracing steps, say). A build with more than one
// thread (BuildOptions::threads) calls these const methods from several threads at once.

#include <algorithm>
#include "skelgraph/types.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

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

/// Where a ray came close to an obstacle (see DistanceMap::castSphere).
struct RayContact {
  double t = 0;                  ///< distance travelled along the ray (m)
  Vec3 obstacle = Vec3::Zero();  ///< the obstacle point it came close to
};

/// One ray of a DistanceMap::castSpheres batch: origin + t * dir (dir of unit length), t in
/// [0, max_t].
struct SphereCast {
  Vec3 origin = Vec3::Zero();
  Vec3 dir = Vec3::UnitX();
  double max_t = 0;
};

/// A regular lattice of points: origin + spacing * (i, j, k), i < dims[0], ... Index of
/// (i, j, k) is i + dims[0] * (j + dims[1] * k).
struct Lattice {
  Vec3 origin = Vec3::Zero();
  double spacing = 1;
  std::array<std::size_t, 3> dims{};

  std::size_t size() const { return dims[0] * dims[1] * dims[2]; }
  Vec3 point(std::size_t i, std::size_t j, std::size_t k) const {
    return origin + spacing * Vec3(double(i), double(j), double(k));
  }
};

class DistanceMap {
 public:
  virtual ~DistanceMap() = default;

  /// Nearest obstacle to p. Must be exact, or a lower bound on the distance (conservative).
  virtual NearestObstacle nearest(const Vec3& p) const = 0;

  /// The box within which the answers describe the map itself (a grid's cells), nullopt if
  /// they do everywhere. Outside it they stay lower bounds but need not follow the map
  /// (a grid projects the points beyond its box onto it): tests that look at the space
  /// around the bounds (the inside test past a crop's cut sides) keep to it.
  virtual std::optional<Aabb> region() const { return std::nullopt; }

  /// Distance only; backends may override it with something cheaper.
  virtual double distance(const Vec3& p) const { return nearest(p).distance; }

  /// min(distance(p), cap), for callers that treat every distance from `cap` on alike (a
  /// clearance beyond the ray length, say); backends may answer faster for points farther
  /// than `cap` from everything.
  virtual double distanceUpTo(const Vec3& p, double cap) const {
    return std::min(distance(p), cap);
  }

  /// Casts the ray origin + t * dir (dir of unit length), t in [0, max_t], against the
  /// obstacles inflated by `radius`. Returns nullopt only if every point of the ray is at
  /// least `radius` from every obstacle. A contact at t guarantees that every point of the
  /// ray before t is at least `radius` from every obstacle and that the point at t is within
  /// radius + tolerance of `obstacle`. The default sphere-traces with nearest() and stops
  /// where the distance falls below radius + tolerance (tolerance > 0 bounds its number of
  /// steps); exact backends return the first point at radius + tolerance. Both find the same
  /// contact with a smaller max_t when it is no farther, which a node's rays use to stop
  /// casts short (a backend that does not still gives a valid graph, maybe another one).
  virtual std::optional<RayContact> castSphere(const Vec3& origin, const Vec3& dir, double max_t,
                                               double radius, double tolerance) const;

  /// castSphere for each ray of a batch, all with the same radius and tolerance: out[i] is
  /// castSphere(casts[i]) (out has casts.size() elements). Nodes cast ~100 rays from one
  /// point, and a backend may answer them together faster, with the same answers; the
  /// default casts them one by one.
  virtual void castSpheres(std::span<const SphereCast> casts, double radius, double tolerance,
                           std::span<std::optional<RayContact>> out) const;

  /// free[index] = 1 where the lattice point is at least `radius` from every obstacle, else
  /// 0 (free is resized to lattice.size()). For a map that only gives lower bounds, free
  /// points are truly free. The default queries distance() once per run of points that the
  /// 1-Lipschitz distance proves to be alike.
  virtual void classifyLattice(const Lattice& lattice, double radius,
                               std::vector<std::uint8_t>& free) const;
};

}  // namespace skelgraph
