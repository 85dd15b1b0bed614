// The enclosed cells of a grid (the inside of an open scan) against their definition, cell
// by cell, and the grid helpers the inside restriction uses (largest component, steps to
// the occupied cells).

#include "map/enclosure.hpp"
#include "map/occupancy_grid.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <random>
#include <vector>

namespace skelgraph {
namespace {

using map_detail::EnclosureFaces;
using map_detail::OccupancyGrid;

struct Blocked {
  int all = 0;
  int horizontal = 0;  ///< of the 8 with dz = 0
};

// How many of the 26 directions from `cell` meet a cell that is not free, or leave the
// grid through a blocking face, walking cell by cell.
Blocked blockedDirections(const OccupancyGrid& grid, std::size_t cell,
                          const EnclosureFaces& faces) {
  const auto& dims = grid.dims();
  Blocked out;
  int hits = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const int before = hits;
        const auto c = grid.coords(cell);
        long p[3] = {long(c[0]), long(c[1]), long(c[2])};
        const int d[3] = {dx, dy, dz};
        for (;;) {
          for (int a = 0; a < 3; ++a) p[a] += d[a];
          // Leaving: z is looked at first, then y, then x (the order enclosedCells uses
          // where a direction leaves through an edge).
          if (p[2] < 0 || p[2] >= long(dims[2])) {
            hits += (p[2] < 0 ? faces.bottom : faces.top) ? 1 : 0;
            break;
          }
          if (p[1] < 0 || p[1] >= long(dims[1])) {
            hits += faces.sides[p[1] < 0 ? 2 : 3] ? 1 : 0;
            break;
          }
          if (p[0] < 0 || p[0] >= long(dims[0])) {
            hits += faces.sides[p[0] < 0 ? 0 : 1] ? 1 : 0;
            break;
          }
          if (!grid.isFree(grid.index(std::size_t(p[0]), std::size_t(p[1]), std::size_t(p[2])))) {
            ++hits;
            break;
          }
        }
        if (dz == 0) out.horizontal += hits - before;
      }
  out.all = hits;
  return out;
}

// Random boxes of points in a small box: free space of every shape, rows longer than a word.
struct RandomGrid {
  KdTreeMap map;
  OccupancyGrid grid;
  RandomGrid(const PointCloud& cloud, const Aabb& bounds)
      : map(cloud), grid(map, bounds, 0.25, 0.2, 10'000'000) {}
};

PointCloud randomClutter(unsigned seed, const Aabb& bounds, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  PointCloud cloud;
  for (int i = 0; i < count; ++i) {
    const Vec3 p = bounds.min + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(bounds.extent());
    cloud.points.push_back(p.cast<float>());
  }
  return cloud;
}

// A cell is enclosed when at least k of the 26 directions, and kMinHorizontalHits of the
// 8 horizontal ones (at most k), are blocked. Grids of 1, 64, 81 and 128 cells along x: a
// word's edges and a row shorter than a word.
TEST(Enclosure, CountsMatchAWalkAlongEveryDirection) {
  const std::vector<EnclosureFaces> variants = {{true, false, {}},
                                                {false, false, {}},
                                                {true, true, {}},
                                                {true, false, {true, false, false, true}},
                                                {false, true, {false, true, true, false}}};
  std::size_t checked = 0;
  for (const double length : {0.25, 16.0, 20.25, 32.0}) {
    const Aabb bounds{{0, 0, 0}, {length, 4.25, 3.0}};
    const RandomGrid g(randomClutter(7, bounds, int(20 * length) + 20), bounds);
    for (const EnclosureFaces& faces : variants) {
      std::vector<Blocked> count(g.grid.cellCount(), Blocked{-1, -1});
      for (std::size_t c = 0; c < g.grid.cellCount(); ++c)
        if (g.grid.isFree(c)) count[c] = blockedDirections(g.grid, c, faces);
      for (const int k : {1, 3, 8, 13, 19, 24, 26}) {
        const auto inside = map_detail::enclosedCells(g.grid, k, faces);
        const int horizontal = std::min(map_detail::kMinHorizontalHits, k);
        for (std::size_t c = 0; c < g.grid.cellCount(); ++c) {
          ASSERT_EQ(map_detail::testCellBit(inside, c),
                    count[c].all >= k && count[c].horizontal >= horizontal)
              << "length " << length << " cell " << c << " k " << k << " walk " << count[c].all
              << " horizontal " << count[c].horizontal;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 100000u);
}

// A tube of radius 1.5 m along x from 2 to 18 m, axis at y = z = 5, open at both ends:
// points every 0.05 m along it and 0.05 rad around it, but where gap(x, angle) holds.
PointCloud openTunnel(const std::function<bool(double, double)>& gap = {}) {
  PointCloud cloud;
  for (double x = 2; x <= 18; x += 0.05)
    for (double a = 0; a < 2 * M_PI; a += 0.05)
      if (!gap || !gap(x, a))
        cloud.points.emplace_back(float(x), float(5 + 1.5 * std::cos(a)),
                                  float(5 + 1.5 * std::sin(a)));
  return cloud;
}

TEST(Enclosure, ZeroHitsIsEveryFreeCellAndTooManyIsNone) {
  const Aabb bounds{{0, 0, 0}, {6, 4, 3}};
  const RandomGrid g(randomClutter(3, bounds, 80), bounds);
  EXPECT_EQ(map_detail::enclosedCells(g.grid, 0), g.grid.freeBits());
  const auto none = map_detail::enclosedCells(g.grid, 27);
  EXPECT_TRUE(std::all_of(none.begin(), none.end(), [](std::uint64_t w) { return w == 0; }));
  EXPECT_EQ(map_detail::enclosureHitsFor(0), 0);
  EXPECT_EQ(map_detail::enclosureHitsFor(0.7), 19);
  EXPECT_EQ(map_detail::enclosureHitsFor(1), 26);
}

// A tunnel open at both ends, in a box four times its width: the tunnel is inside, the space
// around it is not; with the box's sides closed (a crop) the space beside it is enclosed too.
TEST(Enclosure, OpenTunnelIsInsideAndItsSurroundingsAreNot) {
  const PointCloud cloud = openTunnel();
  const Aabb bounds{{0, 0, 0}, {20, 10, 10}};
  const KdTreeMap map(cloud);
  const OccupancyGrid grid(map, bounds, 0.2, 0.2, 10'000'000);
  const auto inside =
      map_detail::enclosedCells(grid, map_detail::enclosureHitsFor(0.7), {false, false, {}});
  const auto at = [&](double x, double y, double z) {
    return map_detail::testCellBit(inside, *grid.cellOf(Vec3(x, y, z)));
  };
  EXPECT_TRUE(at(10, 5, 5));     // the axis
  EXPECT_TRUE(at(3, 5.6, 4.5));  // near an open end, off the axis
  EXPECT_FALSE(at(10, 5, 8.5));  // above the tunnel
  EXPECT_FALSE(at(10, 1, 5));    // beside it
  EXPECT_FALSE(at(19.5, 5, 5));  // beyond its mouth
  const auto cropped = map_detail::enclosedCells(grid, map_detail::enclosureHitsFor(0.7),
                                                 {true, true, {true, true, true, true}});
  EXPECT_TRUE(map_detail::testCellBit(cropped, *grid.cellOf(Vec3(10, 1, 5))));
}

// A crop across the same tunnel: past its cut sides the map goes on, so the crop's enclosed
// cells are the whole map's there, cell for cell, and the tunnel's surroundings stay outside;
// the same crop with its sides blocking encloses them.
TEST(Enclosure, CropAcrossAnOpenTunnelIsDecidedPastItsCuts) {
  const PointCloud cloud = openTunnel();
  const KdTreeMap map(cloud);
  const int hits = map_detail::enclosureHitsFor(0.7);
  const Aabb extent{{0, 0, 0}, {20, 10, 10}};
  const OccupancyGrid whole(map, extent, 0.2, 0.2, 10'000'000);
  const auto whole_inside = map_detail::enclosedCells(whole, hits, {true, false, {}});
  const Aabb crop{{6, 2, 0}, {14, 10, 10}};  // x both sides and y min cut into the extent
  const EnclosureFaces faces = EnclosureFaces::ofBuild(crop, false, extent, 0.2);
  ASSERT_EQ(faces.sides, (std::array<bool, 4>{true, true, true, false}));
  const OccupancyGrid grid(map, crop, 0.2, 0.2, 10'000'000);
  const auto inside = map_detail::enclosedCellsPastCuts(
      map, grid, hits, faces, map_detail::pastCuts(crop, extent, faces, 100, 0.2), 10'000'000,
      kDefaultMemoryLimitBytes);
  std::size_t enclosed = 0;
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    const bool in = map_detail::testCellBit(inside, c);
    ASSERT_EQ(in, grid.isFree(c) && map_detail::testPointBit(whole, whole_inside, grid.center(c)))
        << "cell " << c;
    enclosed += in ? 1 : 0;
  }
  EXPECT_GT(enclosed, 1000u);
  const auto at = [&](const std::vector<std::uint64_t>& bits, double x, double y, double z) {
    return map_detail::testCellBit(bits, *grid.cellOf(Vec3(x, y, z)));
  };
  EXPECT_TRUE(at(inside, 10, 5, 5));
  EXPECT_FALSE(at(inside, 10, 2.5, 5));
  EXPECT_TRUE(at(map_detail::enclosedCells(grid, hits, faces), 10, 2.5, 5));
  // A reach short of the extent stops at the crop grown by it.
  const Aabb grown = map_detail::pastCuts(crop, extent, faces, 3, 0.2);
  EXPECT_EQ(grown.min, Vec3(3, 0, 0));
  EXPECT_EQ(grown.max, Vec3(17, 10, 10));
}

// Bounds far taller than the scan: a walk rising through a gap in the tunnel's roof would run
// on through the empty layer above and, on a diagonal, out through a side. The enclosure
// ends at the scan's top, as with bounds that end there, and nothing above it is inside.
TEST(Enclosure, BoundsAboveTheScanEndAtItsTop) {
  const PointCloud cloud = openTunnel([](double x, double a) {
    return std::sin(a) > 0.5 && std::fmod(x, 1.0) < 0.5;  // slots in the roof
  });
  const KdTreeMap map(cloud);
  const int hits = map_detail::enclosureHitsFor(0.7);
  const Aabb extent = boundingBox(cloud);
  const Aabb tall{{0, 0, 3.4}, {20, 10, 30}};
  const EnclosureFaces faces = EnclosureFaces::ofBuild(tall, false, extent, 0.2);
  const OccupancyGrid grid(map, tall, 0.2, 0.2, 10'000'000);
  const Aabb beyond = map_detail::pastCuts(tall, extent, faces, 24, 0.2);
  EXPECT_NEAR(beyond.max.z(), extent.max.z() + 0.2, 1e-9);
  const auto inside = map_detail::enclosedCellsPastCuts(map, grid, hits, faces, beyond, 10'000'000,
                                                        kDefaultMemoryLimitBytes);
  const Aabb low{tall.min, {20, 10, beyond.max.z()}};
  const OccupancyGrid low_grid(map, low, 0.2, 0.2, 10'000'000);
  const auto low_inside = map_detail::enclosedCells(low_grid, hits, faces);
  std::size_t in_tube = 0, in_tube_tall = 0;
  const auto plain = map_detail::enclosedCells(grid, hits, faces);
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    const Vec3 p = grid.center(c);
    const bool expected = p.z() < beyond.max.z() && grid.isFree(c) &&
                          map_detail::testPointBit(low_grid, low_inside, p);
    ASSERT_EQ(map_detail::testCellBit(inside, c), expected) << p.transpose();
    const bool tube = std::hypot(p.y() - 5, p.z() - 5) < 1.2 && p.x() > 3 && p.x() < 17;
    in_tube += tube && expected ? 1 : 0;
    in_tube_tall += tube && map_detail::testCellBit(plain, c) ? 1 : 0;
  }
  EXPECT_GT(in_tube, 1000u);
  EXPECT_LT(in_tube_tall, in_tube);  // what the tall bounds cost the tube
}

// A room (walls and a floor; the top is the ceiling plane) that the crop cuts in half: its
// far wall lies past the cut, and the half in the crop stays enclosed.
TEST(Enclosure, RoomCutByACropStaysEnclosed) {
  PointCloud cloud;
  const auto wall = [&](auto at) {
    for (double u = 0; u <= 10; u += 0.05)
      for (double v = 0; v <= 3; v += 0.05) cloud.points.push_back(at(u, v).template cast<float>());
  };
  wall([](double u, double v) { return Vec3(0, u, v); });
  wall([](double u, double v) { return Vec3(10, u, v); });
  wall([](double u, double v) { return Vec3(u, 0, v); });
  wall([](double u, double v) { return Vec3(u, 10, v); });
  for (double x = 0; x <= 10; x += 0.05)
    for (double y = 0; y <= 10; y += 0.05) cloud.points.emplace_back(float(x), float(y), 0.f);
  const KdTreeMap map(cloud);
  const Aabb extent = boundingBox(cloud);
  const Aabb crop{{-0.1, -0.1, 0}, {5, 10.1, 3}};
  const EnclosureFaces faces = EnclosureFaces::ofBuild(crop, false, extent, 0.2);
  ASSERT_EQ(faces.sides, (std::array<bool, 4>{false, true, false, false}));
  const OccupancyGrid grid(map, crop, 0.2, 0.2, 10'000'000);
  const auto inside = map_detail::enclosedCellsPastCuts(
      map, grid, map_detail::enclosureHitsFor(0.7), faces,
      map_detail::pastCuts(crop, extent, faces, 20, 0.2), 10'000'000, kDefaultMemoryLimitBytes);
  for (const double x : {1.0, 3.0, 4.8})
    EXPECT_TRUE(map_detail::testCellBit(inside, *grid.cellOf(Vec3(x, 5, 1.5)))) << x;
}

TEST(Enclosure, CutSidesAreThoseInsideTheMap) {
  const Aabb map{{0, 0, 0}, {10, 10, 3}};
  EXPECT_EQ(EnclosureFaces::cutSides({{-0.2, -0.2, 0}, {10.2, 10.2, 3}}, map, 0.1),
            (std::array<bool, 4>{false, false, false, false}));
  EXPECT_EQ(EnclosureFaces::cutSides({{2, -0.2, 0}, {10.2, 8, 3}}, map, 0.1),
            (std::array<bool, 4>{true, false, false, true}));
}

TEST(OccupancyGridHelpers, LargestComponentAndStepsMatchPlainSearches) {
  const Scene scene = generateScene("cave");
  const KdTreeMap map(scene.cloud);
  const OccupancyGrid grid(map, scene.bounds, 0.3, 0.25, 10'000'000);
  // Components by a plain flood over face neighbours.
  std::vector<int> label(grid.cellCount(), -1);
  std::vector<std::size_t> sizes;
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    if (!grid.isFree(c) || label[c] >= 0) continue;
    const int id = int(sizes.size());
    std::vector<std::size_t> stack{c};
    label[c] = id;
    std::size_t n = 0;
    while (!stack.empty()) {
      const std::size_t x = stack.back();
      stack.pop_back();
      ++n;
      grid.forEachFaceNeighbour(x, [&](std::size_t y) {
        if (label[y] < 0) {
          label[y] = id;
          stack.push_back(y);
        }
      });
    }
    sizes.push_back(n);
  }
  ASSERT_GT(sizes.size(), 1u);  // the tunnels and the space around the rock
  const int best = int(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  const auto largest = grid.largestComponent(grid.freeBits());
  for (std::size_t c = 0; c < grid.cellCount(); ++c)
    ASSERT_EQ(map_detail::testCellBit(largest, c), label[c] == best) << c;

  const auto steps = grid.stepsToOccupied();
  const auto& dims = grid.dims();
  std::vector<std::size_t> occupied;
  for (std::size_t o = 0; o < grid.cellCount(); ++o)
    if (!grid.isFree(o)) occupied.push_back(o);
  for (std::size_t c = 0; c < grid.cellCount(); c += 97) {
    if (!grid.isFree(c)) {
      ASSERT_EQ(steps[c], 0);
      continue;
    }
    // The least city-block distance to a cell that is not free, by brute force.
    const auto p = grid.coords(c);
    long best_d = 255;
    for (const std::size_t o : occupied) {
      const auto q = grid.coords(o);
      const long d = std::labs(long(p[0]) - long(q[0])) + std::labs(long(p[1]) - long(q[1])) +
                     std::labs(long(p[2]) - long(q[2]));
      best_d = std::min(best_d, d);
    }
    ASSERT_EQ(long(steps[c]), best_d) << "cell " << c << " of " << dims[0] << "x" << dims[1];
  }
}

}  // namespace
}  // namespace skelgraph
