// The automatic start on open ground under a high ceiling: the point of largest clearance
// lies where no node ray reaches the map, so the build starts at the best point that sees
// the map in enough directions instead of refusing. And open ground whose every node sees
// only the ground (no frontier: its rays either hit the ground or reach nothing) is covered
// by re-seeding from its nodes, which sit a margin above the ground. The online skeleton
// starts as the build does.

#include "skelgraph/evaluate.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/online_skeleton.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/pipeline.hpp"

#include <gtest/gtest.h>

namespace {

using namespace skelgraph;

// Open ground 40 m square, 9 m below the top of the bounds.
const Aabb kOpenGroundBounds{Vec3(0, 0, 0), Vec3(40, 40, 9)};

PointCloud openGroundUnderAHighCeiling() {
  PointCloud cloud;
  // The ground, a hair lower at the first corner: the start search's best point (its
  // clearance just under the ray length, above the ground) is in that corner, 0.25 m from two
  // sides of the bounds, where fewer than 4 of a node's rays meet the map.
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j)
      cloud.points.push_back(Vec3f(0.1f * i, 0.1f * j, i < 4 && j < 4 ? -0.05f : 0.0f));
  // Walls in the far corner; everything else is open ground.
  for (int i = 0; i <= 30; ++i)
    for (int k = 0; k <= 25; ++k) {
      cloud.points.push_back(Vec3f(35.0f + 0.1f * i, 35.0f, 0.1f * k));
      cloud.points.push_back(Vec3f(35.0f, 35.0f + 0.1f * i, 0.1f * k));
    }
  return cloud;
}

TEST(StartFallback, OpenGroundUnderAHighCeilingStillBuilds) {
  PipelineOptions options;
  options.bounds = kOpenGroundBounds;
  const BuildResult result =
      buildFromCloud(openGroundUnderAHighCeiling(), preset("outdoor"), options);
  EXPECT_GT(result.graph.vertices.size(), 10u);
  // Not the corner's point, which no node could grow from.
  EXPECT_GT(result.graph.meta.start.x() + result.graph.meta.start.y(), 2.0);
}

// The online skeleton starts the same way, where it would otherwise stay empty at every
// update.
TEST(StartFallback, TheOnlineSkeletonStartsThereToo) {
  const SkeletonParams params = preset("outdoor");
  OnlineSkeleton online(params, kOpenGroundBounds);
  online.addPoints(openGroundUnderAHighCeiling());
  const SkeletonGraph& graph = online.graph();
  EXPECT_GT(graph.vertices.size(), 10u);
  EXPECT_GT(graph.meta.start.x() + graph.meta.start.y(), 2.0);
  EvalOptions validity_only;
  validity_only.queries = 0;
  validity_only.coverage_samples = 0;
  const EvalReport report = evaluate(graph, online.map(), validity_only);
  EXPECT_EQ(report.invalid_vertices, 0u);
  EXPECT_EQ(report.invalid_edges, 0u);
}

// Flat ground 40 m square, sampled at 0.1 m, the top of the bounds 9 m above it: a node's
// rays meet only the ground, so the graph comes from re-seeding alone. It used to stop at the
// start (the fill that finds the re-seeding's candidates began at the start's grid cell,
// whose centre is closer than a margin to the ground).
TEST(StartFallback, OpenGroundWithoutFrontiersIsCoveredByReseeding) {
  PointCloud cloud;
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j) cloud.points.push_back(Vec3f(0.1f * i, 0.1f * j, 0.0f));
  PipelineOptions options;
  options.bounds = Aabb{Vec3(0, 0, -0.15), Vec3(40, 40, 9)};
  options.start = Vec3(20, 20, 0.8);
  const SkeletonParams params = preset("outdoor");
  const BuildResult result = buildFromCloud(cloud, params, options);
  ASSERT_GT(result.graph.vertices.size(), 100u);
  EXPECT_EQ(result.graph.connectedComponents(), 1u);
  // Valid, and the queries over the ground find their paths.
  const KdTreeMap map(cloud);
  EvalOptions eval;
  eval.queries = 50;
  eval.coverage_samples = 500;
  const EvalReport report = evaluate(result.graph, map, eval);
  EXPECT_EQ(report.invalid_vertices, 0u);
  EXPECT_EQ(report.invalid_edges, 0u);
  EXPECT_GE(report.success_rate, 0.98);
  // The automatic start finds its way too.
  options.start.reset();
  EXPECT_GT(buildFromCloud(cloud, params, options).graph.vertices.size(), 100u);
}

}  // namespace
