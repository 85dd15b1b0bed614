// The re-seeding's depth ranking (block_depth.hpp) against a plain search over the box: the
// least city-block distance to an occupied cell of the box, for few cells (searched shell by
// shell from each) and for many (the raster of the box).

#include "skeleton/block_depth.hpp"

#include "skelgraph/kdtree_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

namespace {

using namespace skelgraph;
using map_detail::OccupancyGrid;

std::uint8_t plainDepth(const OccupancyGrid& grid, const std::array<std::size_t, 3>& lo,
                        const std::array<std::size_t, 3>& hi, std::size_t cell) {
  const auto at = grid.coords(cell);
  long best = 255;
  for (std::size_t z = lo[2]; z <= hi[2]; ++z)
    for (std::size_t y = lo[1]; y <= hi[1]; ++y)
      for (std::size_t x = lo[0]; x <= hi[0]; ++x) {
        if (grid.isFree(grid.index(x, y, z))) continue;
        best = std::min(best, std::labs(long(x) - long(at[0])) + std::labs(long(y) - long(at[1])) +
                                  std::labs(long(z) - long(at[2])));
      }
  return std::uint8_t(best);
}

TEST(BlockDepth, RanksCellsByTheLeastCityBlockDistanceToAnOccupiedCellOfTheBox) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const Aabb bounds{Vec3(0, 0, 0), Vec3(6, 6, 3)};
  PointCloud cloud;
  for (int k = 0; k < 40; ++k) {  // scattered posts and slabs: free space of every depth
    const Vec3 c(6 * u(rng), 6 * u(rng), 3 * u(rng));
    const Vec3 half(0.4 * u(rng), 0.4 * u(rng), 0.4 * u(rng));
    for (double x = -half.x(); x <= half.x(); x += 0.1)
      for (double y = -half.y(); y <= half.y(); y += 0.1)
        for (double z = -half.z(); z <= half.z(); z += 0.1)
          cloud.points.emplace_back((c + Vec3(x, y, z)).cast<float>());
  }
  const KdTreeMap map(cloud);
  const OccupancyGrid grid(map, bounds, 0.25, 0.2, 10'000'000);
  const auto& dims = grid.dims();
  std::vector<std::uint8_t> scratch;
  std::vector<std::pair<std::uint8_t, std::size_t>> ranked;
  int shells = 0, raster = 0, deep = 0, none_occupied = 0;
  // As a block's cells lie in their box: two cells from its sides, unless at the grid's.
  const auto inner = [](std::size_t v, std::size_t lo, std::size_t hi, std::size_t dim) {
    return (v >= lo + 2 || lo == 0) && (v + 2 <= hi || hi + 1 == dim);
  };
  for (int trial = 0; trial < 600; ++trial) {
    std::array<std::size_t, 3> lo{}, hi{};
    for (std::size_t a = 0; a < 3; ++a) {
      const std::size_t side = 1 + rng() % std::min<std::size_t>(dims[a], 14);
      lo[a] = rng() % (dims[a] - side + 1);
      hi[a] = lo[a] + side - 1;
    }
    std::vector<std::size_t> free_cells;
    for (std::size_t z = lo[2]; z <= hi[2]; ++z)
      for (std::size_t y = lo[1]; y <= hi[1]; ++y)
        for (std::size_t x = lo[0]; x <= hi[0]; ++x)
          if (grid.isFree(grid.index(x, y, z)) && inner(x, lo[0], hi[0], dims[0]) &&
              inner(y, lo[1], hi[1], dims[1]) && inner(z, lo[2], hi[2], dims[2]))
            free_cells.push_back(grid.index(x, y, z));
    if (free_cells.empty()) continue;
    std::shuffle(free_cells.begin(), free_cells.end(), rng);
    // Half the trials a handful of cells, half most of the box's.
    const std::size_t count = trial % 2 == 0
                                  ? std::min<std::size_t>(free_cells.size(), 1 + rng() % 4)
                                  : free_cells.size() - free_cells.size() / 4;
    const std::vector<std::size_t> cells(free_cells.begin(), free_cells.begin() + long(count));
    detail::rankByDepth(grid, lo, hi, cells, scratch, ranked);
    std::vector<std::pair<std::uint8_t, std::size_t>> want;
    for (const std::size_t c : cells) want.emplace_back(plainDepth(grid, lo, hi, c), c);
    std::sort(want.begin(), want.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    ASSERT_EQ(ranked, want) << trial;
    // Which way the ranking went: all cells at depth 1 need neither.
    std::size_t box_cells = 1;
    for (std::size_t a = 0; a < 3; ++a) box_cells *= hi[a] - lo[a] + 1;
    if (want.front().first >= 2)
      (cells.size() * detail::kCellsPerDirectDepth <= box_cells ? shells : raster) += 1;
    deep += want.front().first >= 3 && want.front().first < 255;
    none_occupied += want.front().first == 255;
  }
  EXPECT_GT(shells, 50);
  EXPECT_GT(raster, 50);
  EXPECT_GT(deep, 20);
  EXPECT_GT(none_occupied, 0);
}

}  // namespace
