// End-to-end tests: build skeletons of generated scenes and check real properties of them.

#include "skeleton_checks.hpp"

#include "map/occupancy_grid.hpp"
#include "skelgraph/evaluate.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>

namespace skelgraph {
namespace {

using testing::cyclomaticNumber;
using testing::graphIsCollisionFree;
using testing::probeCoverage;

struct Built {
  Scene scene;
  BuildResult result;
};

Built buildScene(const std::string& name, SceneOptions options = {}) {
  Built b;
  b.scene = generateScene(name, options);
  PipelineOptions pipeline;
  pipeline.bounds = b.scene.bounds;
  b.result = buildFromCloud(b.scene.cloud, preset(b.scene.preset), pipeline);
  return b;
}

void expectHealthy(const Built& b, double min_coverage) {
  const SkeletonGraph& g = b.result.graph;
  const KdTreeMap map(b.scene.cloud);
  const double margin = preset(b.scene.preset).search_margin;
  EXPECT_TRUE(graphIsCollisionFree(g, map, margin));
  EXPECT_EQ(g.connectedComponents(), 1u);
  std::vector<Vec3> missed;
  const double coverage = probeCoverage(g, map, b.scene.probes, margin, 6.0, &missed);
  EXPECT_GE(coverage, min_coverage) << "missed " << missed.size() << " probes, first at "
                                    << (missed.empty() ? Vec3::Zero() : missed[0]).transpose();
  // Every vertex in the space the scene encloses (the evaluation's inside mode), and the
  // enclosed free space covered.
  EvalOptions eval;
  eval.inside = true;
  eval.queries = 0;
  eval.coverage_samples = 300;
  const EvalReport report = evaluate(g, map, eval);
  EXPECT_EQ(report.vertices_outside, 0u) << "of " << g.vertices.size();
  EXPECT_GE(report.coverage, 0.97);
}

TEST(SkeletonScenes, Maze60mIsConnectedCollisionFreeAndReachesEveryCorridor) {
  const Built b = buildScene("maze");
  const GraphCounts c = b.result.graph.counts();
  EXPECT_GE(c.nodes + c.gates, 200u);
  EXPECT_LE(c.nodes + c.gates, 2000u);
  EXPECT_TRUE(b.result.graph.meta.complete);
  expectHealthy(b, 1.0);
  // The maze has loops: the graph must close cycles too.
  ASSERT_GT(b.scene.loops, 0u);
  EXPECT_GE(cyclomaticNumber(b.result.graph), long(b.scene.loops) / 3);
  // One re-seeded pocket lies behind corners no segment from the graph sees past: it is
  // joined along a grid path (and the graph is one piece, checked above).
  double grid_bridges = -1;
  for (const auto& [name, value] : b.result.graph.meta.stats)
    if (name == "grid_bridges_added") grid_bridges = value;
  EXPECT_GE(grid_bridges, 1.0);
}

TEST(SkeletonScenes, MazeWithoutScannedFloorUsesTheArtificialFloor) {
  SceneOptions options;
  options.size = 30;
  options.with_floor = false;
  const Built b = buildScene("maze", options);
  expectHealthy(b, 1.0);
}

TEST(SkeletonScenes, OfficeReachesEveryRoom) {
  expectHealthy(buildScene("office"), 1.0);
}

TEST(SkeletonScenes, MultistoreyReachesEveryStorey) {
  const Built b = buildScene("multistorey");
  expectHealthy(b, 0.9);
  for (double floor_z : b.scene.storey_floors) {
    std::size_t on_storey = 0;
    for (const auto& v : b.result.graph.vertices) {
      on_storey += v.position.z() > floor_z && v.position.z() < floor_z + 2.8;
    }
    EXPECT_GE(on_storey, 5u) << "storey at z=" << floor_z;
  }
}

TEST(SkeletonScenes, CaveSkeletonStaysInsideTheClosedTunnels) {
  // The space outside a scanned cave looks free in a point cloud; neither the automatic
  // start nor re-seeding may put the skeleton there.
  const Built b = buildScene("cave");
  expectHealthy(b, 0.9);
  const double margin = preset("cave").search_margin;
  const KdTreeMap map(b.scene.cloud);
  const map_detail::OccupancyGrid grid(map, b.scene.bounds, margin, margin, std::size_t(1) << 30);
  std::vector<char> inside(grid.cellCount(), 0);
  std::vector<std::size_t> queue{*grid.cellOf(b.scene.start)};
  inside[queue[0]] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    grid.forEachStep(queue[head], [&](std::size_t next, double, const auto&) {
      if (!inside[next]) {
        inside[next] = 1;
        queue.push_back(next);
      }
    });
  }
  std::size_t outside = 0;
  for (const auto& v : b.result.graph.vertices) {
    const auto cell = grid.cellOf(v.position);
    outside += !cell || !inside[*cell];
  }
  EXPECT_EQ(outside, 0u) << "of " << b.result.graph.vertices.size() << " vertices";
}

TEST(SkeletonScenes, SameInputGivesByteIdenticalGraph) {
  SceneOptions options;
  options.size = 30;
  const Built a = buildScene("maze", options);
  const Built b = buildScene("maze", options);
  EXPECT_EQ(graphToJson(a.result.graph, false), graphToJson(b.result.graph, false));
  EXPECT_GT(a.result.graph.vertices.size(), 20u);
}

}  // namespace
}  // namespace skelgraph
