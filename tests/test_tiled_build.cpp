// Tiled builds (tiled_build.hpp): the tiles' pieces stitched into one graph that is valid
// against the whole map, as connected as the single build, as good for coverage and
// queries across the seams, of a similar size, and the same whatever the tiles' order.

#include "skeleton_checks.hpp"

#include "skelgraph/evaluate.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/scenes.hpp"
#include "skelgraph/tiled_build.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace skelgraph;

constexpr double kTileSize = 12;

double stat(const SkeletonGraph& graph, const std::string& name) {
  for (const auto& [key, value] : graph.meta.stats)
    if (key == name) return value;
  return NAN;
}

class TiledBuildTest : public ::testing::Test {
 protected:
  // One maze, its single build and one tiled build for the whole suite (builds are slow).
  static void SetUpTestSuite() {
    SceneOptions scene_options;
    scene_options.size = 30;
    scene_ = new Scene(generateScene("maze", scene_options));
    params_ = preset(scene_->preset);
    map_ = new KdTreeMap(scene_->cloud);
    PipelineOptions single;
    single.bounds = scene_->bounds;
    single_ = new SkeletonGraph(buildFromCloud(scene_->cloud, params_, single).graph);
    tiled_ = new SkeletonGraph(buildTiledWith(1, false));
  }

  static void TearDownTestSuite() {
    delete tiled_;
    delete single_;
    delete map_;
    delete scene_;
  }

  static SkeletonGraph buildTiledWith(int workers, bool reverse) {
    TiledBuildOptions options;
    options.tiles.tile_size = kTileSize;
    options.tiles.workers = workers;
    options.tiles.reverse_order = reverse;
    return buildTiled(scene_->cloud, *map_, scene_->bounds, params_, options).graph;
  }

  static EvalReport evaluateGraph(const SkeletonGraph& graph) {
    EvalOptions options;
    options.queries = 100;
    options.coverage_samples = 1000;
    return evaluate(graph, *map_, options);
  }

  static inline Scene* scene_ = nullptr;
  static inline SkeletonParams params_;
  static inline KdTreeMap* map_ = nullptr;
  static inline SkeletonGraph* single_ = nullptr;
  static inline SkeletonGraph* tiled_ = nullptr;
};

TEST(TileBoxes, CoverTheBoundsInEqualRowMajorTiles) {
  Aabb bounds;
  bounds.min = Vec3(-1, 2, 0);
  bounds.max = Vec3(24, 12, 3);
  const std::vector<Aabb> boxes = tileBoxes(bounds, 10);
  ASSERT_EQ(boxes.size(), 3u);  // 3 columns of 25/3 m, one row of 10 m
  EXPECT_DOUBLE_EQ(boxes[0].min.x(), -1);
  EXPECT_DOUBLE_EQ(boxes[2].max.x(), 24);
  EXPECT_DOUBLE_EQ(boxes[0].max.x(), boxes[1].min.x());
  EXPECT_NEAR(boxes[1].extent().x(), 25.0 / 3, 1e-9);
  for (const Aabb& box : boxes) {
    EXPECT_DOUBLE_EQ(box.min.y(), 2);
    EXPECT_DOUBLE_EQ(box.max.y(), 12);
    EXPECT_DOUBLE_EQ(box.min.z(), 0);
    EXPECT_DOUBLE_EQ(box.max.z(), 3);
  }
  EXPECT_EQ(tileBoxes(bounds, 100).size(), 1u);
  EXPECT_EQ(tileBoxes(bounds, 5).size(), 10u);  // exactly 5 tiles of 5 m by 2 of 5 m
  EXPECT_THROW(tileBoxes(bounds, 0), std::invalid_argument);
}

TEST(TileOverlap, DefaultsToTheRayLength) {
  SkeletonParams params;
  params.max_ray_length = 3.5;
  TileOptions tiles;
  EXPECT_DOUBLE_EQ(tileOverlap(tiles, params), 3.5);
  tiles.tile_overlap = 2;
  EXPECT_DOUBLE_EQ(tileOverlap(tiles, params), 2);
}

