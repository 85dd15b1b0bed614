#pragma once
// A 26-connected occupancy grid over a box: free where the clearance at the cell centre is
// at least the margin. Shared by the grid planner, the evaluation's flood fill and the
// skeleton's re-seeding (which free space is connected to the graph).

#include "skelgraph/distance_map.hpp"
#include "skelgraph/memory_limit.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph::plan {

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

  bool isFree(std::size_t cell) const { return free_[cell] != 0; }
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

 private:
  struct Move {
    std::array<int, 3> delta;
    std::ptrdiff_t offset;  // in linear index
    double length;
    std::uint8_t side_count;
    std::array<std::ptrdiff_t, 6> sides;  // offsets of the cells it passes between
  };
  void buildMoves();
  void computeOccupancy(const DistanceMap& map);

  Aabb bounds_;
  double resolution_;
  double margin_;
  std::array<std::size_t, 3> dims_{};
  std::vector<std::uint8_t> free_;
  std::size_t free_count_ = 0;
  std::array<Move, 26> moves_{};
};

template <class Step>
void OccupancyGrid::forEachStep(std::size_t cell, Step&& step) const {
  const auto c = coords(cell);
  // Which directions leave the grid, per axis: bit 0 for -1, bit 1 for +1.
  std::array<unsigned, 3> edge{};
  for (std::size_t a = 0; a < 3; ++a) {
    edge[a] = (c[a] == 0 ? 1u : 0u) | (c[a] + 1 == dims_[a] ? 2u : 0u);
  }
  const auto blocks = [&](int d, std::size_t a) {
    return d != 0 && (edge[a] & (d < 0 ? 1u : 2u)) != 0;
  };
  const auto base = std::ptrdiff_t(cell);
  for (const Move& m : moves_) {
    if (blocks(m.delta[0], 0) || blocks(m.delta[1], 1) || blocks(m.delta[2], 2)) continue;
    const auto next = std::size_t(base + m.offset);
    if (free_[next] == 0) continue;
    bool open = true;
    for (std::uint8_t k = 0; k < m.side_count && open; ++k) {
      open = free_[std::size_t(base + m.sides[k])] != 0;
    }
    if (!open) continue;
    step(next, m.length,
         std::array<std::size_t, 3>{std::size_t(std::ptrdiff_t(c[0]) + m.delta[0]),
                                    std::size_t(std::ptrdiff_t(c[1]) + m.delta[1]),
                                    std::size_t(std::ptrdiff_t(c[2]) + m.delta[2])});
  }
}

}  // namespace skelgraph::plan
