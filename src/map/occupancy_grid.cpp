#include "map/occupancy_grid.hpp"

#include "core/format.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace skelgraph::map_detail {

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
  checkMemoryLimit(what + " of " + dims.str() + " cells at " + core::formatMetres(resolution) +
                       " (" + std::to_string(bytes_per_cell) + " bytes per cell)",
                   needed, memory_limit_bytes);
}

OccupancyGrid::OccupancyGrid(const DistanceMap& map, const Aabb& bounds, double resolution,
                             double margin, std::size_t max_cells, std::size_t memory_limit_bytes,
                             std::size_t bytes_per_cell)
    : bounds_(bounds), resolution_(resolution), margin_(margin) {
  if (!bounds.min.allFinite() || !bounds.max.allFinite() || !bounds.isValid()) {
    throw std::invalid_argument("occupancy grid: bounds " + core::formatPoint(bounds.min) + " - " +
                                core::formatPoint(bounds.max) + " are not a valid box");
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
        std::to_string(dims_[2]) + " cells at resolution " + core::formatMetres(resolution) +
        " exceeds the limit of " + std::to_string(max_cells) + " cells; use a coarser resolution");
  }
  checkMemory("occupancy grid", bounds, resolution, bytes_per_cell, memory_limit_bytes);
  buildMoves();
  computeOccupancy(map);
}

namespace {

constexpr std::uint32_t blockBit(int dx, int dy, int dz) {
  return std::uint32_t(1) << ((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1));
}

}  // namespace

void OccupancyGrid::buildMoves() {
  std::size_t i = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        Move& m = moves_[i++];
        m.delta = {dx, dy, dz};
        m.offset = std::ptrdiff_t(dx) +
                   std::ptrdiff_t(dims_[0]) * (std::ptrdiff_t(dy) + std::ptrdiff_t(dims_[1]) * dz);
        m.length = resolution_ * std::sqrt(double(dx * dx + dy * dy + dz * dz));
        if (dx * dx + dy * dy + dz * dz == 1) face_moves_ |= std::uint32_t(1) << (i - 1);
        if (m.offset > 0) forward_moves_ |= std::uint32_t(1) << (i - 1);
        // The target and the cells passed between: every non-empty subset of the move's
        // non-zero components (the other cells of the 2x2 or 2x2x2 block it crosses).
        m.required = 0;
        for (int mask = 1; mask < 8; ++mask) {
          const int sx = (mask & 1) ? dx : 0;
          const int sy = (mask & 2) ? dy : 0;
          const int sz = (mask & 4) ? dz : 0;
          if (sx != 0 || sy != 0 || sz != 0) m.required |= blockBit(sx, sy, sz);
        }
      }
    }
  }
  if (face_moves_ != kFaceMoveBits)
    throw std::logic_error("occupancy grid: face moves out of order");
}

void OccupancyGrid::computeOccupancy(const DistanceMap& map) {
  Lattice lattice;
  lattice.origin = bounds_.min + Vec3::Constant(0.5 * resolution_);
  lattice.spacing = resolution_;
  lattice.dims = dims_;
  map.classifyLattice(lattice, margin_, free_);
  // Flags are 0 or 1 from here on (the open moves add them as bits).
  for (std::uint8_t& f : free_) f = f != 0 ? 1 : 0;
  free_count_ = std::size_t(std::count(free_.begin(), free_.end(), std::uint8_t{1}));
  computeOpenMoves();
}

