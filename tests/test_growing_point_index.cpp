// The index of a growing map against one index over all its points: distances, ray casts
// and lattice classification the same after every addition.

#include "map/growing_point_index.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace skelgraph {
namespace {

TEST(GrowingPointIndex, AnswersAsOneIndexOverAllThePoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 10);
  std::uniform_real_distribution<double> v(-1, 11);
  map_detail::GrowingPointIndex growing;
  EXPECT_EQ(growing.distance(Vec3(1, 2, 3)), std::numeric_limits<double>::infinity());
  PointCloud all;
  std::size_t most_levels = 0;
  for (int step = 0; step < 12; ++step) {
    std::vector<Vec3f> batch;
    const int count = step % 3 == 0 ? 400 : 60;
    for (int i = 0; i < count; ++i) batch.emplace_back(u(rng), u(rng), 0.3f * u(rng));
    growing.add(batch);
    ASSERT_NE(growing.newest(), nullptr);
    ASSERT_EQ(growing.newest()->cloud().points, batch);  // the addition alone
    all.points.insert(all.points.end(), batch.begin(), batch.end());
    ASSERT_EQ(growing.size(), all.size());
    most_levels = std::max(most_levels, growing.levels());
    const KdTreeMap one(all);
    for (int q = 0; q < 200; ++q) {
      const Vec3 p(v(rng), v(rng), 0.3 * v(rng));
      ASSERT_DOUBLE_EQ(growing.distance(p), one.distance(p));
      ASSERT_DOUBLE_EQ(growing.nearest(p).distance, one.nearest(p).distance);
      ASSERT_DOUBLE_EQ(growing.distanceUpTo(p, 0.5), one.distanceUpTo(p, 0.5));
      const Vec3 dir = Vec3(v(rng), v(rng), v(rng)).normalized();
      const auto a = growing.castSphere(p, dir, 6.0, 0.3, 0.01);
      const auto b = one.castSphere(p, dir, 6.0, 0.3, 0.01);
      ASSERT_EQ(a.has_value(), b.has_value());
      if (a) ASSERT_DOUBLE_EQ(a->t, b->t);
    }
    std::vector<SphereCast> casts;
    for (int q = 0; q < 50; ++q)
      casts.push_back({Vec3(v(rng), v(rng), 1), Vec3(v(rng), v(rng), v(rng)).normalized(), 5.0});
    std::vector<std::optional<RayContact>> a(casts.size()), b(casts.size());
    growing.castSpheres(casts, 0.25, 0.01, a);
    one.castSpheres(casts, 0.25, 0.01, b);
    for (std::size_t i = 0; i < casts.size(); ++i) {
      ASSERT_EQ(a[i].has_value(), b[i].has_value()) << i;
      if (a[i]) ASSERT_DOUBLE_EQ(a[i]->t, b[i]->t);
    }
    Lattice lattice;
    lattice.origin = Vec3(-0.5, -0.5, -0.2);
    lattice.spacing = 0.25;
    lattice.dims = {44, 44, 14};
    std::vector<std::uint8_t> fa, fb;
    growing.classifyLattice(lattice, 0.3, fa);
    one.classifyLattice(lattice, 0.3, fb);
    ASSERT_EQ(fa, fb) << "step " << step;
  }
  // Merged as they grew: a few indices, not one per addition.
  EXPECT_GE(most_levels, 2u);
  EXPECT_LE(most_levels, 5u);
}

}  // namespace
}  // namespace skelgraph
