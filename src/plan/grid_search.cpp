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

void GridAStar::push(const Entry& e) {
  std::size_t i = heap_.size();
  heap_.push_back(e);
  while (i > 0) {
    const std::size_t parent = (i - 1) / 4;
    if (!before(e, heap_[parent])) break;
    heap_[i] = heap_[parent];
    i = parent;
  }
  heap_[i] = e;
}

GridAStar::Entry GridAStar::pop() {
  const Entry top = heap_.front();
  const Entry last = heap_.back();
  heap_.pop_back();
  const std::size_t n = heap_.size();
  if (n == 0) return top;
  std::size_t i = 0;
  for (;;) {
    const std::size_t first = 4 * i + 1;
    if (first >= n) break;
    std::size_t best = first;
    const std::size_t end = std::min(first + 4, n);
    for (std::size_t c = first + 1; c < end; ++c) {
      if (before(heap_[c], heap_[best])) best = c;
    }
    if (!before(heap_[best], last)) break;
    heap_[i] = heap_[best];
    i = best;
  }
  heap_[i] = last;
  return top;
}

bool GridAStar::run(std::size_t from, std::size_t to, double& length) {
  std::vector<std::size_t>& cells = path_;
  cells.clear();
  length = 0;
  if (slot_.empty()) slot_.assign(grid_->cellCount(), kNone);
  nodes_.clear();
  heap_.clear();
  const auto goal = grid_->coords(to);
  const double resolution = grid_->resolution();
  const auto open = [&](std::size_t cell, const std::array<std::size_t, 3>& c, double g,
                        std::uint32_t parent) {
    std::uint32_t s = slotOf(cell);
    if (s == kNone) {
      s = std::uint32_t(nodes_.size());
      slot_[cell] = s;
      nodes_.push_back(Node{std::uint32_t(cell), parent, g, octileDistance(c, goal, resolution)});
    } else if (g < nodes_[s].g) {
      nodes_[s].g = g;
      nodes_[s].parent = parent;
    } else {
      return;
    }
    push(Entry{g + nodes_[s].h, float(g), s});
  };

  open(from, grid_->coords(from), 0, kNone);
  while (!heap_.empty()) {
    const Entry top = pop();
    const Node& node = nodes_[top.slot];
    // Superseded by a cheaper entry: the node's g only decreases, its h stays.
    if (top.f > node.g + node.h) continue;
    const std::size_t cell = node.cell;
    const double g = node.g;
    if (cell == to) {
      length = g;
      for (std::uint32_t s = top.slot; s != kNone; s = nodes_[s].parent) {
        cells.push_back(nodes_[s].cell);
      }
      std::reverse(cells.begin(), cells.end());
      return true;
    }
    grid_->forEachStep(
        cell, [&](std::size_t next, double step, const std::array<std::size_t, 3>& next_coords) {
          open(next, next_coords, g + step, top.slot);
        });
  }
  return false;
}

}  // namespace skelgraph::plan
