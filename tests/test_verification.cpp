// Frontier verification on tiny synthetic maps with known answers.

#include "skeleton/directions.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skeleton/polyhedron_store.hpp"
#include "skeleton/verification.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <gtest/gtest.h>

namespace skelgraph::detail {
namespace {

// A wall of points at x = wall_x (y, z in [-3, 3]), 5 cm apart.
PointCloud wallAt(double wall_x) {
  PointCloud cloud;
  for (double y = -3; y <= 3; y += 0.05)
    for (double z = -3; z <= 3; z += 0.05)
      cloud.points.emplace_back(float(wall_x), float(y), float(z));
  return cloud;
}

struct Fixture {
  explicit Fixture(double wall_x) : map(wallAt(wall_x)), field(map, bounds(), params()) {}
  static SkeletonParams params() {
    SkeletonParams p;  // margin 0.25, cut-off 5, creation threshold 1
    p.artificial_floor = false;
    return p;
  }
  static Aabb bounds() { return {Vec3(-10, -10, -10), Vec3(10, 10, 10)}; }
  KdTreeMap map;
  ObstacleField field;
  PolyhedronStore polyhedra{1.0};
};

TEST(Verification, OpenSpaceGivesHalfTheCutOff) {
  Fixture f(-9.0);  // wall behind, far away
  const auto c = verifyFrontierDirection(f.field, f.polyhedra, Fixture::params(), Vec3(0, 0, 0),
                                         Vec3(1, 0, 0));
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->x(), 2.5, 1e-9);
}

TEST(Verification, FarHitGivesTheMidpoint) {
  Fixture f(3.0);  // the ray stops a margin before the wall: hit at about 2.75
  const auto c = verifyFrontierDirection(f.field, f.polyhedra, Fixture::params(), Vec3(0, 0, 0),
                                         Vec3(1, 0, 0));
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->x(), 0.5 * (3.0 - 0.25), 0.02);
}

TEST(Verification, NearHitIsInvalid) {
  Fixture f(1.1);  // hit at 0.85 < frontier_creation_threshold 1.0
  EXPECT_FALSE(verifyFrontierDirection(f.field, f.polyhedra, Fixture::params(), Vec3(0, 0, 0),
                                       Vec3(1, 0, 0)));
}

TEST(Verification, StartTooCloseIsInvalid) {
  Fixture f(0.6);  // the start 0.5 out is 0.1 from the wall
  EXPECT_FALSE(verifyFrontierDirection(f.field, f.polyhedra, Fixture::params(), Vec3(0, 0, 0),
                                       Vec3(1, 0, 0)));
}

TEST(Verification, CandidateOutsideBoundsIsInvalid) {
  Fixture f(-9.0);
  EXPECT_FALSE(verifyFrontierDirection(f.field, f.polyhedra, Fixture::params(), Vec3(8.5, 0, 0),
                                       Vec3(1, 0, 0)));
}

TEST(Verification, ExistingPolyhedronStopsTheRay) {
  Fixture f(-9.0);
  // A cube-like star polyhedron centred at x = 3.5, half-size ~0.8: the ray hits it at ~2.7.
  const DirectionMesh mesh = makeDirectionMesh(50);
  Polyhedron poly;
  poly.center = Vec3(3.5, 0, 0);
  for (const auto& d : mesh.directions) poly.vertices.push_back(poly.center + 0.8 * d);
  poly.facets = mesh.triangles;
  poly.finalize();
  f.polyhedra.add(poly);
  const auto c = verifyFrontierDirection(f.field, f.polyhedra, Fixture::params(), Vec3(0, 0, 0),
                                         Vec3(1, 0, 0));
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->x(), 0.5 * (2.7 - 0.25), 0.05);
}

}  // namespace
}  // namespace skelgraph::detail
