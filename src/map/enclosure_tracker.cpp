#include "map/enclosure_tracker.hpp"

#include <algorithm>
#include <array>

namespace skelgraph::map_detail {

namespace {

struct Direction {
  std::array<int, 3> delta;
  bool horizontal;
};

std::array<Direction, kEnclosureDirections> latticeDirections() {
  std::array<Direction, kEnclosureDirections> out{};
  std::size_t k = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx != 0 || dy != 0 || dz != 0) out[k++] = Direction{{dx, dy, dz}, dz == 0};
  return out;
}

const std::array<Direction, kEnclosureDirections> kDirections = latticeDirections();

constexpr std::uint32_t horizontalBits() {
  std::uint32_t bits = 0;
  std::size_t k = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        if (dz == 0) bits |= std::uint32_t(1) << k;
        ++k;
      }
  return bits;
}

constexpr std::uint32_t kHorizontal = horizontalBits();

// The bits set in v. x86-64's baseline has no popcount instruction, so std::popcount is a
// library call there, and an update asks this of every cell whose blocked directions grow.
constexpr int bitCount(std::uint32_t v) {
  v = v - ((v >> 1) & 0x55555555u);
  v = (v & 0x33333333u) + ((v >> 2) & 0x33333333u);
  return int((((v + (v >> 4)) & 0x0f0f0f0fu) * 0x01010101u) >> 24);
}
static_assert(bitCount(0) == 0 && bitCount(0xffffffffu) == 32 && bitCount(0x80000001u) == 2);

}  // namespace

EnclosureTracker::EnclosureTracker(const OccupancyGrid& grid, int min_hits, EnclosureFaces faces)
    : min_hits_(std::min(min_hits, kEnclosureDirections)),
      min_horizontal_(std::min(kMinHorizontalHits, min_hits)),
      blocked_(grid.cellCount(), 0),
      inside_((grid.cellCount() + 63) / 64, 0) {
  const auto& dims = grid.dims();
  const auto n = [&](std::size_t a) { return std::ptrdiff_t(dims[a]); };
  for (std::size_t k = 0; k < kDirections.size(); ++k) {
    const auto [dx, dy, dz] = kDirections[k].delta;
    const bool x_side = dx > 0 ? faces.sides[1] : faces.sides[0];
    const bool y_side = dy > 0 ? faces.sides[3] : faces.sides[2];
    const bool z_side = dz > 0 ? faces.top : faces.bottom;
    const std::uint32_t bit = std::uint32_t(1) << k;
    // blocked(c) = occupied(c + d) or blocked(c + d): c + d is visited first.
    for (std::ptrdiff_t iz = 0; iz < n(2); ++iz) {
      const std::ptrdiff_t z = dz > 0 ? n(2) - 1 - iz : iz;
      for (std::ptrdiff_t iy = 0; iy < n(1); ++iy) {
        const std::ptrdiff_t y = dy > 0 ? n(1) - 1 - iy : iy;
        for (std::ptrdiff_t ix = 0; ix < n(0); ++ix) {
          const std::ptrdiff_t x = dx > 0 ? n(0) - 1 - ix : ix;
          const std::ptrdiff_t sx = x + dx, sy = y + dy, sz = z + dz;
          bool hit;
          // Out through the top, the bottom or a side (z first, then y, then x), as
          // enclosedCells takes it.
          if (sz < 0 || sz >= n(2)) {
            hit = z_side;
          } else if (sy < 0 || sy >= n(1)) {
            hit = y_side;
          } else if (sx < 0 || sx >= n(0)) {
            hit = x_side;
          } else {
            const std::size_t s = grid.index(std::size_t(sx), std::size_t(sy), std::size_t(sz));
            hit = !grid.isFree(s) || (blocked_[s] & bit) != 0;
          }
          if (hit) blocked_[grid.index(std::size_t(x), std::size_t(y), std::size_t(z))] |= bit;
        }
      }
    }
  }
  for (std::size_t c = 0; c < grid.cellCount(); ++c)
    if (enclosed(grid, c)) inside_[c >> 6] |= std::uint64_t(1) << (c & 63);
}

bool EnclosureTracker::enclosed(const OccupancyGrid& grid, std::size_t cell) const {
  const std::uint32_t b = blocked_[cell];
  return grid.isFree(cell) && bitCount(b) >= min_hits_ &&
         bitCount(b & kHorizontal) >= min_horizontal_;
}

std::vector<std::size_t> EnclosureTracker::occupied(const OccupancyGrid& grid,
                                                    const std::vector<std::size_t>& cells) {
  const auto& dims = grid.dims();
  const auto nx = std::ptrdiff_t(dims[0]), ny = std::ptrdiff_t(dims[1]),
             nz = std::ptrdiff_t(dims[2]);
  std::vector<std::size_t> entered;
  for (const std::size_t c : cells) inside_[c >> 6] &= ~(std::uint64_t(1) << (c & 63));
  for (const std::size_t c : cells) {
    const auto at = grid.coords(c);
    for (std::size_t k = 0; k < kDirections.size(); ++k) {
      const auto [dx, dy, dz] = kDirections[k].delta;
      const std::uint32_t bit = std::uint32_t(1) << k;
      const std::ptrdiff_t step = dx + nx * (dy + ny * dz);
      std::ptrdiff_t x = std::ptrdiff_t(at[0]) - dx, y = std::ptrdiff_t(at[1]) - dy,
                     z = std::ptrdiff_t(at[2]) - dz;
      std::ptrdiff_t b = std::ptrdiff_t(c) - step;
      while (x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz) {
        std::uint32_t& mask = blocked_[std::size_t(b)];
        if ((mask & bit) != 0) break;
        mask |= bit;
        // Directions are only ever added, so a cell enters once, when its count first
        // reaches the thresholds.
        const std::size_t cell = std::size_t(b);
        const std::uint64_t in_bit = std::uint64_t(1) << (cell & 63);
        if ((inside_[cell >> 6] & in_bit) == 0 && enclosed(grid, cell)) {
          inside_[cell >> 6] |= in_bit;
          entered.push_back(cell);
        }
        x -= dx;
        y -= dy;
        z -= dz;
        b -= step;
      }
    }
  }
  std::sort(entered.begin(), entered.end());
  return entered;
}

}  // namespace skelgraph::map_detail