// Row by row along x, the free flags of the 3x3x3 block around the cell are kept as 27 bits
// and slid one column per cell (9 new flags per cell, not 27); a move is open when all its
// required bits are set. Cells outside the grid read as occupied.
void OccupancyGrid::computeOpenMoves() {
  open_.assign(free_.size(), 0);
  constexpr std::uint32_t kColumn = 0b001001001001001001001001001u;  // dx = -1 of each row
  constexpr std::uint32_t kCentre = blockBit(0, 0, 0);               // the cell itself
  const std::size_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
  // A move is open when all its required cells of the block are free, and "all" splits over
  // the block's three 9-bit thirds (its dz = -1, 0, +1 layers): per third, a table of the
  // moves whose required cells in that third are free, for each of the 512 patterns. A
  // cell's moves are then the AND of three lookups (6 KB of tables, in L1) instead of 26
  // tests.
  std::array<std::array<std::uint32_t, 512>, 3> open_in_third{};
  for (std::size_t third = 0; third < 3; ++third) {
    for (std::uint32_t pattern = 0; pattern < 512; ++pattern) {
      const std::uint32_t cells = pattern << (9 * third);
      std::uint32_t open = 0;
      for (std::size_t k = 0; k < moves_.size(); ++k) {
        const std::uint32_t need = moves_[k].required & (0x1ffu << (9 * third));
        open |= std::uint32_t((cells & need) == need) << k;
      }
      open_in_third[third][pattern] = open;
    }
  }
  // Rows outside the grid read from a row of occupied cells, so the column below needs no
  // test per row.
  const std::vector<std::uint8_t> outside(nx, 0);
  for (std::size_t z = 0; z < nz; ++z) {
    for (std::size_t y = 0; y < ny; ++y) {
      // Rows of the 3x3 neighbourhood in (y, z).
      std::array<const std::uint8_t*, 9> rows{};
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          const auto yy = std::ptrdiff_t(y) + dy, zz = std::ptrdiff_t(z) + dz;
          const bool inside =
              yy >= 0 && zz >= 0 && yy < std::ptrdiff_t(ny) && zz < std::ptrdiff_t(nz);
          rows[std::size_t((dy + 1) + 3 * (dz + 1))] =
              inside ? free_.data() + index(0, std::size_t(yy), std::size_t(zz)) : outside.data();
        }
      }
      const auto column = [&](std::size_t x) {  // flags of column x, at the dx = -1 bits
        std::uint32_t bits = 0;
        if (x >= nx) return bits;
        for (std::size_t j = 0; j < 9; ++j) bits |= std::uint32_t(rows[j][x]) << (3 * j);
        return bits;
      };
      std::uint32_t block = column(0) << 1;  // x = 0: nothing at dx = -1
      const std::size_t row_start = index(0, y, z);
      for (std::size_t x = 0; x < nx; ++x) {
        block |= column(x + 1) << 2;
        if ((block & kCentre) != 0) {  // a free cell (an occupied one has no moves)
          open_[row_start + x] = open_in_third[0][block & 0x1ffu] &
                                 open_in_third[1][(block >> 9) & 0x1ffu] &
                                 open_in_third[2][block >> 18];
        }
        block = (block >> 1) & ~(kColumn << 2);
      }
    }
  }
}

OccupancyGrid OccupancyGrid::crop(const std::array<std::size_t, 3>& lo,
                                  const std::array<std::size_t, 3>& hi) const {
  OccupancyGrid out;
  out.resolution_ = resolution_;
  out.margin_ = margin_;
  for (std::size_t a = 0; a < 3; ++a) out.dims_[a] = hi[a] - lo[a] + 1;
  const Vec3 origin = bounds_.min + resolution_ * Vec3(double(lo[0]), double(lo[1]), double(lo[2]));
  out.bounds_ = Aabb{origin, origin + resolution_ * Vec3(double(out.dims_[0]), double(out.dims_[1]),
                                                         double(out.dims_[2]))};
  out.buildMoves();
  // A move between two cells of the crop needs only cells of the crop (those of the 2x2x2
  // block it crosses), so a cell's open moves are the grid's, less those that leave the
  // crop: no new test of the cells.
  std::array<std::array<std::uint32_t, 2>, 3> leaving{};  // per axis, the moves to -1 / +1
  for (std::size_t k = 0; k < out.moves_.size(); ++k)
    for (std::size_t a = 0; a < 3; ++a) {
      if (out.moves_[k].delta[a] < 0) leaving[a][0] |= std::uint32_t(1) << k;
      if (out.moves_[k].delta[a] > 0) leaving[a][1] |= std::uint32_t(1) << k;
    }
  const std::size_t n = out.dims_[0] * out.dims_[1] * out.dims_[2];
  out.free_.resize(n);
  out.open_.resize(n);
  const std::size_t nx = out.dims_[0];
  for (std::size_t z = 0; z < out.dims_[2]; ++z)
    for (std::size_t y = 0; y < out.dims_[1]; ++y) {
      std::uint32_t keep = ~std::uint32_t(0);
      if (y == 0) keep &= ~leaving[1][0];
      if (y + 1 == out.dims_[1]) keep &= ~leaving[1][1];
      if (z == 0) keep &= ~leaving[2][0];
      if (z + 1 == out.dims_[2]) keep &= ~leaving[2][1];
      const std::size_t from = index(lo[0], lo[1] + y, lo[2] + z), to = out.index(0, y, z);
      std::copy_n(free_.begin() + std::ptrdiff_t(from), nx, out.free_.begin() + std::ptrdiff_t(to));
      for (std::size_t x = 0; x < nx; ++x) out.open_[to + x] = open_[from + x] & keep;
      out.open_[to] &= ~leaving[0][0];
      out.open_[to + nx - 1] &= ~leaving[0][1];
    }
  out.free_count_ = std::size_t(std::count(out.free_.begin(), out.free_.end(), std::uint8_t{1}));
  return out;
}

