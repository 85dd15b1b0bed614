// Convex corridors against brute force over every cloud point, on generated scenes: no
// point strictly inside any polytope, the centre strictly inside, the node's clearance ball
// inside, every obstacle plane through a cloud point; and the JSON file.

#include "skelgraph/convex_corridor.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skelgraph {
namespace {

// Slack for rounding in the brute-force dot products (the planes are exact through points).
constexpr double kEps = 1e-9;

struct Built {
  Scene scene;
  SkeletonGraph graph;
};

Built buildScene(const std::string& name, double size) {
  SceneOptions options;
  options.size = size;
  Built b{generateScene(name, options), {}};
  PipelineOptions pipeline;
  pipeline.bounds = b.scene.bounds;
  b.graph = buildFromCloud(b.scene.cloud, preset(b.scene.preset), pipeline).graph;
  return b;
}

// Largest row of A p - b: < 0 strictly inside, >= 0 on or outside.
double worstRow(const ConvexCorridor& c, const Vec3& p) {
  return (c.A * p - c.b).maxCoeff();
}

void checkCorridors(const Built& b, double radius) {
  CorridorOptions options;
  options.radius_m = radius;
  const std::vector<ConvexCorridor> corridors = convexCorridors(b.scene.cloud, b.graph, options);
  ASSERT_EQ(corridors.size(), b.graph.counts().nodes);
  const KdTreeMap map(b.scene.cloud);
  const double r = radius > 0 ? radius : defaultCorridorRadius(b.graph);
  std::uint32_t previous = 0;
  for (std::size_t k = 0; k < corridors.size(); ++k) {
    const ConvexCorridor& c = corridors[k];
    SCOPED_TRACE("node " + std::to_string(c.vertex_id));
    if (k > 0) EXPECT_GT(c.vertex_id, previous);
    previous = c.vertex_id;
    const Vertex& v = b.graph.vertices.at(c.vertex_id);
    ASSERT_EQ(v.kind, VertexKind::Node);
    EXPECT_EQ(c.center, v.position);
    ASSERT_EQ(c.A.rows(), c.b.size());
    ASSERT_EQ(std::size_t(c.A.rows()), c.obstacle_planes + 6);
    for (Eigen::Index row = 0; row < c.A.rows(); ++row) {
      EXPECT_NEAR(c.A.row(row).norm(), 1.0, 1e-12);
    }
    // Brute force: every point of the cloud on or outside the polytope.
    for (std::size_t i = 0; i < b.scene.cloud.size(); ++i) {
      const Vec3 p = b.scene.cloud.points[i].cast<double>();
      ASSERT_GE(worstRow(c, p), -kEps) << "cloud point " << i << " " << p.transpose();
    }
    EXPECT_LT(worstRow(c, c.center), 0.0);
    // Obstacle planes: through a cloud point, normal along centre -> point, at least the
    // exact nearest-obstacle distance (and so the node's clearance) from the centre.
    const double nearest = map.nearest(c.center).distance;
    EXPECT_GE(nearest + kEps, v.clearance);
    for (std::size_t row = 0; row < c.obstacle_planes; ++row) {
      const auto r_i = Eigen::Index(row);
      const Vec3 n = c.A.row(r_i).transpose();
      const double distance = c.b[r_i] - n.dot(c.center);
      EXPECT_GE(distance, nearest - kEps);
      const Vec3 foot = c.center + distance * n;  // the plane's point must be a cloud point
      EXPECT_LT((map.nearest(foot).point - foot).norm(), 1e-6) << foot.transpose();
    }
    // The box: clipped to the bounds, and within radius / sqrt(3) (or the clearance).
    const double half = std::max(r / std::sqrt(3.0), v.clearance);
    for (int axis = 0; axis < 3; ++axis) {
      const auto row = Eigen::Index(c.obstacle_planes) + 2 * axis;
      EXPECT_EQ(c.b[row], std::min(c.center[axis] + half, b.graph.meta.bounds.max[axis]));
      EXPECT_EQ(-c.b[row + 1], std::max(c.center[axis] - half, b.graph.meta.bounds.min[axis]));
    }
  }
}

TEST(ConvexCorridor, MazeCorridorsHoldNoPointAgainstBruteForce) {
  checkCorridors(buildScene("maze", 18), 0);
}

TEST(ConvexCorridor, OfficeCorridorsWithSmallAndLargeRadius) {
  const Built b = buildScene("office", 0);
  checkCorridors(b, 1.0);
  checkCorridors(b, 8.0);
}

TEST(ConvexCorridor, CaveAndForestCorridors) {
  checkCorridors(buildScene("cave", 0), 0);
  checkCorridors(buildScene("forest", 20), 3.0);
}

TEST(ConvexCorridor, HandMadeCases) {
  // One point ahead on +x: one plane x <= 1 through it, then the cap cube.
  PointCloud cloud;
  cloud.points = {Vec3f(1, 0, 0), Vec3f(2, 0.5f, 0), Vec3f(10, 0, 0)};
  const CorridorBuilder builder(cloud);
  const ConvexCorridor c = builder.build(Vec3::Zero(), 3 * std::sqrt(3.0), std::nullopt);
  ASSERT_EQ(c.obstacle_planes, 1u);  // (2, 0.5, 0) lies beyond x = 1
  EXPECT_EQ(c.A.row(0), Eigen::RowVector3d(1, 0, 0));
  EXPECT_EQ(c.b[0], 1.0);
  EXPECT_NEAR(c.b[1], 3.0, 1e-12);  // +x cap
  EXPECT_NEAR(c.b[2], 3.0, 1e-12);  // -x cap
  // An empty cloud gives the box alone; a centre on a point is refused.
  const PointCloud empty;
  EXPECT_EQ(CorridorBuilder(empty).build(Vec3::Zero(), 1.0, std::nullopt).obstacle_planes, 0u);
  EXPECT_THROW(builder.build(Vec3(1, 0, 0), 1.0, std::nullopt), std::invalid_argument);
  EXPECT_THROW(builder.build(Vec3::Zero(), 0.0, std::nullopt), std::invalid_argument);
  EXPECT_THROW(CorridorBuilder(cloud, 8), MemoryLimitError);
}

TEST(ConvexCorridor, JsonHoldsTheExactNumbers) {
  const Built b = buildScene("maze", 12);
  const std::vector<ConvexCorridor> corridors = convexCorridors(b.scene.cloud, b.graph);
  const std::string text = corridorsToJson(corridors);
  EXPECT_EQ(text, corridorsToJson(convexCorridors(b.scene.cloud, b.graph)));  // deterministic
  const nlohmann::json j = nlohmann::json::parse(text);
  ASSERT_EQ(j.size(), 1u);
  ASSERT_EQ(j["corridors"].size(), corridors.size());
  for (std::size_t k = 0; k < corridors.size(); ++k) {
    const auto& jc = j["corridors"][k];
    const ConvexCorridor& c = corridors[k];
    EXPECT_EQ(jc["id"].get<std::uint32_t>(), c.vertex_id);
    for (int axis = 0; axis < 3; ++axis)
      EXPECT_EQ(jc["center"][axis].get<double>(), c.center[axis]);
    ASSERT_EQ(jc["A"].size(), std::size_t(c.A.rows()));
    ASSERT_EQ(jc["b"].size(), std::size_t(c.b.size()));
    for (Eigen::Index row = 0; row < c.A.rows(); ++row) {
      ASSERT_EQ(jc["A"][row].size(), 3u);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(jc["A"][row][axis].get<double>(), c.A(row, axis));
      }
      EXPECT_EQ(jc["b"][row].get<double>(), c.b[row]);
    }
  }
}

}  // namespace
}  // namespace skelgraph
