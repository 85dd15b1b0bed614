#include "map/enclosure.hpp"

#include "map/cell_bits.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

namespace skelgraph::map_detail {

namespace {

using Words = std::vector<std::uint64_t>;

// n (1..64) bits of `v` from bit `pos` on, in the low bits.
std::uint64_t readBits(const Words& v, std::size_t pos, std::size_t n) {
  const std::size_t w = pos >> 6, s = pos & 63;
  std::uint64_t bits = v[w] >> s;
  if (s != 0 && w + 1 < v.size()) bits |= v[w + 1] << (64 - s);
  return n == 64 ? bits : bits & ((std::uint64_t(1) << n) - 1);
}

// ORs the low n (1..64) bits of `bits` into `v` from bit `pos` on.
void orBits(Words& v, std::size_t pos, std::uint64_t bits, std::size_t n) {
  if (n < 64) bits &= (std::uint64_t(1) << n) - 1;
  const std::size_t w = pos >> 6, s = pos & 63;
  v[w] |= bits << s;
  if (s != 0 && s + n > 64) v[w + 1] |= bits >> (64 - s);
}

// The grid's cells row by row (a row: the nx cells of one y and z), each row padded to whole
// words, so that a row shifted by one cell is a shift of its words.
class RowBits {
 public:
  RowBits(std::size_t nx, std::size_t rows) : words_per_row_((nx + 63) / 64), nx_(nx) {
    bits_.assign(rows * words_per_row_, 0);
  }
  std::uint64_t* row(std::size_t r) { return bits_.data() + r * words_per_row_; }
  const std::uint64_t* row(std::size_t r) const { return bits_.data() + r * words_per_row_; }
  std::size_t wordsPerRow() const { return words_per_row_; }
  std::size_t nx() const { return nx_; }
  /// The valid bits of word w of a row (the last word's padding is clear).
  std::uint64_t validMask(std::size_t w) const {
    const std::size_t used = std::min<std::size_t>(64, nx_ - 64 * w);
    return used == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << used) - 1;
  }
  Words& words() { return bits_; }
  const Words& words() const { return bits_; }

 private:
  std::size_t words_per_row_;
  std::size_t nx_;
  Words bits_;
};

// out[x] = in[x + dx] for dx in {-1, 0, 1}; the cell beyond the row's end reads as `beyond`.
void shiftRow(const std::uint64_t* in, std::uint64_t* out, std::size_t words, int dx, bool beyond,
              const RowBits& layout) {
  const std::size_t nx = layout.nx();
  for (std::size_t w = 0; w < words; ++w) {
    std::uint64_t v = in[w];
    if (dx > 0) {
      v = (v >> 1) | (w + 1 < words ? in[w + 1] << 63 : 0);
    } else if (dx < 0) {
      v = (v << 1) | (w > 0 ? in[w - 1] >> 63 : 0);
    }
    out[w] = v & layout.validMask(w);
  }
  if (beyond && dx > 0) out[(nx - 1) / 64] |= std::uint64_t(1) << ((nx - 1) % 64);
  if (beyond && dx < 0) out[0] |= 1;
}

// Adds one bit per cell to a counter kept as five bit planes (26 directions fit in 5 bits).
void addToCounter(std::array<Words, 5>& planes, const Words& bits) {
  for (std::size_t i = 0; i < bits.size(); ++i) {
    std::uint64_t carry = bits[i];
    for (auto& plane : planes) {
      if (carry == 0) break;
      const std::uint64_t next = plane[i] & carry;
      plane[i] ^= carry;
      carry = next;
    }
  }
}

// Bits of the cells whose counter is at least k (0 <= k < 32).
std::uint64_t atLeast(const std::array<Words, 5>& planes, std::size_t i, int k) {
  std::uint64_t greater = 0, equal = ~std::uint64_t(0);
  for (int b = 4; b >= 0; --b) {
    const std::uint64_t c = planes[std::size_t(b)][i];
    if ((k >> b) & 1) {
      equal &= c;
    } else {
      greater |= equal & c;
      equal &= ~c;
    }
  }
  return greater | equal;
}

}  // namespace

