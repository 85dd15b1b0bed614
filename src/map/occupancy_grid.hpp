#pragma once
// A 26-connected occupancy grid over a box: free where the clearance at the cell centre is
// at least the margin. Shared by the grid planner, the evaluation's flood fill and the
// skeleton's re-seeding (which free space is connected to the graph).

#include "map/huge_page_allocator.hpp"
#include "skelgraph/distance_map.hpp"
#include "skelgraph/memory_limit.hpp"

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph::map_detail {

/// One byte per cell of a grid (flags, step counts), in huge pages where the system has them.
using CellBytes = std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>>;

class OccupancyGrid {
 public:
  /// Cells of side `resolution` from bounds.min, enough to cover the bounds. Throws
  /// std::invalid_argument for invalid bounds, resolution or margin, or more than
  /// `max_cells` cells, and MemoryLimitError (before allocating) when the cells times
  /// `bytes_per_cell` exceed `memory_limit_bytes`. `bytes_per_cell` is the grid's own byte
  /// plus what its user keeps per cell (search tables, flags), so one check covers both.
  OccupancyGrid(const DistanceMap& map, const Aabb& bounds, double resolution, double margin,
                std::size_t max_cells, std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes,
                std::size_t bytes_per_cell = 1);

  /// The cells lo..hi (inclusive, each within dims()) of this grid as a grid of their own:
  /// the same free cells, their moves within the crop (a search over it stays inside).
  OccupancyGrid crop(const std::array<std::size_t, 3>& lo,
                     const std::array<std::size_t, 3>& hi) const;

  /// The number of cells a grid over `bounds` at `resolution` has (as a double: it may not
  /// fit an integer), for checking a limit before any grid exists.
  static double cellsFor(const Aabb& bounds, double resolution);

  /// Throws MemoryLimitError when a grid over `bounds` at `resolution`, with
  /// `bytes_per_cell`, would exceed `memory_limit_bytes`. `what` names the grid's use.
  static void checkMemory(const std::string& what, const Aabb& bounds, double resolution,
                          std::size_t bytes_per_cell, std::size_t memory_limit_bytes);

  const std::array<std::size_t, 3>& dims() const { return dims_; }
  std::size_t cellCount() const { return free_.size(); }
  std::size_t freeCount() const { return free_count_; }
  double resolution() const { return resolution_; }
  double margin() const { return margin_; }
  const Aabb& bounds() const { return bounds_; }

  /// Bytes the grid itself keeps per cell: the occupancy byte and the open-move mask.
  /// Callers' bytes_per_cell include these.
  static constexpr std::size_t kOwnBytesPerCell = 5;

  bool isFree(std::size_t cell) const { return free_[cell] != 0; }
  /// New obstacle points: the free cells whose centre lies closer than the margin to one of
  /// them lose their clearance (a distance only falls as points are added), so they become
  /// occupied, and the moves of their neighbours through them close; the grid is then the one
  /// built over the map with the points. Returns those cells, ascending.
  std::vector<std::size_t> occupy(const std::vector<Vec3>& points);
  /// The free flags as bits, 64 cells to a word in cell order (bit c % 64 of word c / 64).
  std::vector<std::uint64_t> freeBits() const;
  /// The cell containing p; nullopt outside the grid.
  std::optional<std::size_t> cellOf(const Vec3& p) const;
  Vec3 center(std::size_t cell) const;
  std::array<std::size_t, 3> coords(std::size_t cell) const {
    return {cell % dims_[0], (cell / dims_[0]) % dims_[1], cell / (dims_[0] * dims_[1])};
  }
  std::size_t index(std::size_t x, std::size_t y, std::size_t z) const {
    return x + dims_[0] * (y + dims_[1] * z);
  }

  /// Calls step(neighbour, length, neighbour_coords) for each free cell one 26-connected
  /// step from `cell`. A diagonal step also needs the cells it passes between (the other
  /// cells of the 2x2 or 2x2x2 block it crosses) to be free.
  template <class Step>
  void forEachStep(std::size_t cell, Step&& step) const;

  /// Calls visit(neighbour) for the same cells as forEachStep, in the same order, without
  /// the lengths and coordinates (the breadth-first searches need neither).
  template <class Visit>
  void forEachNeighbour(std::size_t cell, Visit&& visit) const;

  /// Calls visit(neighbour) for the free face neighbours of `cell` (6-connected). Every
  /// 26-connected step also needs the cells it passes between free, so it can be made of
  /// face steps through free cells: the cells 6-connected and 26-connected to a cell are the
  /// same, and a flood fill for reachability needs only these (a third of the work).
  template <class Visit>
  void forEachFaceNeighbour(std::size_t cell, Visit&& visit) const;

  /// Flags (1 byte per cell, 1 = reached) of the free cells connected to the free ones of
  /// `seeds`: the cells a flood fill over forEachFaceNeighbour (or forEachNeighbour, the
  /// same cells) reaches. A scanline fill, run by run along x, several times faster than a
  /// breadth-first search over single cells.
  CellBytes reachableFrom(const std::vector<std::size_t>& seeds) const;
  /// The same flood fill through the cells whose bit is set in `passable` (freeBits()'
  /// layout; free cells only, such as the enclosed ones of enclosedCells()).
  CellBytes reachableWithin(const std::vector<std::size_t>& seeds,
                            std::vector<std::uint64_t> passable) const;
  /// Per cell, the face steps (city-block distance in cells) to the nearest cell that is
  /// not free, capped at 255; 0 for a cell that is not free. The grid's edges are not
  /// obstacles. Two raster passes.
  CellBytes stepsToOccupied() const;
  /// The largest set of `passable` cells (freeBits()' layout, free cells only) connected by
  /// face steps, as bits in the same layout; of equally large ones the one holding the
  /// lowest cell. Empty bits when no cell is passable.
  std::vector<std::uint64_t> largestComponent(const std::vector<std::uint64_t>& passable) const;

  /// All cells' open-move masks in cell order (bit k: move k is a step) and the moves'
  /// linear offsets, for searches that test several moves at once. Move k = (dx, dy, dz) is
  /// the k-th of the 3x3x3 block in x-fastest order with the centre left out.
  const std::uint32_t* openMovesData() const { return open_.data(); }
  std::ptrdiff_t moveOffset(std::size_t k) const { return moves_[k].offset; }
  /// The bits of the 13 moves of positive offset: a pass over all cells that follows these
  /// sees each open pair of neighbours once (the step back passes between the same cells).
  std::uint32_t forwardMoves() const { return forward_moves_; }
  /// The bits of the 6 face moves: -z, -y, -x, +x, +y, +z are moves 4, 10, 12, 13, 15, 21.
  static constexpr std::uint32_t kFaceMoveBits =
      1u << 4 | 1u << 10 | 1u << 12 | 1u << 13 | 1u << 15 | 1u << 21;

 private:
  struct Move {
    std::array<int, 3> delta;
    std::ptrdiff_t offset;  // in linear index
    double length;
    // The cells that must be free, as bits of the 3x3x3 block around the cell (bit
    // (dx+1) + 3 (dy+1) + 9 (dz+1)): the target and the cells it passes between.
    std::uint32_t required;
  };
  OccupancyGrid() = default;  ///< crop()'s start
  void buildMoves();
  void computeOccupancy(const DistanceMap& map);
  void computeOpenMoves();

  Aabb bounds_;
  double resolution_ = 0;
  double margin_ = 0;
  std::array<std::size_t, 3> dims_{};
  std::vector<std::uint8_t> free_;
  // Bit k: moves_[k] from this cell is a step (to a free cell, between free cells). Computed
  // once for all cells, so that each search visits neighbours through a bit scan instead of
  // bounds and side checks per move: the skeleton runs four searches over the same grid.
  std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> open_;
  std::size_t free_count_ = 0;
  std::array<Move, 26> moves_{};
  std::uint32_t face_moves_ = 0;     ///< the bits of the 6 face moves
  std::uint32_t forward_moves_ = 0;  ///< the bits of the 13 moves of positive offset
};

template <class Step>
void OccupancyGrid::forEachStep(std::size_t cell, Step&& step) const {
  const auto c = coords(cell);
  for (std::uint32_t open = open_[cell]; open != 0; open &= open - 1) {
    const Move& m = moves_[std::size_t(std::countr_zero(open))];
    step(std::size_t(std::ptrdiff_t(cell) + m.offset), m.length,
         std::array<std::size_t, 3>{std::size_t(std::ptrdiff_t(c[0]) + m.delta[0]),
                                    std::size_t(std::ptrdiff_t(c[1]) + m.delta[1]),
                                    std::size_t(std::ptrdiff_t(c[2]) + m.delta[2])});
  }
}

template <class Visit>
void OccupancyGrid::forEachFaceNeighbour(std::size_t cell, Visit&& visit) const {
  for (std::uint32_t open = open_[cell] & face_moves_; open != 0; open &= open - 1) {
    visit(std::size_t(std::ptrdiff_t(cell) + moves_[std::size_t(std::countr_zero(open))].offset));
  }
}

template <class Visit>
void OccupancyGrid::forEachNeighbour(std::size_t cell, Visit&& visit) const {
  for (std::uint32_t open = open_[cell]; open != 0; open &= open - 1) {
    visit(std::size_t(std::ptrdiff_t(cell) + moves_[std::size_t(std::countr_zero(open))].offset));
  }
}

}  // namespace skelgraph::map_detail
