// The grid's precomputed move masks against the definition of a step, and the claim the
// skeleton's searches rely on: face steps reach the same cells as 26-connected steps.

#include "map/cell_bits.hpp"
#include "map/occupancy_grid.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>

#include <random>

#include <algorithm>
#include <cstdlib>
#include <vector>

namespace skelgraph {
namespace {

using map_detail::OccupancyGrid;

// A step by (dx, dy, dz) from c, by definition: inside the grid, to a free cell, and every
// cell of the block it crosses (each non-empty subset of its non-zero components) free.
bool stepAllowed(const OccupancyGrid& grid, std::size_t cell, int dx, int dy, int dz) {
  const auto c = grid.coords(cell);
  const int d[3] = {dx, dy, dz};
  for (int mask = 1; mask < 8; ++mask) {
    long p[3];
    bool any = false;
    for (int a = 0; a < 3; ++a) {
      const int s = (mask >> a) & 1 ? d[a] : 0;
      any = any || s != 0;
      p[a] = long(c[std::size_t(a)]) + s;
      if (p[a] < 0 || p[a] >= long(grid.dims()[std::size_t(a)])) return false;
    }
    if (any && !grid.isFree(grid.index(std::size_t(p[0]), std::size_t(p[1]), std::size_t(p[2]))))
      return false;
  }
  return true;
}

std::size_t offsetCell(const OccupancyGrid& grid, std::size_t cell, int dx, int dy, int dz) {
  const auto c = grid.coords(cell);
  return grid.index(std::size_t(long(c[0]) + dx), std::size_t(long(c[1]) + dy),
                    std::size_t(long(c[2]) + dz));
}

struct Grids {
  KdTreeMap map;
  OccupancyGrid all;
  explicit Grids(const Scene& scene)
      : map(scene.cloud), all(map, scene.bounds, 0.3, 0.25, 10'000'000) {}
};

const Grids& caveGrids() {
  static const Grids grids(generateScene("cave"));
  return grids;
}

// Every free cell's neighbours, steps and face neighbours against stepAllowed; the number of
// free cells checked.
std::size_t checkNeighbours(const OccupancyGrid& grid) {
  std::size_t checked = 0;
  for (std::size_t cell = 0; cell < grid.cellCount(); ++cell) {
    if (!grid.isFree(cell)) continue;
    std::vector<std::size_t> expected, expected_faces;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0 && dz == 0) || !stepAllowed(grid, cell, dx, dy, dz)) continue;
          expected.push_back(offsetCell(grid, cell, dx, dy, dz));
          if (std::abs(dx) + std::abs(dy) + std::abs(dz) == 1)
            expected_faces.push_back(offsetCell(grid, cell, dx, dy, dz));
        }
    std::vector<std::size_t> got, got_steps, got_faces;
    grid.forEachNeighbour(cell, [&](std::size_t n) { got.push_back(n); });
    grid.forEachStep(cell, [&](std::size_t n, double length, const std::array<std::size_t, 3>& c) {
      got_steps.push_back(n);
      EXPECT_EQ(grid.index(c[0], c[1], c[2]), n);
      EXPECT_NEAR(length, (grid.center(n) - grid.center(cell)).norm(), 1e-9);
    });
    grid.forEachFaceNeighbour(cell, [&](std::size_t n) { got_faces.push_back(n); });
    EXPECT_EQ(got, expected) << "cell " << cell;
    EXPECT_EQ(got_steps, expected);
    EXPECT_EQ(got_faces, expected_faces);
    if (got != expected || got_steps != expected || got_faces != expected_faces) return checked;
    ++checked;
  }
  return checked;
}

TEST(OccupancyGrid, NeighboursAreExactlyTheAllowedStepsInMoveOrder) {
  EXPECT_GT(checkNeighbours(caveGrids().all), 10000u);
}

// A crop keeps the grid's free cells and takes the moves that stay inside it, as a grid of
// its own computes them, wherever it cuts (on the grid's edges or inside).
TEST(OccupancyGrid, ACropHasTheMovesOfItsOwnCells) {
  const OccupancyGrid& grid = caveGrids().all;
  const auto& dims = grid.dims();
  const std::array<std::size_t, 3> lo{dims[0] / 5, dims[1] / 4, 0};
  const std::array<std::size_t, 3> hi{dims[0] / 2, dims[1] - 1, dims[2] - 2};
  const OccupancyGrid crop = grid.crop(lo, hi);
  std::size_t free = 0;
  for (std::size_t z = lo[2]; z <= hi[2]; ++z)
    for (std::size_t y = lo[1]; y <= hi[1]; ++y)
      for (std::size_t x = lo[0]; x <= hi[0]; ++x) {
        const bool is_free = grid.isFree(grid.index(x, y, z));
        ASSERT_EQ(crop.isFree(crop.index(x - lo[0], y - lo[1], z - lo[2])), is_free);
        free += is_free ? 1 : 0;
      }
  EXPECT_EQ(crop.freeCount(), free);
  EXPECT_GT(checkNeighbours(crop), 1000u);
}

