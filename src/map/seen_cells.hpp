#pragma once
// The cells of a grid that a sensor has seen free, from the two ways a map says so: the rays
// of a scan (the space between the sensor and each point it returned) and the free voxels of
// an OctoMap. Bits in freeBits()' layout; a cell, once seen, stays seen.

#include "map/occupancy_grid.hpp"
#include "skelgraph/types.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace skelgraph::map_detail {

/// Sets the bits of the cells that the segments from `sensor` to each of `ends` pass
/// through, the cell of the end itself left out (it holds the surface the ray met). An end in
/// the cell of an earlier end is skipped: its ray crosses nearly the cells that one's did, and
/// the few it alone crosses (beside the end) stay unseen, so the seen space errs small.
/// Appends the cells newly set to `newly` (unsorted).
void markSeenAlongRays(const OccupancyGrid& grid, const Vec3& sensor, const std::vector<Vec3>& ends,
                       std::vector<std::uint64_t>& bits, std::vector<std::size_t>& newly);

/// Sets the bits of the cells whose centre lies in one of `boxes` (closed). Appends the cells
/// newly set to `newly` (unsorted).
void markSeenInBoxes(const OccupancyGrid& grid, const std::vector<Aabb>& boxes,
                     std::vector<std::uint64_t>& bits, std::vector<std::size_t>& newly);

/// The cells of `grid` whose centre `seen` calls seen free (a seen space given as a
/// predicate: BuildOptions::seen_free, EvalOptions::seen_free), in freeBits()' layout.
std::vector<std::uint64_t> cellsSeenBy(const OccupancyGrid& grid,
                                       const std::function<bool(const Vec3&)>& seen);

}  // namespace skelgraph::map_detail