std::vector<std::size_t> OccupancyGrid::occupy(const std::vector<Vec3>& points) {
  std::vector<std::size_t> cells;
  const double reach = margin_ / resolution_;
  for (const Vec3& p : points) {
    if (!p.allFinite()) continue;
    std::array<std::ptrdiff_t, 3> lo{}, hi{};
    bool any = true;
    for (int a = 0; a < 3; ++a) {
      // Cells whose centre (at index + 0.5) lies within the margin of p along this axis.
      const double u = (p[a] - bounds_.min[a]) / resolution_ - 0.5;
      const double l = std::max(0.0, std::ceil(u - reach));
      const double h = std::min(double(dims_[std::size_t(a)]) - 1, std::floor(u + reach));
      if (!(l <= h)) {
        any = false;
        break;
      }
      lo[std::size_t(a)] = std::ptrdiff_t(l);
      hi[std::size_t(a)] = std::ptrdiff_t(h);
    }
    if (!any) continue;
    for (std::ptrdiff_t z = lo[2]; z <= hi[2]; ++z)
      for (std::ptrdiff_t y = lo[1]; y <= hi[1]; ++y)
        for (std::ptrdiff_t x = lo[0]; x <= hi[0]; ++x) {
          const std::size_t c = index(std::size_t(x), std::size_t(y), std::size_t(z));
          if (free_[c] == 0 || (center(c) - p).norm() >= margin_) continue;
          free_[c] = 0;
          cells.push_back(c);
        }
  }
  std::sort(cells.begin(), cells.end());
  free_count_ -= cells.size();
  // Per neighbour offset, the moves that need the cell there free.
  std::array<std::uint32_t, 27> needing{};
  for (std::size_t k = 0; k < moves_.size(); ++k)
    for (std::size_t b = 0; b < 27; ++b)
      if ((moves_[k].required >> b) & 1u) needing[b] |= std::uint32_t(1) << k;
  for (const std::size_t c : cells) {
    open_[c] = 0;
    const auto at = coords(c);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::array<std::ptrdiff_t, 3> n{
              std::ptrdiff_t(at[0]) + dx, std::ptrdiff_t(at[1]) + dy, std::ptrdiff_t(at[2]) + dz};
          if ((dx | dy | dz) == 0 || n[0] < 0 || n[1] < 0 || n[2] < 0 ||
              n[0] >= std::ptrdiff_t(dims_[0]) || n[1] >= std::ptrdiff_t(dims_[1]) ||
              n[2] >= std::ptrdiff_t(dims_[2])) {
            continue;
          }
          // c seen from the neighbour n sits at offset -(dx, dy, dz).
          const std::size_t bit = std::size_t((1 - dx) + 3 * (1 - dy) + 9 * (1 - dz));
          open_[index(std::size_t(n[0]), std::size_t(n[1]), std::size_t(n[2]))] &= ~needing[bit];
        }
  }
  return cells;
}