std::array<bool, 4> EnclosureFaces::cutSides(const Aabb& bounds, const Aabb& map_extent,
                                             double tolerance) {
  return {bounds.min.x() > map_extent.min.x() + tolerance,
          bounds.max.x() < map_extent.max.x() - tolerance,
          bounds.min.y() > map_extent.min.y() + tolerance,
          bounds.max.y() < map_extent.max.y() - tolerance};
}

EnclosureFaces EnclosureFaces::ofBuild(const Aabb& bounds, bool artificial_floor,
                                       const std::optional<Aabb>& map_extent, double tolerance) {
  EnclosureFaces faces{true, artificial_floor, {}};
  if (map_extent) {
    faces.sides = cutSides(bounds, *map_extent, tolerance);
    faces.bottom = faces.bottom || bounds.min.z() > map_extent->min.z() + tolerance;
  }
  return faces;
}

Aabb pastCuts(const Aabb& bounds, const Aabb& map_extent, const EnclosureFaces& faces, double reach,
              double tolerance, const std::optional<Aabb>& answered) {
  Aabb out = bounds;
  for (int a = 0; a < 2; ++a) {
    const auto axis = std::size_t(a);
    double low = std::max(map_extent.min[a], bounds.min[a] - reach);
    double high = std::min(map_extent.max[a], bounds.max[a] + reach);
    if (answered) {
      low = std::max(low, answered->min[a]);
      high = std::min(high, answered->max[a]);
    }
    if (faces.sides[2 * axis]) out.min[a] = std::min(bounds.min[a], low);
    if (faces.sides[2 * axis + 1]) out.max[a] = std::max(bounds.max[a], high);
  }
  if (bounds.max.z() > map_extent.max.z() + tolerance) out.max.z() = map_extent.max.z() + tolerance;
  return out;
}

std::vector<std::uint64_t> enclosedCellsPastCuts(const DistanceMap& obstacles,
                                                 const OccupancyGrid& grid, int min_hits,
                                                 EnclosureFaces faces, const Aabb& beyond,
                                                 std::size_t max_cells,
                                                 std::size_t memory_limit_bytes) {
  const auto& sides = faces.sides;
  const Aabb& own = grid.bounds();
  const bool lower_top = beyond.max.z() < own.max.z();
  if ((std::none_of(sides.begin(), sides.end(), [](bool s) { return s; }) && !lower_top) ||
      min_hits <= 0)
    return enclosedCells(grid, min_hits, faces);
  // Whole cells past each cut side (and up to the lower top), so that the grown grid's cells
  // are this grid's.
  const double r = grid.resolution();
  Aabb grown = own;
  if (lower_top)
    grown.max.z() = own.min.z() + std::max(1.0, std::ceil((beyond.max.z() - own.min.z()) / r)) * r;
  for (std::size_t axis = 0; axis < 2; ++axis) {
    const auto a = int(axis);
    const double top = own.min[a] + double(grid.dims()[axis]) * r;
    if (sides[2 * axis])
      grown.min[a] -= std::max(0.0, std::ceil((own.min[a] - beyond.min[a]) / r)) * r;
    if (sides[2 * axis + 1])
      grown.max[a] = top + std::max(0.0, std::ceil((beyond.max[a] - top) / r)) * r;
  }
  // The enclosure's own bit planes: two bytes a cell are ample. Named, as the user never
  // asked for this grid.
  const std::size_t bytes_per_cell = OccupancyGrid::kOwnBytesPerCell + 2;
  OccupancyGrid::checkMemory(
      "the inside test's grid around the bounds (past a cut side or up to the map's top)", grown, r,
      bytes_per_cell, memory_limit_bytes);
  const OccupancyGrid wide(obstacles, grown, r, grid.margin(), max_cells, memory_limit_bytes,
                           bytes_per_cell);
  EnclosureFaces open_sides = faces;
  open_sides.sides = {};
  const std::vector<std::uint64_t> wide_bits = enclosedCells(wide, min_hits, open_sides);
  // Row by row: a row of this grid is a run of one row of the grown grid (checked at both
  // ends; cell by cell where rounding made it not so).
  std::vector<std::uint64_t> out = grid.freeBits();
  const auto& dims = grid.dims();
  for (std::size_t z = 0; z < dims[2]; ++z)
    for (std::size_t y = 0; y < dims[1]; ++y) {
      const std::size_t first = grid.index(0, y, z), last = first + dims[0] - 1;
      const auto from = wide.cellOf(grid.center(first)), to = wide.cellOf(grid.center(last));
      const bool run = from && to && *to == *from + dims[0] - 1;
      for (std::size_t x = 0; x < dims[0]; x += 64) {
        const std::size_t count = std::min<std::size_t>(64, dims[0] - x);
        std::uint64_t in = 0;
        if (run) {
          in = cellBitsAt(wide_bits, *from + x, count);
        } else {
          for (std::size_t i = 0; i < count; ++i)
            if (testPointBit(wide, wide_bits, grid.center(first + x + i)))
              in |= std::uint64_t(1) << i;
        }
        clearCellBits(out, first + x, count, ~in);
      }
    }
  return out;
}