TEST_F(TiledBuildTest, EveryVertexAndEdgeKeepsTheMarginAgainstTheWholeMap) {
  ASSERT_GT(tiled_->vertices.size(), 0u);
  EXPECT_TRUE(skelgraph::testing::graphIsCollisionFree(*tiled_, *map_, params_.search_margin));
  for (const Vertex& v : tiled_->vertices) EXPECT_TRUE(scene_->bounds.contains(v.position));
}

TEST_F(TiledBuildTest, IsConnectedWhereTheSingleBuildIs) {
  ASSERT_EQ(single_->connectedComponents(), 1u);
  EXPECT_EQ(tiled_->connectedComponents(), 1u);
}

TEST_F(TiledBuildTest, RecordsItsTilesInTheMeta) {
  EXPECT_EQ(stat(*tiled_, "tile_size_m"), kTileSize);
  EXPECT_EQ(stat(*tiled_, "tile_overlap_m"), params_.max_ray_length);
  EXPECT_EQ(stat(*tiled_, "tiles"), double(tileBoxes(scene_->bounds, kTileSize).size()));
  EXPECT_GT(stat(*tiled_, "tile_edges_replaced") + stat(*tiled_, "tile_seam_edges"), 0);
  EXPECT_TRUE(tiled_->meta.bounds.contains(scene_->bounds.min));
  EXPECT_TRUE(tiled_->meta.bounds.contains(scene_->bounds.max));
}

TEST_F(TiledBuildTest, VertexCountIsNearTheSingleBuilds) {
  const double ratio = double(tiled_->vertices.size()) / double(single_->vertices.size());
  EXPECT_GT(ratio, 0.7) << tiled_->vertices.size() << " vs " << single_->vertices.size();
  EXPECT_LT(ratio, 1.3) << tiled_->vertices.size() << " vs " << single_->vertices.size();
}

TEST_F(TiledBuildTest, CoversAndPlansAcrossSeamsLikeTheSingleBuild) {
  const EvalReport single = evaluateGraph(*single_);
  const EvalReport tiled = evaluateGraph(*tiled_);
  EXPECT_EQ(tiled.invalid_vertices, 0u);
  EXPECT_EQ(tiled.invalid_edges, 0u);
  EXPECT_GE(tiled.coverage, single.coverage - 0.03);
  EXPECT_GE(tiled.success_rate, single.success_rate - 0.03);
  EXPECT_LT(tiled.median_length_ratio, single.median_length_ratio + 0.05);

  // The tiled graph's queries are split by its own seams; those that cross one succeed as
  // often as the single build's (split by the same seams).
  ASSERT_EQ(tiled.seam_tile_size, kTileSize);
  EXPECT_GT(tiled.seam_queries, 10u);
  EXPECT_LT(tiled.seam_queries, tiled.queries);
  EXPECT_LE(tiled.seam_queries_found, tiled.seam_queries);
  EXPECT_EQ(single.seam_tile_size, 0.0);
  EXPECT_TRUE(std::isnan(single.seam_success_rate));
  EvalOptions split;
  split.queries = 100;
  split.coverage_samples = 1000;
  split.seam_tile_size = kTileSize;
  const EvalReport single_split = evaluate(*single_, *map_, split);
  EXPECT_EQ(single_split.seam_queries, tiled.seam_queries);  // the same pairs, the same seams
  EXPECT_GE(tiled.seam_success_rate, single_split.seam_success_rate - 0.03);
  EXPECT_GE(tiled.within_tile_success_rate, single_split.within_tile_success_rate - 0.03);
  EXPECT_LT(tiled.seam_median_length_ratio, single_split.seam_median_length_ratio + 0.05);
}

TEST_F(TiledBuildTest, SameBytesForEveryWorkerCountAndTileOrder) {
  const std::string one = graphToJson(*tiled_, false);
  EXPECT_EQ(graphToJson(buildTiledWith(2, false), false), one);
  EXPECT_EQ(graphToJson(buildTiledWith(2, true), false), one);
}

