#include "plan/grid_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

void GridAStar::dijkstra(std::size_t source, std::vector<double>& dist) {
  dist.assign(grid_->cellCount(), std::numeric_limits<double>::infinity());
  heap_.clear();
  // Entries carry the cell (not a slot) here; f is the distance.
  dist[source] = 0;
  push(Entry{0, 0, std::uint32_t(source)});
  while (!heap_.empty()) {
    const Entry top = pop();
    if (top.f > dist[top.slot]) continue;
    const double g = top.f;
    grid_->forEachStep(top.slot, [&](std::size_t next, double step, const auto&) {
      if (allowed_ != nullptr && (*allowed_)[next] == 0) return;
      const double d = g + step;
      if (d < dist[next]) {
        dist[next] = d;
        push(Entry{d, float(d), std::uint32_t(next)});
      }
    });
  }
}

void GridAStar::addLandmarks(std::size_t seed, std::size_t count) {
  landmarks_ = 0;
  landmark_distance_.clear();
  landmark_slack_ = 0;
  if (count == 0 || seed >= grid_->cellCount() || !grid_->isFree(seed)) return;
  const std::size_t cells = grid_->cellCount();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist;
  std::vector<double> nearest(cells, inf);  // to the landmarks so far (the seed at first)
  dijkstra(seed, dist);
  nearest = dist;
  landmark_distance_.assign(cells * count, std::numeric_limits<float>::infinity());
  double largest = 0;
  for (std::size_t k = 0; k < count; ++k) {
    // The reachable cell farthest from the landmarks chosen so far.
    std::size_t pick = seed;
    double best = -1;
    for (std::size_t c = 0; c < cells; ++c) {
      if (nearest[c] < inf && nearest[c] > best) {
        best = nearest[c];
        pick = c;
      }
    }
    dijkstra(pick, dist);
    for (std::size_t c = 0; c < cells; ++c) {
      landmark_distance_[c * count + k] = float(dist[c]);
      if (dist[c] < inf) largest = std::max(largest, dist[c]);
      nearest[c] = k == 0 ? dist[c] : std::min(nearest[c], dist[c]);
    }
  }
  landmarks_ = count;
  // A float is within 2^-24 of the double it rounds, the double within 1e-12 or so of the
  // true sum: a bound lowered by 1e-6 of the largest distance stays below the true distance.
  landmark_slack_ = 1e-6 * largest;
}

double GridAStar::landmarkBound(std::size_t cell, std::size_t goal) const {
  const float* a = landmark_distance_.data() + cell * landmarks_;
  const float* b = landmark_distance_.data() + goal * landmarks_;
  double best = 0;
  for (std::size_t k = 0; k < landmarks_; ++k) {
    const bool fa = a[k] < std::numeric_limits<float>::infinity();
    const bool fb = b[k] < std::numeric_limits<float>::infinity();
    // A landmark that reaches one but not the other: they are in different components.
    if (fa != fb) return std::numeric_limits<double>::infinity();
    if (fa) best = std::max(best, std::abs(double(a[k]) - double(b[k])));
  }
  return std::max(0.0, best - landmark_slack_);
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
      double h = octileDistance(c, goal, resolution);
      if (landmarks_ > 0) h = std::max(h, landmarkBound(cell, to));
      if (!(h < std::numeric_limits<double>::infinity())) return;  // cannot reach the goal
      s = std::uint32_t(nodes_.size());
      slot_[cell] = s;
      nodes_.push_back(Node{std::uint32_t(cell), parent, g, h});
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
          if (allowed_ != nullptr && (*allowed_)[next] == 0) return;
          open(next, next_coords, g + step, top.slot);
        });
  }
  return false;
}

}  // namespace skelgraph::plan
