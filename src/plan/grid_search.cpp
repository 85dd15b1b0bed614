#include "plan/grid_search.hpp"

#include <algorithm>
#include <cmath>

namespace skelgraph::plan {

double octileDistance(const std::array<std::size_t, 3>& a, const std::array<std::size_t, 3>& b,
                      double resolution) {
  std::array<double, 3> d{};
  for (std::size_t i = 0; i < 3; ++i)
    d[i] = a[i] > b[i] ? double(a[i] - b[i]) : double(b[i] - a[i]);
  std::sort(d.begin(), d.end());
  // d[0] steps along all three axes, d[1] - d[0] along two, the rest along one.
  static const double kSqrt2 = std::sqrt(2.0);
  static const double kSqrt3 = std::sqrt(3.0);
  return resolution * (kSqrt3 * d[0] + kSqrt2 * (d[1] - d[0]) + (d[2] - d[1]));
}

GridAStar::GridAStar(const OccupancyGrid& grid) : grid_(&grid) {}

bool GridAStar::run(std::size_t from, std::size_t to, double& length) {
  std::vector<std::size_t>& cells = path_;
  cells.clear();
  length = 0;
  if (slot_.empty()) slot_.assign(grid_->cellCount(), kNone);
  nodes_.clear();
  heap_.clear();
  const auto goal = grid_->coords(to);
  const double resolution = grid_->resolution();
  const auto later = [](const Entry& a, const Entry& b) {
    // Min-heap on f; among equal f the deeper entry first, which settles ties far sooner.
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  };
  const auto open = [&](std::size_t cell, const std::array<std::size_t, 3>& c, double g,
                        std::uint32_t parent) {
    std::uint32_t s = slotOf(cell);
    if (s == kNone) {
      s = std::uint32_t(nodes_.size());
      slot_[cell] = s;
      nodes_.push_back(Node{cell, g, parent});
    } else if (g < nodes_[s].g) {
      nodes_[s].g = g;
      nodes_[s].parent = parent;
    } else {
      return;
    }
    heap_.push_back(Entry{g + octileDistance(c, goal, resolution), g, s});
    std::push_heap(heap_.begin(), heap_.end(), later);
  };

  open(from, grid_->coords(from), 0, kNone);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Entry top = heap_.back();
    heap_.pop_back();
    if (top.g > nodes_[top.slot].g) continue;  // superseded by a cheaper entry
    const std::size_t cell = nodes_[top.slot].cell;
    if (cell == to) {
      length = top.g;
      for (std::uint32_t s = top.slot; s != kNone; s = nodes_[s].parent) {
        cells.push_back(nodes_[s].cell);
      }
      std::reverse(cells.begin(), cells.end());
      return true;
    }
    grid_->forEachStep(
        cell, [&](std::size_t next, double step, const std::array<std::size_t, 3>& next_coords) {
          open(next, next_coords, top.g + step, top.slot);
        });
  }
  return false;
}

}  // namespace skelgraph::plan
