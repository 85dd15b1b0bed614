#pragma once
// Exact A* over the free cells of an OccupancyGrid.

#include "map/occupancy_grid.hpp"

#include <cstdint>
#include <vector>

namespace skelgraph::plan {

// The map layer's grid, which the grid planner and the evaluation search.
using map_detail::CellBytes;
using map_detail::OccupancyGrid;

/// 3D octile distance (m) between two cells: the length of the shortest 26-connected path
/// with no obstacles, so an admissible and consistent heuristic for the grid.
double octileDistance(const std::array<std::size_t, 3>& a, const std::array<std::size_t, 3>& b,
                      double resolution);

/// A* with the octile heuristic. Per-cell state lives in a sparse set (a cell -> slot array
/// that is never cleared, and the slots of the current query), so a query costs memory and
/// time in the cells it visits, not in the grid's size. Keeps a reference to the grid.
///
/// With landmarks (addLandmarks), the heuristic is also at least |d(L, goal) - d(L, cell)|
/// for each landmark L (the triangle inequality; "ALT"), which in corridors and mazes is far
/// tighter than the octile distance: queries visit a fraction of the cells, for a one-off
/// Dijkstra per landmark and 4 bytes per cell and landmark. Paths stay exact shortest paths.
class GridAStar {
 public:
  explicit GridAStar(const OccupancyGrid& grid);

  /// Picks `count` landmarks among the free cells reachable from `seed` (a free cell), each
  /// as far as possible from the ones before (the first: from the seed), and stores their
  /// distances to every cell. Replaces any landmarks set before; count 0 removes them.
  void addLandmarks(std::size_t seed, std::size_t count);
  /// Searches (landmarks included) step only onto cells whose byte is set in `cells` (one
  /// per grid cell; it must outlive the searches); null: every free cell.
  void restrictTo(const CellBytes* cells) { allowed_ = cells; }
  std::size_t landmarkCount() const { return landmarks_; }

  /// Shortest path between two free cells; false if there is none. The path (from first)
  /// is then in path(), its length (m) in `length`.
  bool run(std::size_t from, std::size_t to, double& length);
  const std::vector<std::size_t>& path() const { return path_; }

  /// Cells the last run visited (pushed onto the open list at least once).
  std::size_t visitedCount() const { return nodes_.size(); }

 private:
  struct Node {
    std::uint32_t cell;    // the grid has fewer than 2^32 cells
    std::uint32_t parent;  // slot
    double g;
    double h;  // heuristic: an entry of the node is current when its f is g + h
  };
  // Open-list entry: f, then g as a float for the tie-break only (deeper first), so that an
  // entry takes 16 bytes. The heap is 4-ary: half the depth of a binary one, and the four
  // children of a node share a cache line.
  struct Entry {
    double f;
    float g;
    std::uint32_t slot;
  };
  static bool before(const Entry& a, const Entry& b) {
    return a.f < b.f || (a.f == b.f && a.g > b.g);
  }
  void push(const Entry& e);
  Entry pop();
  std::uint32_t slotOf(std::size_t cell) const {
    const std::uint32_t s = slot_[cell];
    return s < nodes_.size() && nodes_[s].cell == cell ? s : kNone;
  }
  static constexpr std::uint32_t kNone = 0xffffffffu;

  // Least costs from `source` to every cell (infinity where unreachable).
  void dijkstra(std::size_t source, std::vector<double>& dist);
  double landmarkBound(std::size_t cell, std::size_t goal) const;

  const OccupancyGrid* grid_;
  const CellBytes* allowed_ = nullptr;
  std::size_t landmarks_ = 0;
  std::vector<float> landmark_distance_;  // cell-major: landmarks_ floats per cell
  double landmark_slack_ = 0;             // covers the floats' rounding
  std::vector<std::uint32_t> slot_;       // allocated at the first run
  std::vector<Node> nodes_;
  std::vector<Entry> heap_;
  std::vector<std::size_t> path_;
};

}  // namespace skelgraph::plan
