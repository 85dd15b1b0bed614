#pragma once
// Floor checks for ground robots (docs/algorithm.md "Expanding one node", step 1): a point
// is walkable-above when a ray straight down meets an obstacle within max_ray_length. Real
// scans have holes in the floor, so where the ray under the point finds nothing, four rays
// half a metre around it are tried before giving up.

#include "map/occupancy_grid.hpp"
#include "skeleton/obstacle_field.hpp"

#include <functional>
#include <optional>

namespace skelgraph::detail {

/// A point cloud has no inside or outside: around a scanned cave or building the empty space
/// outside looks free too, with the largest clearance of all. A point is enclosed when at
/// least `min_hits` of 26 rays (axes, edge and corner diagonals) hit something within
/// `reach`, as they do in a corridor, a room or a tunnel. The automatic start asks it with
/// the inside restriction's share.
bool enclosedByMap(const ObstacleField& field, const Vec3& p, double reach, int min_hits);

/// findStart() with extra tests every candidate must pass (empty: none). `accept` is asked
/// of every lattice point that could be a candidate, before its clearance, and should be
/// cheap; `accept_late` only of the candidates taken in clearance order, until one passes,
/// and may cost rays. Either way the start is the candidate of largest clearance that
/// passes both.
std::optional<Vec3> findStartWhere(const DistanceMap& map, const Aabb& bounds,
                                   const SkeletonParams& params,
                                   const std::function<bool(const Vec3&)>& accept,
                                   const std::function<bool(const Vec3&)>& accept_late = {});

/// findStartWhere() restricted to the largest piece of `inside`, the enclosed cells of `grid`
/// (enclosedCells' layout): the start the build chooses with the inside restriction.
std::optional<Vec3> findStartInside(const DistanceMap& map, const Aabb& bounds,
                                    const SkeletonParams& params,
                                    const map_detail::OccupancyGrid& grid,
                                    const std::vector<std::uint64_t>& inside);

/// Height (m) of the floor surface below p, or nullopt if none within max_length.
std::optional<double> floorHeightBelow(const ObstacleField& field, const Vec3& p,
                                       double max_length);

}  // namespace skelgraph::detail
