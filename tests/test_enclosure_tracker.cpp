// A grid and its enclosed cells kept up to date as points arrive, against the grid and the
// enclosed cells built from scratch over all the points so far.

#include "map/enclosure.hpp"
#include "map/enclosure_tracker.hpp"
#include "map/occupancy_grid.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace skelgraph {
namespace {

using map_detail::EnclosureFaces;
using map_detail::OccupancyGrid;

std::vector<Vec3> randomPoints(std::mt19937& rng, const Aabb& box, int count) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> points;
  for (int i = 0; i < count; ++i)
    points.push_back(box.min + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.extent()));
  return points;
}

PointCloud cloudOf(const std::vector<Vec3>& points) {
  PointCloud cloud;
  for (const Vec3& p : points) cloud.points.push_back(p.cast<float>());
  return cloud;
}

// Walls of a few rooms plus clutter, then batches of new points, some beyond the grid.
TEST(EnclosureTracker, UpdatesGiveTheGridAndCellsBuiltFromScratch) {
  const Aabb bounds{{0, 0, 0}, {20.25, 9, 3}};
  const double resolution = 0.25, margin = 0.2;
  std::mt19937 rng(11);
  std::vector<Vec3> points;
  for (double x = 0; x <= 20.25; x += 0.1)
    for (double z = 0; z <= 3; z += 0.1) points.emplace_back(x, 0.1, z);
  auto more = randomPoints(rng, bounds, 150);
  points.insert(points.end(), more.begin(), more.end());
  const std::vector<EnclosureFaces> variants = {
      {true, false, {}}, {true, true, {}}, {false, true, {true, false, false, true}}};
  for (const EnclosureFaces& faces : variants) {
    for (const int k : {3, 19}) {
      std::vector<Vec3> so_far = points;
      KdTreeMap first(cloudOf(so_far));
      OccupancyGrid grid(first, bounds, resolution, margin, 10'000'000);
      map_detail::EnclosureTracker tracker(grid, k, faces);
      ASSERT_EQ(tracker.inside(), map_detail::enclosedCells(grid, k, faces));
      std::mt19937 batches(5);
      for (int step = 0; step < 6; ++step) {
        // A wall segment and scattered points; a few outside the grid.
        std::vector<Vec3> fresh;
        const double y = 1.5 * (step + 1);
        for (double x = 0; x <= 14; x += 0.1)
          for (double z = 0; z <= 3; z += 0.2) fresh.emplace_back(x + step, y, z);
        auto scattered = randomPoints(
            batches, Aabb{bounds.min - Vec3::Constant(1), bounds.max + Vec3::Constant(1)}, 60);
        fresh.insert(fresh.end(), scattered.begin(), scattered.end());
        const auto before = tracker.inside();
        const auto cells = grid.occupy(fresh);
        const auto entered = tracker.occupied(grid, cells);
        so_far.insert(so_far.end(), fresh.begin(), fresh.end());

        KdTreeMap all(cloudOf(so_far));
        const OccupancyGrid rebuilt(all, bounds, resolution, margin, 10'000'000);
        ASSERT_EQ(grid.freeBits(), rebuilt.freeBits()) << "step " << step;
        ASSERT_EQ(grid.freeCount(), rebuilt.freeCount());
        for (std::size_t c = 0; c < grid.cellCount(); ++c)
          ASSERT_EQ(grid.openMovesData()[c], rebuilt.openMovesData()[c]) << "cell " << c;
        const auto expected = map_detail::enclosedCells(rebuilt, k, faces);
        ASSERT_EQ(tracker.inside(), expected) << "step " << step << " k " << k;
        std::vector<std::size_t> turned_on;
        for (std::size_t c = 0; c < grid.cellCount(); ++c)
          if (map_detail::testCellBit(expected, c) && !map_detail::testCellBit(before, c))
            turned_on.push_back(c);
        EXPECT_EQ(entered, turned_on);
        EXPECT_FALSE(cells.empty());
      }
    }
  }
}

}  // namespace
}  // namespace skelgraph
