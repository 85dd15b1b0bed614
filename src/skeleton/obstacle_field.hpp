#pragma once
// The obstacles the algorithm sees: the map, plus the bounds turned into a ceiling plane at
// z_max and (for maps without a scanned floor) a floor plane at z_min (docs/algorithm.md
// "Inputs and set-up"). The planes are exact half-spaces rather than sampled points:
// cheaper, and a ray knows exactly that it hit the artificial floor or ceiling.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/params.hpp"

#include <cstddef>
#include <cstdint>
#include <utility>

namespace skelgraph::detail {

/// What a ray stopped at.
enum class HitTarget : std::uint8_t { None, Map, Floor, Ceiling, Polyhedron };

struct ObstacleHit {
  HitTarget target = HitTarget::None;
  double length = 0;  ///< distance travelled along the ray (m)
};

class ObstacleField final : public DistanceMap {
 public:
  ObstacleField(const DistanceMap& map, const Aabb& bounds, const SkeletonParams& params);

  NearestObstacle nearest(const Vec3& p) const override;
  double distance(const Vec3& p) const override;
  double distanceUpTo(const Vec3& p, double cap) const override;
  /// The map's (the planes hold everywhere).
  std::optional<Aabb> region() const override { return map_.region(); }
  /// The map's cast, and the planes' exactly.
  std::optional<RayContact> castSphere(const Vec3& origin, const Vec3& dir, double max_t,
                                       double radius, double tolerance) const override;
  /// The map's classification, and the planes' exactly.
  void classifyLattice(const Lattice& lattice, double radius,
                       std::vector<std::uint8_t>& free) const override;

  /// Casts from `origin` along unit `dir` until closer than search_margin + tolerance to an
  /// obstacle (a hit) or `max_length` travelled (no hit). A hit on the artificial planes, or
  /// (with detect_scanned_floor) on a horizontal scanned surface, reports Floor/Ceiling.
  ObstacleHit castRay(const Vec3& origin, const Vec3& dir, double max_length) const;
  /// castRay for each of `count` directions from one origin (out[i] for dirs[i] and
  /// max_lengths[i]), the same answers; the map casts them as one batch. A ray cast short
  /// gets the full-length cast's hit whenever that hit is no farther; otherwise no hit, or
  /// (a sphere-traced map, whose last step is cut to the length) a hit at its length itself.
  void castRays(const Vec3& origin, const Vec3* dirs, std::size_t count, const double* max_lengths,
                ObstacleHit* out) const;

  /// At least search_margin (plus 1 mm, segmentClear's tolerance) from every obstacle.
  bool isClear(const Vec3& p) const { return distanceUpTo(p, 2 * margin_ + 1) - margin_ >= 1e-3; }

  double margin() const { return margin_; }
  const Aabb& bounds() const { return bounds_; }

 private:
  /// The smaller of a distance to the map and the distances to the planes.
  double withPlanes(const Vec3& p, double map_distance) const;
  /// Nearest obstacle with what it is: the map (and its nearest point) or a plane.
  struct Probe {
    double distance;
    HitTarget target;  ///< Map, Floor or Ceiling
    Vec3 map_point;    ///< nearest map point (when target == Map)
  };
  Probe probe(const Vec3& p) const;
  HitTarget classify(const Vec3& p, const Probe& nearest) const;
  /// First t in [0, max_t] at which the ray is within radius + tolerance of a plane
  /// (+inf if never), and which plane.
  std::pair<double, HitTarget> planeContact(const Vec3& origin, const Vec3& dir, double max_t,
                                            double radius, double tolerance) const;
  /// The nearer of the planes' contact (planeContact) and the map's (cast up to the planes'
  /// contact), with what was hit: the map or a plane (Floor/Ceiling).
  std::optional<std::pair<RayContact, HitTarget>> nearerContact(
      const Vec3& origin, const Vec3& dir, double plane_t, HitTarget plane,
      const std::optional<RayContact>& contact) const;
  /// castRay's answer from a contact of firstContact's (none: no hit within max_length).
  ObstacleHit hitOf(const Vec3& origin, const Vec3& dir, double max_length,
                    const std::optional<std::pair<RayContact, HitTarget>>& contact) const;
  /// castSphere's contact, with what was hit: the map or a plane (Floor/Ceiling).
  std::optional<std::pair<RayContact, HitTarget>> firstContact(const Vec3& origin, const Vec3& dir,
                                                               double max_t, double radius,
                                                               double tolerance) const;

  const DistanceMap& map_;
  Aabb bounds_;
  double margin_;
  double tolerance_;  ///< a ray stops once its slack over the margin is below this
  bool floor_plane_;
  bool detect_surfaces_;
};

}  // namespace skelgraph::detail