std::vector<std::uint64_t> OccupancyGrid::freeBits() const {
  std::vector<std::uint64_t> bits((free_.size() + 63) / 64, 0);
  std::size_t c = 0;
#if defined(__SSE2__)
  // 16 flags at a time: a byte compare and its mask.
  const __m128i zero = _mm_setzero_si128();
  for (; c + 64 <= free_.size(); c += 64) {
    std::uint64_t word = 0;
    for (std::size_t j = 0; j < 4; ++j) {
      const __m128i v =
          _mm_loadu_si128(reinterpret_cast<const __m128i*>(free_.data() + c + 16 * j));
      const auto occupied = std::uint32_t(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero)));
      word |= std::uint64_t(~occupied & 0xffffu) << (16 * j);
    }
    bits[c >> 6] = word;
  }
#endif
  for (; c < free_.size(); ++c) bits[c >> 6] |= std::uint64_t(free_[c] != 0) << (c & 63);
  return bits;
}

namespace {

// The free cells not reached yet, one bit each, for the scanline fill: runs are found and
// taken 64 cells at a time (bit scans), where a byte per cell took a test and a branch each.
class RunBits {
 public:
  explicit RunBits(std::vector<std::uint64_t> free) : bits_(std::move(free)) {}
  bool test(std::size_t c) const { return (bits_[c >> 6] >> (c & 63)) & 1u; }
  /// The first cell in [p, limit) whose bit is `value`, else limit.
  std::size_t first(std::size_t p, std::size_t limit, bool value) const {
    if (p >= limit) return limit;
    std::size_t w = p >> 6;
    std::uint64_t x = (value ? bits_[w] : ~bits_[w]) & (~std::uint64_t(0) << (p & 63));
    while (x == 0) {
      if (64 * ++w >= limit) return limit;
      x = value ? bits_[w] : ~bits_[w];
    }
    return std::min(limit, 64 * w + std::size_t(std::countr_zero(x)));
  }
  /// The first cell of the run of set bits ending at p (set), not before floor.
  std::size_t runStart(std::size_t p, std::size_t floor) const {
    std::size_t w = p >> 6;
    std::uint64_t x = ~bits_[w] & ((std::uint64_t(1) << (p & 63)) - 1);  // clear bits below p
    while (x == 0) {
      if (64 * w <= floor) return floor;
      x = ~bits_[--w];
    }
    return std::max(floor, 64 * w + 64 - std::size_t(std::countl_zero(x)));
  }
  /// Clears the bits of [lo, hi).
  void clear(std::size_t lo, std::size_t hi) {
    for (std::size_t c = lo; c < hi;) {
      const std::size_t w = c >> 6, end = std::min(hi, 64 * w + 64);
      const std::size_t n = end - c;
      const std::uint64_t mask = (n == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << n) - 1))
                                 << (c & 63);
      bits_[w] &= ~mask;
      c = end;
    }
  }

 private:
  std::vector<std::uint64_t> bits_;
};

}  // namespace

CellBytes OccupancyGrid::reachableFrom(const std::vector<std::size_t>& seeds) const {
  return reachableWithin(seeds, freeBits());
}

namespace {

// The scanline fill of the cells `stack` holds: each entry is widened to the whole run of
// waiting cells along x around it, the run is taken (on_run(lo, hi)), and each waiting run
// of the four rows beside it (y +- 1, z +- 1) that overlaps it gets one entry. Face steps
// along x stay in the run, the others land in those rows: the face-step flood fill's cells.
template <class OnRun>
void scanlineFill(RunBits& waiting, const std::array<std::size_t, 3>& dims,
                  std::vector<std::size_t>& stack, OnRun&& on_run) {
  const std::size_t nx = dims[0], ny = dims[1], nz = dims[2];
  while (!stack.empty()) {
    const std::size_t cell = stack.back();
    stack.pop_back();
    if (!waiting.test(cell)) continue;
    const std::size_t row = cell - cell % nx;
    const std::size_t lo = waiting.runStart(cell, row);
    const std::size_t hi = waiting.first(cell, row + nx, false);  // the run [lo, hi)
    waiting.clear(lo, hi);
    on_run(lo, hi);
    const std::size_t y = (cell / nx) % ny, z = cell / (nx * ny);
    const auto scan_row = [&](std::size_t other_row) {
      const std::size_t b = other_row + (hi - row);
      // One entry per waiting run of the other row that overlaps the run: at its first
      // cell in the overlap.
      for (std::size_t c = waiting.first(other_row + (lo - row), b, true); c < b;
           c = waiting.first(waiting.first(c, b, false), b, true)) {
        stack.push_back(c);
      }
    };
    if (y > 0) scan_row(row - nx);
    if (y + 1 < ny) scan_row(row + nx);
    if (z > 0) scan_row(row - nx * ny);
    if (z + 1 < nz) scan_row(row + nx * ny);
  }
}

}  // namespace

