#pragma once
// Exact A* over the free cells of an OccupancyGrid.

#include "map/occupancy_grid.hpp"

#include <cstdint>
#include <vector>

namespace skelgraph::plan {

/// 3D octile distance (m) between two cells: the length of the shortest 26-connected path
/// with no obstacles, so an admissible and consistent heuristic for the grid.
double octileDistance(const std::array<std::size_t, 3>& a, const std::array<std::size_t, 3>& b,
                      double resolution);

/// A* with the octile heuristic. Per-cell state lives in a sparse set (a cell -> slot array
/// that is never cleared, and the slots of the current query), so a query costs memory and
/// time in the cells it visits, not in the grid's size. Keeps a reference to the grid.
class GridAStar {
 public:
  explicit GridAStar(const OccupancyGrid& grid);

  /// Shortest path between two free cells; false if there is none. The path (from first)
  /// is then in path(), its length (m) in `length`.
  bool run(std::size_t from, std::size_t to, double& length);
  const std::vector<std::size_t>& path() const { return path_; }

  /// Cells the last run visited (pushed onto the open list at least once).
  std::size_t visitedCount() const { return nodes_.size(); }

 private:
  struct Node {
    std::size_t cell;
    double g;
    std::uint32_t parent;  // slot
  };
  struct Entry {
    double f;
    double g;
    std::uint32_t slot;
  };
  std::uint32_t slotOf(std::size_t cell) const {
    const std::uint32_t s = slot_[cell];
    return s < nodes_.size() && nodes_[s].cell == cell ? s : kNone;
  }
  static constexpr std::uint32_t kNone = 0xffffffffu;

  const OccupancyGrid* grid_;
  std::vector<std::uint32_t> slot_;  // allocated at the first run
  std::vector<Node> nodes_;
  std::vector<Entry> heap_;
  std::vector<std::size_t> path_;
};

}  // namespace skelgraph::plan