// The scanline fill of reachableFrom reaches the same cells as both searches.
TEST(OccupancyGrid, FaceStepsReachTheSameCellsAsAllSteps) {
  const OccupancyGrid& grid = caveGrids().all;
  const auto flood = [&](std::size_t seed, bool faces) {
    std::vector<char> reached(grid.cellCount(), 0);
    std::vector<std::size_t> queue{seed};
    reached[seed] = 1;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const auto visit = [&](std::size_t n) {
        if (!reached[n]) {
          reached[n] = 1;
          queue.push_back(n);
        }
      };
      if (faces) {
        grid.forEachFaceNeighbour(queue[head], visit);
      } else {
        grid.forEachNeighbour(queue[head], visit);
      }
    }
    return reached;
  };
  // Seeds spread over the grid: several components of the cave's free space (inside the
  // tunnels, outside the rock).
  std::size_t seeds = 0;
  for (std::size_t cell = 0; cell < grid.cellCount(); cell += grid.cellCount() / 37) {
    if (!grid.isFree(cell)) continue;
    const auto by_faces = flood(cell, true);
    EXPECT_EQ(by_faces, flood(cell, false)) << "seed " << cell;
    const auto scanline = grid.reachableFrom({cell});
    EXPECT_TRUE(std::equal(by_faces.begin(), by_faces.end(), scanline.begin(), scanline.end(),
                           [](char a, std::uint8_t b) { return (a != 0) == (b != 0); }))
        << "scanline fill from seed " << cell;
    ++seeds;
  }
  EXPECT_GT(seeds, 5u);
}

// The free flags as bits, word by word, on the cave (whose cell count is not a multiple of
// 64, so the last word is partial) and past the end of its cells.
TEST(OccupancyGrid, FreeBitsAreTheFreeFlags) {
  const OccupancyGrid& grid = caveGrids().all;
  const std::vector<std::uint64_t> bits = grid.freeBits();
  ASSERT_EQ(bits.size(), (grid.cellCount() + 63) / 64);
  ASSERT_NE(grid.cellCount() % 64, 0u);
  for (std::size_t cell = 0; cell < 64 * bits.size(); ++cell) {
    const bool bit = (bits[cell / 64] >> (cell % 64)) & 1u;
    ASSERT_EQ(bit, cell < grid.cellCount() && grid.isFree(cell)) << "cell " << cell;
  }
  EXPECT_GT(grid.freeCount(), 0u);
}

// The flags against a plain vector of bools: single cells, triples (threeAt) and
// testAndSet, at word boundaries and in the padding on both sides.
TEST(CellBits, MatchPlainFlags) {
  constexpr std::size_t kCells = 1000, kPad = 70;
  map_detail::CellBits bits(kCells, kPad);
  std::vector<bool> plain(kCells + 2 * kPad, false);  // index cell + kPad
  std::mt19937 rng(4);
  for (int i = 0; i < 300; ++i) {
    const std::size_t cell = rng() % kCells;
    EXPECT_EQ(bits.testAndSet(cell), plain[cell + kPad]);
    plain[cell + kPad] = true;
  }
  for (std::ptrdiff_t cell = -std::ptrdiff_t(kPad) + 1; cell < std::ptrdiff_t(kCells + kPad) - 1;
       ++cell) {
    const std::size_t p = std::size_t(cell + std::ptrdiff_t(kPad));
    EXPECT_EQ(bits.test(cell), bool(plain[p])) << cell;
    const std::uint32_t three = std::uint32_t(plain[p - 1]) | std::uint32_t(plain[p]) << 1 |
                                std::uint32_t(plain[p + 1]) << 2;
    EXPECT_EQ(bits.threeAt(cell), three) << cell;
  }
  bits.clear(63);
  EXPECT_FALSE(bits.test(63));
}

// Runs of 1..64 cells read and cleared against plain flags, at every offset in a word and
// across word boundaries, up to the last cell.
TEST(CellBits, RunsOfCellsReadAndClearAsPlainFlags) {
  constexpr std::size_t kCells = 200;
  std::mt19937_64 rng(5);
  std::vector<std::uint64_t> words((kCells + 63) / 64);
  for (auto& w : words) w = rng();
  const auto plain = [](const std::vector<std::uint64_t>& bits, std::size_t cell) {
    return (bits[cell >> 6] >> (cell & 63) & 1u) != 0;
  };
  for (std::size_t count = 1; count <= 64; ++count)
    for (std::size_t first = 0; first + count <= kCells; ++first) {
      const std::uint64_t got = map_detail::cellBitsAt(words, first, count);
      for (std::size_t i = 0; i < 64; ++i)
        ASSERT_EQ((got >> i & 1u) != 0, i < count && plain(words, first + i))
            << first << " +" << count << " bit " << i;
      std::vector<std::uint64_t> cleared = words;
      const std::uint64_t which = rng();
      map_detail::clearCellBits(cleared, first, count, which);
      for (std::size_t c = 0; c < kCells; ++c) {
        const bool in_run = c >= first && c < first + count && (which >> (c - first) & 1u);
        ASSERT_EQ(plain(cleared, c), plain(words, c) && !in_run) << first << " +" << count;
      }
    }
}

}  // namespace
}  // namespace skelgraph