CellBytes OccupancyGrid::reachableWithin(const std::vector<std::size_t>& seeds,
                                         std::vector<std::uint64_t> passable) const {
  if (passable.size() != (free_.size() + 63) / 64) {
    throw std::invalid_argument("occupancy grid: passable bits do not match the grid's cells");
  }
  CellBytes reached(free_.size(), 0);
  RunBits waiting(std::move(passable));  // passable and not reached
  std::vector<std::size_t> stack;
  for (const std::size_t s : seeds)
    if (s < free_.size() && waiting.test(s)) stack.push_back(s);
  scanlineFill(waiting, dims_, stack, [&](std::size_t lo, std::size_t hi) {
    std::fill(reached.begin() + std::ptrdiff_t(lo), reached.begin() + std::ptrdiff_t(hi), 1);
  });
  return reached;
}

std::vector<std::uint64_t> OccupancyGrid::largestComponent(
    const std::vector<std::uint64_t>& passable) const {
  if (passable.size() != (free_.size() + 63) / 64) {
    throw std::invalid_argument("occupancy grid: passable bits do not match the grid's cells");
  }
  const std::size_t cells = free_.size();
  // Each component by one scanline fill from its lowest cell, counting its cells.
  RunBits waiting(passable);
  std::vector<std::size_t> stack;
  std::size_t best_size = 0, best_first = 0;
  for (std::size_t first = waiting.first(0, cells, true); first < cells;
       first = waiting.first(first + 1, cells, true)) {
    std::size_t size = 0;
    stack.assign(1, first);
    scanlineFill(waiting, dims_, stack, [&](std::size_t lo, std::size_t hi) { size += hi - lo; });
    if (size > best_size) {
      best_size = size;
      best_first = first;
    }
  }
  // The best one again, its runs set in the answer.
  std::vector<std::uint64_t> out(passable.size(), 0);
  if (best_size == 0) return out;
  RunBits again(passable);
  stack.assign(1, best_first);
  scanlineFill(again, dims_, stack, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t c = lo; c < hi; ++c) out[c >> 6] |= std::uint64_t(1) << (c & 63);
  });
  return out;
}

CellBytes OccupancyGrid::stepsToOccupied() const {
  const std::size_t nx = dims_[0], ny = dims_[1], nz = dims_[2], nxy = nx * ny;
  CellBytes d(free_.size());
  for (std::size_t c = 0; c < d.size(); ++c) d[c] = free_[c] != 0 ? 255 : 0;
  const auto relax = [&](std::uint8_t& here, std::uint8_t there) {
    if (there < here) here = std::uint8_t(there + 1);
  };
  // Forward: from the lower neighbours along x, y and z; backward: from the upper ones.
  for (std::size_t z = 0, c = 0; z < nz; ++z)
    for (std::size_t y = 0; y < ny; ++y)
      for (std::size_t x = 0; x < nx; ++x, ++c) {
        std::uint8_t& here = d[c];
        if (here == 0) continue;
        if (x > 0) relax(here, d[c - 1]);
        if (y > 0) relax(here, d[c - nx]);
        if (z > 0) relax(here, d[c - nxy]);
      }
  for (std::size_t z = nz, c = d.size(); z-- > 0;)
    for (std::size_t y = ny; y-- > 0;)
      for (std::size_t x = nx; x-- > 0;) {
        std::uint8_t& here = d[--c];
        if (here == 0) continue;
        if (x + 1 < nx) relax(here, d[c + 1]);
        if (y + 1 < ny) relax(here, d[c + nx]);
        if (z + 1 < nz) relax(here, d[c + nxy]);
      }
  return d;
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

}  // namespace skelgraph::map_detail
