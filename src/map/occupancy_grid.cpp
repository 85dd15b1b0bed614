#include "map/occupancy_grid.hpp"

#include "plan/format.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

namespace skelgraph::plan {

double OccupancyGrid::cellsFor(const Aabb& bounds, double resolution) {
  double cells = 1;
  for (int a = 0; a < 3; ++a)
    cells *= std::max(1.0, std::ceil(bounds.extent()[a] / resolution - 1e-9));
  return cells;
}

void OccupancyGrid::checkMemory(const std::string& what, const Aabb& bounds, double resolution,
                                std::size_t bytes_per_cell, std::size_t memory_limit_bytes) {
  const double cells = cellsFor(bounds, resolution);
  const double bytes = cells * double(bytes_per_cell);
  // Beyond 2^63 bytes the exact figure does not matter; it must only not wrap around.
  const std::size_t needed = bytes < 9.2e18 ? std::size_t(bytes) : std::size_t(9.2e18);
  if (needed <= memory_limit_bytes) return;
  std::ostringstream dims;
  dims << std::setprecision(15);
  for (int a = 0; a < 3; ++a) {
    dims << (a == 0 ? "" : " x ")
         << std::max(1.0, std::ceil(bounds.extent()[a] / resolution - 1e-9));
  }
  checkMemoryLimit(what + " of " + dims.str() + " cells at " + formatMetres(resolution) + " (" +
                       std::to_string(bytes_per_cell) + " bytes per cell)",
                   needed, memory_limit_bytes);
}

OccupancyGrid::OccupancyGrid(const DistanceMap& map, const Aabb& bounds, double resolution,
                             double margin, std::size_t max_cells, std::size_t memory_limit_bytes,
                             std::size_t bytes_per_cell)
    : bounds_(bounds), resolution_(resolution), margin_(margin) {
  if (!bounds.min.allFinite() || !bounds.max.allFinite() || !bounds.isValid()) {
    throw std::invalid_argument("occupancy grid: bounds " + formatPoint(bounds.min) + " - " +
                                formatPoint(bounds.max) + " are not a valid box");
  }
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("occupancy grid: resolution must be > 0, got " +
                                std::to_string(resolution));
  }
  if (!(margin >= 0) || !std::isfinite(margin)) {
    throw std::invalid_argument("occupancy grid: margin must be >= 0, got " +
                                std::to_string(margin));
  }
  const double cells = cellsFor(bounds, resolution);
  for (int a = 0; a < 3; ++a) {
    const double n = std::max(1.0, std::ceil(bounds.extent()[a] / resolution - 1e-9));
    dims_[std::size_t(a)] = n < 1e12 ? std::size_t(n) : 0;
  }
  // Ids of visited cells are 32-bit in the search, hence the second bound.
  if (cells > double(max_cells) || cells >= 4294967295.0) {
    throw std::invalid_argument(
        "occupancy grid of " + std::to_string(dims_[0]) + " x " + std::to_string(dims_[1]) + " x " +
        std::to_string(dims_[2]) + " cells at resolution " + formatMetres(resolution) +
        " exceeds the limit of " + std::to_string(max_cells) + " cells; use a coarser resolution");
  }
  checkMemory("occupancy grid", bounds, resolution, bytes_per_cell, memory_limit_bytes);
  buildMoves();
  computeOccupancy(map);
}

void OccupancyGrid::buildMoves() {
  std::size_t i = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        Move& m = moves_[i++];
        m.delta = {dx, dy, dz};
        const auto linear = [&](int x, int y, int z) {
          return std::ptrdiff_t(x) +
                 std::ptrdiff_t(dims_[0]) * (std::ptrdiff_t(y) + std::ptrdiff_t(dims_[1]) * z);
        };
        m.offset = linear(dx, dy, dz);
        m.length = resolution_ * std::sqrt(double(dx * dx + dy * dy + dz * dz));
        // The cells passed between are the partial moves: every non-empty proper subset of
        // the move's non-zero components.
        m.side_count = 0;
        for (int mask = 1; mask < 7; ++mask) {
          const int sx = (mask & 1) ? dx : 0;
          const int sy = (mask & 2) ? dy : 0;
          const int sz = (mask & 4) ? dz : 0;
          const bool proper = (sx != dx || sy != dy || sz != dz);
          const bool distinct_nonzero = ((mask & 1) == 0 || dx != 0) &&
                                        ((mask & 2) == 0 || dy != 0) &&
                                        ((mask & 4) == 0 || dz != 0);
          if (proper && distinct_nonzero) m.sides[m.side_count++] = linear(sx, sy, sz);
        }
      }
    }
  }
}

void OccupancyGrid::computeOccupancy(const DistanceMap& map) {
  Lattice lattice;
  lattice.origin = bounds_.min + Vec3::Constant(0.5 * resolution_);
  lattice.spacing = resolution_;
  lattice.dims = dims_;
  map.classifyLattice(lattice, margin_, free_);
  free_count_ = std::size_t(std::count(free_.begin(), free_.end(), std::uint8_t{1}));
}

std::optional<std::size_t> OccupancyGrid::cellOf(const Vec3& p) const {
  std::array<std::size_t, 3> c{};
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor((p[a] - bounds_.min[a]) / resolution_);
    if (!(f >= 0)) return std::nullopt;
    auto i = std::size_t(std::min(f, 1e15));
    // A point exactly on bounds.max belongs to the last cell.
    if (i >= dims_[std::size_t(a)]) {
      if (p[a] > bounds_.max[a]) return std::nullopt;
      i = dims_[std::size_t(a)] - 1;
    }
    c[std::size_t(a)] = i;
  }
  return index(c[0], c[1], c[2]);
}

Vec3 OccupancyGrid::center(std::size_t cell) const {
  const auto c = coords(cell);
  return bounds_.min +
         resolution_ * Vec3(double(c[0]) + 0.5, double(c[1]) + 0.5, double(c[2]) + 0.5);
}

}  // namespace skelgraph::plan
