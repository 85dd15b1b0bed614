// The voxel distance field against brute force: the distance transform on random grids
// (exact squared distances, features that attain them), and the map's contract on random
// clouds (exact at voxel centres, a lower bound everywhere, real obstacle points).

#include "map/distance_transform.hpp"
#include "skelgraph/voxel_distance_map.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>

using skelgraph::Aabb;
using skelgraph::PointCloud;
using skelgraph::Vec3;
using skelgraph::Vec3f;
using skelgraph::VoxelDistanceMap;
namespace md = skelgraph::map_detail;

namespace {

struct Grid {
  std::array<int, 3> dims;
  std::vector<std::uint32_t> squared, feature;
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims[0]) * (std::size_t(j) + std::size_t(dims[1]) * k);
  }
};

Grid randomGrid(std::array<int, 3> dims, double density, std::mt19937& rng) {
  Grid g{dims, {}, {}};
  const std::size_t n = std::size_t(dims[0]) * dims[1] * dims[2];
  g.squared.assign(n, md::kInfiniteSquared);
  g.feature.assign(n, md::kInfiniteSquared);
  std::bernoulli_distribution occupied(density);
  for (std::size_t v = 0; v < n; ++v)
    if (occupied(rng)) {
      g.squared[v] = 0;
      g.feature[v] = std::uint32_t(v);  // label = own index, so the feature can be checked
    }
  return g;
}

void expectExactTransform(const Grid& input) {
  Grid out = input;
  md::squaredDistanceTransform(out.dims, out.squared, out.feature);
  const auto [nx, ny, nz] = input.dims;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
        for (int c = 0; c < nz; ++c)
          for (int b = 0; b < ny; ++b)
            for (int a = 0; a < nx; ++a)
              if (input.squared[input.index(a, b, c)] == 0) {
                const std::uint64_t d =
                    std::uint64_t((a - i) * (a - i) + (b - j) * (b - j) + (c - k) * (c - k));
                best = std::min(best, d);
              }
        const std::size_t v = input.index(i, j, k);
        if (best == std::numeric_limits<std::uint64_t>::max()) {
          EXPECT_EQ(out.squared[v], md::kInfiniteSquared);
          EXPECT_EQ(out.feature[v], md::kInfiniteSquared);
          continue;
        }
        ASSERT_EQ(out.squared[v], best) << "voxel " << i << "," << j << "," << k;
        // The feature is an occupied voxel at exactly that distance.
        const std::uint32_t f = out.feature[v];
        ASSERT_EQ(input.squared[f], 0u);
        const int fi = int(f % nx), fj = int(f / nx % ny), fk = int(f / (std::size_t(nx) * ny));
        EXPECT_EQ(std::uint64_t((fi - i) * (fi - i) + (fj - j) * (fj - j) + (fk - k) * (fk - k)),
                  best);
      }
}

double bruteDistance(const PointCloud& cloud, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3f& q : cloud.points) best = std::min(best, (q.cast<double>() - p).norm());
  return best;
}

PointCloud randomCloud(std::size_t n, const Aabb& box, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i)
    c.points.push_back(
        (box.min + box.extent().cwiseProduct(Vec3(u(rng), u(rng), u(rng)))).cast<float>());
  return c;
}

}  // namespace

TEST(DistanceTransform, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(7);
  for (const double density : {0.005, 0.05, 0.3, 0.9})
    for (const std::array<int, 3> dims :
         {std::array{9, 7, 5}, std::array{1, 13, 4}, std::array{16, 1, 1}, std::array{6, 6, 11}})
      expectExactTransform(randomGrid(dims, density, rng));
}

TEST(DistanceTransform, EmptyAndSingleVoxelGrids) {
  std::mt19937 rng(1);
  expectExactTransform(randomGrid({5, 4, 3}, 0.0, rng));  // no obstacle: all infinite
  Grid one = randomGrid({8, 8, 8}, 0.0, rng);
  one.squared[one.index(7, 0, 3)] = 0;
  one.feature[one.index(7, 0, 3)] = std::uint32_t(one.index(7, 0, 3));
  expectExactTransform(one);
}