// The seams and the final check on the tiles' own points (no index of the whole map) answer
// as the whole map's index does: the same graph.
TEST_F(TiledBuildTest, TilesOwnPointsCheckTheSeamsAsTheWholeMapDoes) {
  TiledBuildOptions options;
  options.tiles.tile_size = kTileSize;
  EXPECT_EQ(graphToJson(buildTiled(scene_->cloud, scene_->bounds, params_, options).graph, false),
            graphToJson(*tiled_, false));
}

// Tile by tile on each tile's points alone (as from a file per tile), then stitched on them:
// the same graph as the build on the whole cloud.
TEST_F(TiledBuildTest, TileByTileOnTheirOwnPointsGivesTheSameGraph) {
  TiledBuildOptions options;
  options.tiles.tile_size = kTileSize;
  options.build.map_extent = boundingBox(scene_->cloud);
  const std::size_t tiles = tileBoxes(scene_->bounds, kTileSize).size();
  std::vector<SkeletonGraph> graphs;
  std::size_t loaded = 0;
  const TilePointsSource points = [&](std::size_t t) {
    ++loaded;
    return tilePoints(scene_->cloud, scene_->bounds, t, params_, options.tiles);
  };
  for (std::size_t t = 0; t < tiles; ++t)
    graphs.push_back(buildTileGraphOn(points(t), scene_->bounds, t, params_, options));
  loaded = 0;
  const BuildResult stitched = stitchTileGraphs(graphs, points, scene_->bounds, params_, options);
  EXPECT_EQ(graphToJson(stitched.graph, false), graphToJson(*tiled_, false));
  // The stitch goes through the tiles in order, twice: a few loads per tile, not one per
  // check.
  EXPECT_LE(loaded, 3 * tiles) << tiles << " tiles";
  EXPECT_GE(stat(stitched.graph, "tile_seam_checks"), double(tiles));

  TiledBuildOptions no_extent = options;
  no_extent.build.map_extent.reset();
  EXPECT_THROW(buildTileGraphOn(points(0), scene_->bounds, 0, params_, no_extent),
               std::invalid_argument);
}

// A tile's points are every point within its region, which holds the tile grown by the overlap
// and the ray length.
TEST(TilePoints, HoldEveryPointWithinTheTilesReach) {
  PointCloud cloud;
  for (int i = 0; i <= 100; ++i) cloud.points.emplace_back(float(i), float(i % 7), 1.0f);
  const Aabb bounds{Vec3(0, 0, 0), Vec3(100, 10, 3)};
  SkeletonParams params;
  params.max_ray_length = 3;
  TileOptions tiles;
  tiles.tile_size = 25;
  tiles.tile_overlap = 2;
  const Aabb region = tilePointsRegion(bounds, 1, params, tiles);
  EXPECT_DOUBLE_EQ(region.min.x(), 25 - 2 - 3);
  EXPECT_DOUBLE_EQ(region.max.x(), 50 + 2 + 3);
  const PointCloud near = tilePoints(cloud, bounds, 1, params, tiles);
  ASSERT_EQ(near.size(), 36u);  // x = 20 .. 55
  EXPECT_EQ(near.points.front().x(), 20.0f);
  EXPECT_EQ(near.points.back().x(), 55.0f);
  EXPECT_THROW(tilePointsRegion(bounds, 4, params, tiles), std::invalid_argument);
}

TEST_F(TiledBuildTest, RefusesBadTileOptions) {
  TiledBuildOptions options;
  options.tiles.tile_size = 0;
  EXPECT_THROW(buildTiled(scene_->cloud, *map_, scene_->bounds, params_, options),
               std::invalid_argument);
  options.tiles.tile_size = 10;
  options.tiles.tile_overlap = -1;
  EXPECT_THROW(buildTiled(scene_->cloud, *map_, scene_->bounds, params_, options),
               std::invalid_argument);
}

}  // namespace
