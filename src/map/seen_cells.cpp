// Ours: the cells a sensor saw free. Rays are walked cell by cell (the cells a segment passes
// through, in order: at each step into the neighbour across the nearest cell face).

#include "map/seen_cells.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace skelgraph::map_detail {

namespace {

void setBit(std::vector<std::uint64_t>& bits, std::size_t cell, std::vector<std::size_t>& newly) {
  std::uint64_t& word = bits[cell >> 6];
  const std::uint64_t bit = std::uint64_t(1) << (cell & 63);
  if (word & bit) return;
  word |= bit;
  newly.push_back(cell);
}

// The part t0..t1 of a + t (b - a), t in [0, 1], inside the box lo..hi; false if none.
bool clipToBox(const Vec3& a, const Vec3& d, const Vec3& lo, const Vec3& hi, double& t0,
               double& t1) {
  t0 = 0;
  t1 = 1;
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] == 0) {
      if (a[axis] < lo[axis] || a[axis] > hi[axis]) return false;
      continue;
    }
    double enter = (lo[axis] - a[axis]) / d[axis], leave = (hi[axis] - a[axis]) / d[axis];
    if (enter > leave) std::swap(enter, leave);
    t0 = std::max(t0, enter);
    t1 = std::min(t1, leave);
    if (t0 > t1) return false;
  }
  return true;
}

// Calls visit(cell) for each cell of the grid the segment a-b passes through, in order from
// a, until visit returns false; returns whether it never did.
template <class Visit>
bool forEachCellOnSegment(const OccupancyGrid& grid, const Vec3& a, const Vec3& b, Visit&& visit) {
  const auto& dims = grid.dims();
  const double r = grid.resolution();
  const Vec3 lo = grid.bounds().min;
  const Vec3 hi = lo + r * Vec3(double(dims[0]), double(dims[1]), double(dims[2]));
  const Vec3 d = b - a;
  double t0 = 0, t1 = 1;
  if (!clipToBox(a, d, lo, hi, t0, t1)) return true;
  const Vec3 entry = a + t0 * d;
  std::array<std::ptrdiff_t, 3> c{}, step{};
  std::array<double, 3> next{}, delta{};
  for (std::size_t i = 0; i < 3; ++i) {
    const int axis = int(i);
    const double f = std::floor((entry[axis] - lo[axis]) / r);
    c[i] = std::clamp<std::ptrdiff_t>(std::ptrdiff_t(f), 0, std::ptrdiff_t(dims[i]) - 1);
    if (d[axis] > 0) {
      step[i] = 1;
      next[i] = (lo[axis] + double(c[i] + 1) * r - a[axis]) / d[axis];
      delta[i] = r / d[axis];
    } else if (d[axis] < 0) {
      step[i] = -1;
      next[i] = (lo[axis] + double(c[i]) * r - a[axis]) / d[axis];
      delta[i] = -r / d[axis];
    } else {
      next[i] = delta[i] = std::numeric_limits<double>::infinity();
    }
  }
  for (;;) {
    if (!visit(grid.index(std::size_t(c[0]), std::size_t(c[1]), std::size_t(c[2])))) return false;
    const std::size_t axis =
        next[0] <= next[1] ? (next[0] <= next[2] ? 0 : 2) : (next[1] <= next[2] ? 1 : 2);
    if (next[axis] > t1) return true;
    c[axis] += step[axis];
    if (c[axis] < 0 || c[axis] >= std::ptrdiff_t(dims[axis])) return true;
    next[axis] += delta[axis];
  }
}

void walkRay(const OccupancyGrid& grid, const Vec3& a, const Vec3& b,
             std::vector<std::uint64_t>& bits, std::vector<std::size_t>& newly) {
  const auto end = grid.cellOf(b);
  forEachCellOnSegment(grid, a, b, [&](std::size_t cell) {
    if (end && cell == *end) return false;
    setBit(bits, cell, newly);
    return true;
  });
}

}  // namespace

void markSeenAlongRays(const OccupancyGrid& grid, const Vec3& sensor, const std::vector<Vec3>& ends,
                       std::vector<std::uint64_t>& bits, std::vector<std::size_t>& newly) {
  const double r = grid.resolution();
  const Vec3& lo = grid.bounds().min;
  // The end's cell of an unbounded lattice (ends may lie beyond the grid): 21 bits an axis.
  const auto key = [&](const Vec3& p) {
    constexpr double kFar = 1e15;  // an int64 holds it
    constexpr std::uint64_t kMask = (std::uint64_t(1) << 21) - 1;
    std::uint64_t k = 0;
    for (int axis = 0; axis < 3; ++axis)
      k |= (std::uint64_t(
                std::int64_t(std::clamp(std::floor((p[axis] - lo[axis]) / r), -kFar, kFar))) &
            kMask)
           << (21 * axis);
    return k;
  };
  std::unordered_set<std::uint64_t> walked;
  walked.reserve(ends.size());
  for (const Vec3& end : ends) {
    if (!end.allFinite() || !walked.insert(key(end)).second) continue;
    walkRay(grid, sensor, end, bits, newly);
  }
}

void markSeenInBoxes(const OccupancyGrid& grid, const std::vector<Aabb>& boxes,
                     std::vector<std::uint64_t>& bits, std::vector<std::size_t>& newly) {
  const auto& dims = grid.dims();
  const double r = grid.resolution();
  const Vec3& lo = grid.bounds().min;
  for (const Aabb& box : boxes) {
    // Cell i's centre lo + (i + 1/2) r lies in [min, max] for i from ceil((min - lo)/r - 1/2)
    // to floor((max - lo)/r - 1/2).
    std::array<std::size_t, 3> first{}, last{};
    bool empty = !box.min.allFinite() || !box.max.allFinite();
    for (std::size_t i = 0; i < 3 && !empty; ++i) {
      const int axis = int(i);
      const double a = std::ceil((box.min[axis] - lo[axis]) / r - 0.5);
      const double b = std::floor((box.max[axis] - lo[axis]) / r - 0.5);
      const double top = double(dims[i]) - 1;
      if (b < 0 || a > top || a > b) {
        empty = true;
        break;
      }
      first[i] = std::size_t(std::max(a, 0.0));
      last[i] = std::size_t(std::min(b, top));
    }
    if (empty) continue;
    for (std::size_t z = first[2]; z <= last[2]; ++z)
      for (std::size_t y = first[1]; y <= last[1]; ++y)
        for (std::size_t x = first[0]; x <= last[0]; ++x) setBit(bits, grid.index(x, y, z), newly);
  }
}

std::vector<std::uint64_t> cellsSeenBy(const OccupancyGrid& grid,
                                       const std::function<bool(const Vec3&)>& seen) {
  std::vector<std::uint64_t> bits((grid.cellCount() + 63) / 64, 0);
  for (std::size_t c = 0; c < grid.cellCount(); ++c)
    if (seen(grid.center(c))) bits[c >> 6] |= std::uint64_t(1) << (c & 63);
  return bits;
}

}  // namespace skelgraph::map_detail