TEST(VoxelDistanceMap, ExactAtCentresLowerBoundEverywhere) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  const Aabb region{{0, 0, 0}, {2.0, 1.5, 1.0}};
  for (const double res : {0.1, 0.25}) {
    for (const std::size_t n : {std::size_t(1), std::size_t(5), std::size_t(60)}) {
      // Some points outside the region too: they are projected, the bound must still hold.
      const PointCloud cloud = randomCloud(n, {{-0.5, -0.5, -0.5}, {2.5, 2.0, 1.5}}, rng);
      const VoxelDistanceMap map(cloud, region, res);
      EXPECT_LE(map.pointOffset(), std::sqrt(3.0) / 2 * res + 1e-5);
      // D(c) is the exact distance to the nearest occupied voxel centre.
      std::vector<Vec3> occupied;
      for (const Vec3f& q : cloud.points) {
        Vec3 c = q.cast<double>();
        for (int a = 0; a < 3; ++a) {
          const double hi = map.origin()[a] + map.dims()[a] * res;
          c[a] = std::clamp(c[a], map.origin()[a], hi);
          const int cell =
              std::clamp(int(std::floor((c[a] - map.origin()[a]) / res)), 0, map.dims()[a] - 1);
          c[a] = map.origin()[a] + (cell + 0.5) * res;
        }
        occupied.push_back(c);
      }
      for (int k = 0; k < map.dims()[2]; ++k)
        for (int j = 0; j < map.dims()[1]; ++j)
          for (int i = 0; i < map.dims()[0]; ++i) {
            const Vec3 c = map.voxelCentre(i, j, k);
            double best = std::numeric_limits<double>::infinity();
            for (const Vec3& o : occupied) best = std::min(best, (o - c).norm());
            ASSERT_NEAR(map.centreDistance(i, j, k), best, 1e-9);
            ASSERT_LT(map.feature(i, j, k), cloud.size());
          }
      // A lower bound at random points inside, near and far outside the grid; nearest()
      // returns a real obstacle point.
      for (int t = 0; t < 3000; ++t) {
        const Vec3 p(-2 + 6 * u(rng), -2 + 5.5 * u(rng), -2 + 5 * u(rng));
        const double truth = bruteDistance(cloud, p);
        const auto nearest = map.nearest(p);
        ASSERT_LE(nearest.distance, truth + 1e-9) << "at " << p.transpose();
        ASSERT_LE(map.distance(p), truth + 1e-9);
        EXPECT_EQ(nearest.distance, map.distance(p));
        const Vec3f got = nearest.point.cast<float>();
        EXPECT_NE(std::find(cloud.points.begin(), cloud.points.end(), got), cloud.points.end());
      }
    }
  }
}

TEST(VoxelDistanceMap, ExactAtCentresWhenPointsAreVoxelCentres) {
  // OctoMap-style input: obstacle points at voxel centres make h (nearly) zero and the
  // distance at voxel centres exact.
  const double res = 0.2;
  const Aabb region{{0, 0, 0}, {2, 2, 2}};
  PointCloud cloud;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(0, 9);
  for (int n = 0; n < 12; ++n)
    cloud.points.push_back(Vec3f(float((cell(rng) + 0.5) * res), float((cell(rng) + 0.5) * res),
                                 float((cell(rng) + 0.5) * res)));
  const VoxelDistanceMap map(cloud, region, res);
  EXPECT_LT(map.pointOffset(), 1e-5);
  for (int k = 1; k + 1 < map.dims()[2]; ++k)
    for (int j = 1; j + 1 < map.dims()[1]; ++j)
      for (int i = 1; i + 1 < map.dims()[0]; ++i) {
        const Vec3 c = map.voxelCentre(i, j, k);
        EXPECT_NEAR(map.distance(c), bruteDistance(cloud, c), 2e-5);
      }
}

TEST(VoxelDistanceMap, EmptyCloudIsInfinitelyFar) {
  const VoxelDistanceMap map(PointCloud{}, {{0, 0, 0}, {1, 1, 1}}, 0.25);
  EXPECT_TRUE(std::isinf(map.distance(Vec3(0.5, 0.5, 0.5))));
  EXPECT_TRUE(std::isinf(map.nearest(Vec3(3, 3, 3)).distance));
}

TEST(VoxelDistanceMap, MemoryIsComputedCheckedAndReported) {
  const Aabb region{{0, 0, 0}, {10, 10, 2}};
  PointCloud cloud;
  cloud.points.push_back(Vec3f(1, 1, 1));
  // 102 x 102 x 22 voxels at 0.1 m, 8 bytes each, plus 12 bytes per point.
  const std::size_t expected = std::size_t(102) * 102 * 22 * 8 + 12;
  EXPECT_EQ(VoxelDistanceMap::estimateMemoryBytes(1, region, 0.1), expected);
  const VoxelDistanceMap map(cloud, region, 0.1);
  EXPECT_EQ(map.memoryBytes(), expected);
  try {
    VoxelDistanceMap(cloud, region, 0.1, expected - 1);
    FAIL() << "expected a MemoryLimitError";
  } catch (const skelgraph::MemoryLimitError& e) {
    EXPECT_EQ(e.neededBytes(), expected);
    EXPECT_NE(std::string(e.what()).find("voxel distance field"), std::string::npos);
  }
  EXPECT_THROW(VoxelDistanceMap(cloud, region, 0.0), std::invalid_argument);
  EXPECT_THROW(VoxelDistanceMap(cloud, {{0, 0, 0}, {1, 0, 1}}, 0.1), std::invalid_argument);
  EXPECT_THROW(VoxelDistanceMap(cloud, {{0, 0, 0}, {1e4, 1, 1}}, 0.1), std::invalid_argument);
}
