#pragma once
// The depth of free cells of the re-seeding grid: face steps to its occupied cells, counted
// within a box about the cells an online update offers a block, to rank them deepest first.

#include "map/occupancy_grid.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace skelgraph::detail {

/// Below this many box cells per cell to rank, a search from each cell beats the raster of
/// the box (three passes over every cell of it) where an occupied cell is a few steps away,
/// as at the edge of the enclosed space that an online update offers. In a box with no
/// occupied cell near, each search walks much of the box: rare there.
inline constexpr std::size_t kCellsPerDirectDepth = 16;

/// The (depth, cell) of `cells` in `ranked`, deepest first (ties: the lower cell): depth is
/// the least number of face steps to an occupied cell of the box lo..hi of the grid (255 if
/// it has none), for cells a step or more inside the box (or on the grid's side). Two cells of box
/// around the cells make depths 1 and 2, the re-seeding rules' thresholds, exact; deeper ones only
/// order the cells. Few cells for the box are searched from each cell, shell by shell; more by a
/// raster of the box. `depth` is the raster's scratch, kept between calls.
void rankByDepth(const map_detail::OccupancyGrid& grid, const std::array<std::size_t, 3>& lo,
                 const std::array<std::size_t, 3>& hi, const std::vector<std::size_t>& cells,
                 std::vector<std::uint8_t>& depth,
                 std::vector<std::pair<std::uint8_t, std::size_t>>& ranked);

}  // namespace skelgraph::detail
