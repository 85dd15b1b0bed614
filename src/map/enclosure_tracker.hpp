#pragma once
// The enclosed cells of a growing map's grid (enclosure.hpp), kept up to date as cells become
// occupied: per cell and direction whether the cells along it meet an occupied one. A new
// occupied cell blocks each direction for the cells behind it, up to the first that was
// blocked already (everything behind that one was too), so an update costs the cells whose
// answer changes, not the grid.

#include "map/enclosure.hpp"
#include "map/occupancy_grid.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace skelgraph::map_detail {

class EnclosureTracker {
 public:
  /// The enclosed cells of `grid` as enclosedCells(grid, min_hits, faces) gives them;
  /// min_hits at least 1.
  EnclosureTracker(const OccupancyGrid& grid, int min_hits, EnclosureFaces faces);

  /// After grid.occupy(...) returned `cells`: updates the enclosed cells, which are again
  /// enclosedCells' over the grid as it is now. Returns the cells that became enclosed,
  /// ascending.
  std::vector<std::size_t> occupied(const OccupancyGrid& grid,
                                    const std::vector<std::size_t>& cells);

  /// The enclosed cells, in freeBits()' layout.
  const std::vector<std::uint64_t>& inside() const { return inside_; }

 private:
  bool enclosed(const OccupancyGrid& grid, std::size_t cell) const;

  int min_hits_;
  int min_horizontal_;
  /// Per cell, bit k: lattice direction k (x fastest over the 3 x 3 x 3 block, the centre
  /// left out, as OccupancyGrid's moves) meets an occupied cell or a blocking face.
  std::vector<std::uint32_t> blocked_;
  std::vector<std::uint64_t> inside_;
};

}  // namespace skelgraph::map_detail
