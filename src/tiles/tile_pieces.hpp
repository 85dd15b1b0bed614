#pragma once
// The pieces of a tile that its build does not reach. A tile's free space can fall apart into
// pieces that join only outside the tile (a maze's corridor that leaves the tile and comes
// back): the build grows from one start, and its re-seeding takes only the free space that
// joins the start's inside the bounds. Points of the tile's own box that no vertex sees
// start builds of their own.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/graph.hpp"
#include "skelgraph/params.hpp"

#include <vector>

namespace skelgraph::detail {

/// Points of a lattice over `own` (spacing max(1 m, reseed_spacing)) at least two margins
/// from every obstacle of `field`, and which of them see no vertex of a graph (a segment
/// clear at the margin, at most max_ray_length long). A tile's graph only grows while its
/// pieces are built, so a point once seen stays seen: each call checks the unseen points
/// against the vertices added since the last one only. Holds `field` by reference.
class UnseenPoints {
 public:
  UnseenPoints(const DistanceMap& field, const Aabb& own, const SkeletonParams& params);

  /// The lattice points that no vertex of `graph` sees, largest clearance first (ties:
  /// lattice order). `graph` must hold the vertices of the previous call's graph first.
  std::vector<Vec3> update(const SkeletonGraph& graph);

 private:
  const DistanceMap& field_;
  double ray_;
  double margin_;
  std::vector<Vec3> unseen_;  ///< largest clearance first
  std::size_t vertices_checked_ = 0;
};

/// Appends `piece`'s vertices (ids after those of `into`) and edges to `into`, and adds its
/// counters (meta.stats) to those of `into` by name.
void appendPiece(SkeletonGraph& into, const SkeletonGraph& piece);

/// Adds `from`'s counters to `into`'s by name; names new to `into` go at its end in order.
void addStats(std::vector<std::pair<std::string, double>>& into,
              const std::vector<std::pair<std::string, double>>& from);

}  // namespace skelgraph::detail