std::vector<std::uint64_t> enclosedCellsOfBuild(const DistanceMap& obstacles,
                                                const OccupancyGrid& grid, int min_hits,
                                                bool artificial_floor,
                                                const std::optional<Aabb>& map_extent, double reach,
                                                std::size_t max_cells,
                                                std::size_t memory_limit_bytes) {
  const Aabb& bounds = grid.bounds();
  const EnclosureFaces faces =
      EnclosureFaces::ofBuild(bounds, artificial_floor, map_extent, grid.margin());
  if (!map_extent) return enclosedCells(grid, min_hits, faces);
  const Aabb beyond =
      pastCuts(bounds, *map_extent, faces, reach, grid.margin(), obstacles.region());
  return enclosedCellsPastCuts(obstacles, grid, min_hits, faces, beyond, max_cells,
                               memory_limit_bytes);
}

bool nearPointBit(const OccupancyGrid& grid, const std::vector<std::uint64_t>& bits,
                  const Vec3& p) {
  const auto cell = grid.cellOf(p);
  if (!cell) return false;
  const auto& dims = grid.dims();
  const auto c = grid.coords(*cell);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const std::array<std::ptrdiff_t, 3> n{std::ptrdiff_t(c[0]) + dx, std::ptrdiff_t(c[1]) + dy,
                                              std::ptrdiff_t(c[2]) + dz};
        bool in_grid = true;
        for (std::size_t a = 0; a < 3; ++a)
          in_grid = in_grid && n[a] >= 0 && n[a] < std::ptrdiff_t(dims[a]);
        if (in_grid &&
            testCellBit(bits, grid.index(std::size_t(n[0]), std::size_t(n[1]), std::size_t(n[2]))))
          return true;
      }
  return false;
}

bool segmentNearBits(const OccupancyGrid& grid, const std::vector<std::uint64_t>& bits,
                     const Vec3& a, const Vec3& b) {
  const double length = (b - a).norm();
  const auto steps = std::size_t(std::ceil(length / (0.5 * grid.resolution())));
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = steps == 0 ? 0.0 : double(k) / double(steps);
    if (!nearPointBit(grid, bits, a + t * (b - a))) return false;
  }
  return true;
}

int enclosureHitsFor(double fraction) {
  if (!(fraction > 0)) return 0;
  return std::min(kEnclosureDirections,
                  int(std::ceil(fraction * double(kEnclosureDirections) - 1e-9)));
}

std::vector<std::uint64_t> enclosedCells(const OccupancyGrid& grid, int min_hits,
                                         EnclosureFaces faces) {
  if (min_hits <= 0) return grid.freeBits();
  const auto& dims = grid.dims();
  const std::size_t nx = dims[0], ny = dims[1], nz = dims[2];
  const std::size_t rows = ny * nz;
  if (min_hits > kEnclosureDirections) return Words((grid.cellCount() + 63) / 64, 0);
  const int min_horizontal = std::min(kMinHorizontalHits, min_hits);

  // Free cells, and blocked ones (not free), row-aligned.
  const Words free_cells = grid.freeBits();
  RowBits free_rows(nx, rows), blocked(nx, rows);
  const std::size_t wpr = free_rows.wordsPerRow();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t w = 0; w < wpr; ++w) {
      const std::size_t n = std::min<std::size_t>(64, nx - 64 * w);
      const std::uint64_t f = readBits(free_cells, r * nx + 64 * w, n);
      free_rows.row(r)[w] = f;
      blocked.row(r)[w] = ~f & free_rows.validMask(w);
    }
  }

  std::array<Words, 5> count, horizontal;
  for (auto& plane : count) plane.assign(free_rows.words().size(), 0);
  for (auto& plane : horizontal) plane.assign(free_rows.words().size(), 0);
  RowBits hit(nx, rows);
  std::vector<std::uint64_t> source(wpr), all(wpr);
  for (std::size_t k = 0; k < wpr; ++k) all[k] = hit.validMask(k);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const bool x_side = dx > 0 ? faces.sides[1] : faces.sides[0];
        const bool y_side = dy > 0 ? faces.sides[3] : faces.sides[2];
        const bool z_side = dz > 0 ? faces.top : faces.bottom;
        // hit(c) = blocked(c + d) or hit(c + d): the cells along d from c meet a blocked one
        // (or d leaves through a blocking face). Rows in the order that finishes row
        // (y + dy, z + dz) before row (y, z).
        std::fill(hit.words().begin(), hit.words().end(), 0);
        for (std::size_t iz = 0; iz < nz; ++iz) {
          const std::size_t z = dz > 0 ? nz - 1 - iz : iz;
          const std::ptrdiff_t sz = std::ptrdiff_t(z) + dz;
          for (std::size_t iy = 0; iy < ny; ++iy) {
            const std::size_t y = dy > 0 ? ny - 1 - iy : iy;
            const std::ptrdiff_t sy = std::ptrdiff_t(y) + dy;
            std::uint64_t* out = hit.row(y + ny * z);
            const bool out_z = sz < 0 || sz >= std::ptrdiff_t(nz);
            const bool out_y = sy < 0 || sy >= std::ptrdiff_t(ny);
            if (out_z || out_y) {
              // Out through the top, the bottom or a side (z first): blocked there or not.
              if (out_z ? z_side : y_side) std::copy(all.begin(), all.end(), out);
              continue;
            }
            const std::size_t from = std::size_t(sy) + ny * std::size_t(sz);
            const std::uint64_t* b = blocked.row(from);
            if (dy == 0 && dz == 0) {
              // Along x within the row: before the last blocked cell (dx = +1), or after the
              // first (dx = -1); everything, where the side it leaves through blocks.
              if (x_side) {
                std::copy(all.begin(), all.end(), out);
                continue;
              }
              if (dx > 0) {
                std::size_t w = wpr;
                while (w > 0 && b[w - 1] == 0) --w;
                if (w == 0) continue;
                const std::size_t last =
                    64 * (w - 1) + 63 - std::size_t(std::countl_zero(b[w - 1]));
                for (std::size_t k = 0; k < wpr; ++k) {
                  const std::size_t lo = 64 * k;
                  if (lo + 64 <= last) {
                    out[k] = ~std::uint64_t(0);
                  } else if (lo < last) {
                    out[k] = (std::uint64_t(1) << (last - lo)) - 1;
                  }
                  out[k] &= all[k];
                }
              } else {
                std::size_t w = 0;
                while (w < wpr && b[w] == 0) ++w;
                if (w == wpr) continue;
                const std::size_t first = 64 * w + std::size_t(std::countr_zero(b[w]));
                for (std::size_t k = 0; k < wpr; ++k) {
                  const std::size_t lo = 64 * k;
                  if (lo > first) {
                    out[k] = ~std::uint64_t(0);
                  } else if (first < lo + 63) {
                    out[k] = ~std::uint64_t(0) << (first - lo + 1);
                  }
                  out[k] &= all[k];
                }
              }
              continue;
            }
            const std::uint64_t* h = hit.row(from);
            for (std::size_t k = 0; k < wpr; ++k) source[k] = b[k] | h[k];
            shiftRow(source.data(), out, wpr, dx, x_side, hit);
          }
        }
        addToCounter(count, hit.words());
        if (dz == 0) addToCounter(horizontal, hit.words());
      }

  Words inside((grid.cellCount() + 63) / 64, 0);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t w = 0; w < wpr; ++w) {
      const std::size_t i = r * wpr + w;
      const std::uint64_t bits = free_rows.words()[i] & atLeast(count, i, min_hits) &
                                 atLeast(horizontal, i, min_horizontal);
      if (bits != 0) orBits(inside, r * nx + 64 * w, bits, std::min<std::size_t>(64, nx - 64 * w));
    }
  }
  return inside;
}

}  // namespace skelgraph::map_detail
