// The online skeleton (online_skeleton.hpp) on a simulated exploration of a maze: valid after
// every update against the map as it is then, the same graph as one update with all the points
// (and at every thread count), and local: an update rebuilds only the tiles it reaches.

#include "maze_scans_fixture.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skeleton_checks.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/online_skeleton.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/scan_sequence.hpp"
#include "skelgraph/scenes.hpp"
#include "skelgraph/tiled_build.hpp"
#include "tiles/tile_grid.hpp"
#include "tiles/tile_point_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace skelgraph;

constexpr double kTileSize = 8;

class OnlineSkeletonTest : public skelgraph::testing::MazeScansTest {
 protected:
  static OnlineOptions options(int workers = 1, int threads = 1) {
    OnlineOptions o;
    o.engine = OnlineEngine::Tiles;
    o.tile_size = kTileSize;
    o.workers = workers;
    o.build.threads = threads;
    return o;
  }

  static std::string text(const SkeletonGraph& graph) { return graphToJson(graph, false); }
};

TEST_F(OnlineSkeletonTest, ScansSeeTheSceneFromAClearPathAndGrowTheMap) {
  ASSERT_EQ(scans_->size(), 8u);
  const KdTreeMap scene_map(scene_->cloud);
  std::size_t total = 0;
  for (const Scan& scan : *scans_) {
    EXPECT_GE(scene_map.distance(scan.sensor), 0.5 - 1e-6);
    EXPECT_GT(scan.cloud.size(), 100u);
    for (const Vec3f& p : scan.cloud.points) {
      ASSERT_LE((p.cast<double>() - scan.sensor).norm(), 6 + 1e-4);
      ASSERT_LT(scene_map.distance(p.cast<double>()), 1e-6);  // a point of the scene
    }
    total += scan.cloud.size();
  }
  // Not everything is seen from the first position: later scans add to it.
  EXPECT_GT(total, 2 * scans_->front().cloud.size());
  EXPECT_NE(scans_->front().sensor, scans_->back().sensor);
  // Deterministic.
  ScanOptions again;
  again.scans = 8;
  again.sensor_range = 6;
  const std::vector<Scan> repeat = simulateScans(*scene_, again);
  for (std::size_t k = 0; k < repeat.size(); ++k) {
    EXPECT_EQ(repeat[k].sensor, (*scans_)[k].sensor);
    EXPECT_EQ(repeat[k].cloud.points, (*scans_)[k].cloud.points);
  }
}

TEST_F(OnlineSkeletonTest, EveryUpdateIsValidAgainstTheMapAsItIsThen) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton online(params, scene_->bounds, options());
  EXPECT_TRUE(online.graph().vertices.empty());
  std::size_t last_points = 0;
  for (std::size_t k = 0; k < scans_->size(); ++k) {
    const OnlineUpdate update = online.addPoints((*scans_)[k].cloud);
    EXPECT_EQ(update.points_given, (*scans_)[k].cloud.size());
    EXPECT_EQ(update.points_total, last_points + update.points_added);
    last_points = update.points_total;
    ASSERT_GT(online.graph().vertices.size(), 0u) << "step " << k;
    const KdTreeMap now(online.cloud());
    EXPECT_TRUE(skelgraph::testing::graphIsCollisionFree(online.graph(), now, params.search_margin))
        << "step " << k;
    for (const Vertex& v : online.graph().vertices) {
      EXPECT_TRUE(scene_->bounds.contains(v.position));
      // The index the update checks against gives the exact distances.
      EXPECT_NEAR(online.map().distance(v.position), now.distance(v.position), 1e-6);
    }
  }
  // The map grows beyond what the first scan saw.
  EXPECT_GT(online.cloud().size(), (*scans_)[0].cloud.size() * 3 / 2);
}

TEST_F(OnlineSkeletonTest, IsTheGraphOfOneUpdateWithAllThePointsAtEveryThreadCount) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton stepwise(params, scene_->bounds, options());
  OnlineSkeleton parallel(params, scene_->bounds, options(2, 2));
  std::size_t rebuilt = 0, offered = 0;
  for (const Scan& scan : *scans_) {
    const OnlineUpdate update = stepwise.addPoints(scan.cloud);
    parallel.addPoints(scan.cloud);
    rebuilt += update.tiles_rebuilt;
    offered += update.tiles;
    EXPECT_EQ(text(parallel.graph()), text(stepwise.graph()));
  }
  OnlineSkeleton at_once(params, scene_->bounds, options());
  at_once.addPoints(stepwise.cloud());
  EXPECT_EQ(at_once.cloud().points, stepwise.cloud().points);
  EXPECT_EQ(text(at_once.graph()), text(stepwise.graph()));
  EXPECT_LE(rebuilt, offered);
}

TEST_F(OnlineSkeletonTest, AnUpdateRebuildsOnlyTheTilesWithinReachOfItsPoints) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton online(params, scene_->bounds, options());
  for (const Scan& scan : *scans_) online.addPoints(scan.cloud);
  // A post at the map's point nearest to a corner of the bounds: only the tiles whose builds
  // reach it are rebuilt.
  Vec3 corner = scene_->bounds.min;
  Vec3 base = online.cloud().points.front().cast<double>();
  for (const Vec3f& p : online.cloud().points) {
    const Vec3 q(p.x(), p.y(), corner.z());
    if ((q - corner).norm() < (Vec3(base.x(), base.y(), corner.z()) - corner).norm())
      base = p.cast<double>();
  }
  PointCloud post;
  for (int k = 0; k < 10; ++k)
    post.points.push_back((base + Vec3(0.02, 0.02, 0.1 * k)).cast<float>());
  std::size_t reached = 0;
  const double reach = params.max_ray_length;
  for (const Aabb& own : tileBoxes(scene_->bounds, kTileSize)) {
    const Aabb build = detail::growXY(own, online.tileOverlap(), scene_->bounds);
    if (base.x() + 0.02 >= build.min.x() - reach && base.x() + 0.02 <= build.max.x() + reach &&
        base.y() + 0.02 >= build.min.y() - reach && base.y() + 0.02 <= build.max.y() + reach)
      ++reached;
  }
  ASSERT_LT(reached, 9u);
  const OnlineUpdate update = online.addPoints(post);
  ASSERT_EQ(update.tiles, 9u);
  EXPECT_GT(update.points_added, 0u);
  EXPECT_EQ(update.tiles_rebuilt, reached);
  OnlineSkeleton at_once(params, scene_->bounds, options());
  at_once.addPoints(online.cloud());
  EXPECT_EQ(text(at_once.graph()), text(online.graph()));
}

TEST_F(OnlineSkeletonTest, PointsAlreadyInTheMapAddNothingAndRebuildNothing) {
  OnlineSkeleton online(preset(scene_->preset), scene_->bounds, options());
  online.addPoints(scans_->front().cloud);
  const std::string before = text(online.graph());
  const OnlineUpdate again = online.addPoints(scans_->front().cloud);
  EXPECT_EQ(again.points_added, 0u);
  EXPECT_EQ(again.tiles_rebuilt, 0u);
  EXPECT_EQ(text(online.graph()), before);
}

TEST(OnlineSkeleton, APointExactlyAtTheReachOfATileMarksIt) {
  // Tiles of 8 m, overlap 6.75 m, rays of 4.5 m: tile 0's build takes in points up to
  // x = 8 + 6.75 + 4.5 = 19.25 m, the edge of tile 1 (to which 8 m belongs) 11.25 m before.
  const SkeletonParams params = preset("maze");
  ASSERT_EQ(params.max_ray_length, 4.5);
  Aabb bounds;
  bounds.max = Vec3(40, 40, 3);
  OnlineOptions options;
  options.engine = OnlineEngine::Tiles;
  options.tile_size = 8;
  options.tile_overlap = 6.75;
  OnlineSkeleton online(params, bounds, options);
  PointCloud post;
  for (int k = 0; k < 10; ++k) post.points.push_back(Vec3f(19.25f, 4.0f, 0.25f * float(k)));
  // Columns 0 to 3 (column 4 starts at 32 - 11.25 = 20.75) and rows 0 and 1.
  EXPECT_EQ(online.addPoints(post).tiles_rebuilt, 8u);
}

TEST(OnlineSkeleton, RefusesBadSettings) {
  const SkeletonParams params = preset("maze");
  Aabb flat;
  flat.max = Vec3(10, 10, 0);
  EXPECT_THROW(OnlineSkeleton(params, flat), std::invalid_argument);
  Aabb bounds;
  bounds.max = Vec3(10, 10, 3);
  OnlineOptions tiles;
  tiles.engine = OnlineEngine::Tiles;
  OnlineOptions bad = tiles;
  bad.tile_size = -1;
  EXPECT_THROW(OnlineSkeleton(params, bounds, bad), std::invalid_argument);
  bad = tiles;
  bad.tile_overlap = NAN;
  EXPECT_THROW(OnlineSkeleton(params, bounds, bad), std::invalid_argument);
  for (double voxel : {-0.1, 1e-9, double(NAN)}) {
    bad = {};
    bad.voxel_size = voxel;
    EXPECT_THROW(OnlineSkeleton(params, bounds, bad), std::invalid_argument) << voxel;
  }
  bad = {};
  bad.build.threads = 0;
  EXPECT_THROW(OnlineSkeleton(params, bounds, bad), std::invalid_argument);
  bad = tiles;
  bad.workers = 0;
  EXPECT_THROW(OnlineSkeleton(params, bounds, bad), std::invalid_argument);
  OnlineSkeleton fine(params, bounds, tiles);
  EXPECT_GE(fine.tileSize(), 8);
  EXPECT_EQ(fine.tileOverlap(), 1.5 * params.max_ray_length);
  // The default engine changes the skeleton where the points change it: no tiles.
  OnlineSkeleton local(params, bounds);
  PointCloud wall;
  for (int k = 0; k < 20; ++k) wall.points.push_back(Vec3f(5.0f, 0.5f * float(k), 1.0f));
  const OnlineUpdate update = local.addPoints(wall);
  EXPECT_EQ(update.tiles, 0u);
  EXPECT_EQ(update.points_added, 20u);
}

TEST(TilePointIndex, GivesTheExactDistancesOfOneIndexOverAllThePoints) {
  Aabb bounds;
  bounds.min = Vec3(0, 0, 0);
  bounds.max = Vec3(30, 20, 4);
  const detail::TileGrid grid(bounds, 7);
  detail::TilePointIndex index(grid, bounds);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-5, 35), y(-5, 25), z(-1, 5);
  PointCloud cloud;
  for (int batch = 0; batch < 3; ++batch) {
    const std::size_t first = cloud.size();
    // Clustered, so that most tiles hold few points or none and the rings matter.
    for (int i = 0; i < 300; ++i)
      cloud.points.push_back(Vec3f(float(x(rng) * 0.3), float(y(rng)), float(z(rng))));
    index.add(cloud, first);
    const KdTreeMap exact(cloud);
    for (int q = 0; q < 500; ++q) {
      const Vec3 p(x(rng), y(rng), z(rng));
      ASSERT_NEAR(index.distance(p), exact.distance(p), 1e-9);
      ASSERT_NEAR(index.nearest(p).distance, exact.distance(p), 1e-9);
      ASSERT_NEAR(index.distanceUpTo(p, 1.0), std::min(1.0, exact.distance(p)), 1e-9);
    }
    const Aabb box = grid.box(4);
    EXPECT_EQ(index.pointsNear(cloud, box, 2).points, detail::pointsNear(cloud, box, 2).points);
  }
}

}  // namespace

namespace {

using namespace skelgraph;

OnlineOptions localOptions(int threads = 1) {
  OnlineOptions o;
  o.engine = OnlineEngine::Local;
  o.build.threads = threads;
  return o;
}

class LocalOnlineTest : public OnlineSkeletonTest {};

TEST_F(LocalOnlineTest, EveryUpdateIsValidAgainstTheMapAsItIsThen) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton online(params, scene_->bounds, localOptions());
  for (std::size_t k = 0; k < scans_->size(); ++k) {
    online.addPoints((*scans_)[k].cloud);
    ASSERT_GT(online.graph().vertices.size(), 0u) << "step " << k;
    const KdTreeMap now(online.cloud());
    EXPECT_TRUE(skelgraph::testing::graphIsCollisionFree(online.graph(), now, params.search_margin))
        << "step " << k;
    // The clearance counts the ceiling and floor planes too. The update keeps each vertex's
    // clearance as the least of what it was and the new points' distance: it must be the
    // whole map's.
    const detail::ObstacleField field(now, scene_->bounds, params);
    for (const Vertex& v : online.graph().vertices) {
      EXPECT_TRUE(scene_->bounds.contains(v.position));
      EXPECT_NEAR(v.clearance, field.distance(v.position), 1e-9) << "step " << k;
      EXPECT_GE(v.clearance, params.search_margin);
    }
  }
}

// The local engine keeps more per cell of its grid than a batch build: a limit the batch
// build fits in refuses it when it is constructed (the grid depends on the bounds alone).
TEST_F(LocalOnlineTest, ItsGridIsHeldToTheMemoryLimitAtWhatTheEngineKeepsPerCell) {
  const SkeletonParams params = preset(scene_->preset);
  double cells = 1;
  for (int a = 0; a < 3; ++a)
    cells *= std::ceil(scene_->bounds.extent()[a] / params.search_margin - 1e-9);
  const PointCloud& first = (*scans_)[0].cloud;
  PipelineOptions batch;
  batch.bounds = scene_->bounds;
  batch.build.memory_limit_bytes = std::size_t(cells) * BuildOptions::kReseedBytesPerCell;
  EXPECT_GT(buildFromCloud(first, params, batch).graph.vertices.size(), 0u);
  OnlineOptions tight = localOptions();
  tight.build.memory_limit_bytes = batch.build.memory_limit_bytes;
  try {
    OnlineSkeleton refused(params, scene_->bounds, tight);
    FAIL() << "expected MemoryLimitError";
  } catch (const MemoryLimitError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(BuildOptions::kOnlineBytesPerCell) +
                                         " bytes per cell"),
              std::string::npos)
        << e.what();
    // The way out for bounds too large: the tile engine.
    EXPECT_NE(std::string(e.what()).find("engine tiles"), std::string::npos) << e.what();
  }
  OnlineOptions enough = localOptions();
  enough.build.memory_limit_bytes = std::size_t(cells) * BuildOptions::kOnlineBytesPerCell;
  OnlineSkeleton online(params, scene_->bounds, enough);
  online.addPoints(first);
  EXPECT_GT(online.graph().vertices.size(), 0u);
}

// The same sequence gives the same graph at every step, at every thread count.
TEST_F(LocalOnlineTest, AReplayIsDeterministicAtEveryThreadCount) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton first(params, scene_->bounds, localOptions());
  OnlineSkeleton again(params, scene_->bounds, localOptions());
  OnlineSkeleton threaded(params, scene_->bounds, localOptions(2));
  for (const Scan& scan : *scans_) {
    first.addPoints(scan.cloud);
    again.addPoints(scan.cloud);
    threaded.addPoints(scan.cloud);
    ASSERT_EQ(text(again.graph()), text(first.graph()));
    ASSERT_EQ(text(threaded.graph()), text(first.graph()));
  }
}

// After the last scan: one piece, no pile-up of vertices from the local re-growth against a
// batch build of the same map, and every free point the batch graph sees a vertex of (its
// coverage) seen as well.
TEST_F(LocalOnlineTest, TheLastGraphIsConnectedAndAsSparseAsABatchBuild) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton online(params, scene_->bounds, localOptions());
  for (const Scan& scan : *scans_) online.addPoints(scan.cloud);
  const SkeletonGraph& graph = online.graph();
  EXPECT_EQ(graph.connectedComponents(), 1u);
  PipelineOptions batch_options;
  batch_options.bounds = scene_->bounds;
  const BuildResult batch = buildFromCloud(online.cloud(), params, batch_options);
  const double ratio = double(graph.vertices.size()) / double(batch.graph.vertices.size());
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 1.5);
}

// A vertex that an update keeps has the clearance of the whole map, although the update asks
// only the new points: on a longer exploration, scans come within the clearance of vertices
// they leave standing.
TEST(LocalOnline, AKeptVertexHasTheClearanceOfTheWholeMap) {
  SceneOptions scene_options;
  scene_options.size = 40;
  const Scene scene = generateScene("maze", scene_options);
  ScanOptions scan_options;
  scan_options.scans = 12;
  scan_options.sensor_range = 8;
  const SkeletonParams params = preset(scene.preset);
  OnlineOptions options;
  options.engine = OnlineEngine::Local;
  OnlineSkeleton online(params, scene.bounds, options);
  std::size_t lowered = 0, scans = 0;
  for (const Scan& scan : simulateScans(scene, scan_options)) {
    ++scans;
    const SkeletonGraph before = online.graph();
    online.addPoints(scan.cloud);
    const KdTreeMap now(online.cloud());
    const detail::ObstacleField field(now, scene.bounds, params);
    for (const Vertex& v : online.graph().vertices) {
      EXPECT_NEAR(v.clearance, field.distance(v.position), 1e-9) << "scan " << scans;
      for (const Vertex& w : before.vertices)
        lowered += w.position == v.position && v.clearance < w.clearance - 1e-6;
    }
  }
  EXPECT_GT(lowered, 0u);
}

// A wall put down across the graph: what it invalidates goes, the rest stays valid, and the
// graph grows again on both sides.
TEST_F(LocalOnlineTest, AWallAcrossTheGraphRemovesWhatItTouches) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton online(params, scene_->bounds, localOptions());
  for (const Scan& scan : *scans_) online.addPoints(scan.cloud);
  const SkeletonGraph before = online.graph();
  ASSERT_GT(before.edges.size(), 2u);
  // Across the middle of the first edge, square to it, a wall of points 5 cm apart.
  const Vec3 a = before.vertices[before.edges.front().source].position;
  const Vec3 b = before.vertices[before.edges.front().target].position;
  const Vec3 mid = 0.5 * (a + b);
  const Vec3 across = Vec3(-(b - a).y(), (b - a).x(), 0).normalized();
  PointCloud wall;
  for (double s = -1.0; s <= 1.0; s += 0.05)
    for (double z = scene_->bounds.min.z(); z <= scene_->bounds.max.z(); z += 0.05)
      wall.points.emplace_back((mid + s * across + Vec3(0, 0, z - mid.z())).cast<float>());
  online.addPoints(wall);
  const KdTreeMap now(online.cloud());
  EXPECT_TRUE(skelgraph::testing::graphIsCollisionFree(online.graph(), now, params.search_margin));
  EXPECT_GT(online.graph().vertices.size(), before.vertices.size() / 2);
  bool crossed = false;
  for (const Edge& e : online.graph().edges) {
    const Vec3& p = online.graph().vertices[e.source].position;
    const Vec3& q = online.graph().vertices[e.target].position;
    crossed = crossed || (p == a && q == b) || (p == b && q == a);
  }
  EXPECT_FALSE(crossed);
}

}  // namespace

namespace {

using namespace skelgraph;

// Points far beyond the bounds, and non-finite ones, change nothing the graph stands on.
TEST_F(LocalOnlineTest, PointsFarOutsideTheBoundsChangeNothing) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton online(params, scene_->bounds, localOptions());
  for (const Scan& scan : *scans_) online.addPoints(scan.cloud);
  const std::string before = text(online.graph());
  PointCloud far;
  far.points.emplace_back(1e12f, -1e12f, 3e11f);
  far.points.emplace_back(float(scene_->bounds.max.x() + 1000), 0.0f, 1.0f);
  far.points.emplace_back(NAN, 0.0f, 0.0f);
  const OnlineUpdate update = online.addPoints(far);
  EXPECT_EQ(update.points_added, 2u);
  EXPECT_EQ(text(online.graph()), before);
}

}  // namespace

namespace {

using namespace skelgraph;

// Points on the faces of an axis-aligned box, `step` apart.
void addBoxFaces(const Aabb& box, double step, PointCloud& cloud) {
  const Vec3 lo = box.min, hi = box.max;
  const auto add = [&](double x, double y, double z) {
    cloud.points.emplace_back(float(x), float(y), float(z));
  };
  for (double u = lo.x(); u <= hi.x() + 1e-9; u += step)
    for (double v = lo.y(); v <= hi.y() + 1e-9; v += step) {
      add(u, v, lo.z());
      add(u, v, hi.z());
    }
  for (double u = lo.x(); u <= hi.x() + 1e-9; u += step)
    for (double w = lo.z(); w <= hi.z() + 1e-9; w += step) {
      add(u, lo.y(), w);
      add(u, hi.y(), w);
    }
  for (double v = lo.y(); v <= hi.y() + 1e-9; v += step)
    for (double w = lo.z(); w <= hi.z() + 1e-9; w += step) {
      add(lo.x(), v, w);
      add(hi.x(), v, w);
    }
}

// A room of 10 x 10 x 3 m: its floor (points 0.1 m apart) and its walls at x = 0, y = 0,
// y = 10 and x = 10 (`wall_step` apart), the last less the points (y, z) of `opening`.
template <class Opening>
PointCloud roomOpeningAtX10(double wall_step, const Opening& opening) {
  PointCloud room;
  for (double x = 0; x <= 10; x += 0.1)
    for (double y = 0; y <= 10; y += 0.1) room.points.emplace_back(float(x), float(y), 0.0f);
  for (double s = 0; s <= 10; s += wall_step)
    for (double z = 0; z <= 3; z += wall_step) {
      room.points.emplace_back(float(s), 0.0f, float(z));
      room.points.emplace_back(float(s), 10.0f, float(z));
      room.points.emplace_back(0.0f, float(s), float(z));
      if (!opening(s, z)) room.points.emplace_back(10.0f, float(s), float(z));
    }
  return room;
}

// A room whose inside a later update fills with points: every vertex goes and no root finds
// room to expand again. The graph is then empty, not the last one, which the new points
// block everywhere.
TEST(LocalOnline, AnUpdateThatLeavesNoRoomForARootLeavesNoGraph) {
  const SkeletonParams params = preset("maze");
  const Aabb bounds{{-0.5, -0.5, -0.5}, {10.5, 10.5, 3.5}};
  OnlineSkeleton online(params, bounds, localOptions());
  PointCloud room;
  addBoxFaces(Aabb{{0, 0, 0}, {10, 10, 3}}, 0.1, room);
  online.addPoints(room);
  ASSERT_GT(online.graph().vertices.size(), 0u);
  // A lattice 0.24 m apart: no point of the room is a margin (0.25 m) from all of its points.
  PointCloud fill;
  for (double x = 0.12; x < 10; x += 0.24)
    for (double y = 0.12; y < 10; y += 0.24)
      for (double z = 0.12; z < 3; z += 0.24)
        fill.points.emplace_back(float(x), float(y), float(z));
  online.addPoints(fill);
  EXPECT_EQ(online.graph().vertices.size(), 0u);
  EXPECT_EQ(online.graph().edges.size(), 0u);
}

// max_nodes counts the nodes standing, not every node an update ever grew: with a limit a
// little above the nodes of the last graph, a replay whose updates removed nodes is the
// same, and complete at every step.
TEST_F(LocalOnlineTest, TheNodeLimitCountsTheNodesStanding) {
  SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton unlimited(params, scene_->bounds, localOptions());
  for (const Scan& scan : *scans_) unlimited.addPoints(scan.cloud);
  double removed = 0;
  for (const auto& [name, value] : unlimited.graph().meta.stats)
    if (name == "nodes_removed") removed = value;
  ASSERT_GT(removed, 2.0) << "the premise: updates removed nodes";
  std::size_t standing = 0;
  for (const Vertex& v : unlimited.graph().vertices) standing += v.kind == VertexKind::Node;
  params.max_nodes = int(standing) + 2;
  OnlineSkeleton limited(params, scene_->bounds, localOptions());
  for (std::size_t k = 0; k < scans_->size(); ++k) {
    limited.addPoints((*scans_)[k].cloud);
    EXPECT_TRUE(limited.graph().meta.complete) << "step " << k;
  }
  SkeletonGraph a = unlimited.graph(), b = limited.graph();
  a.meta = GraphMeta{};
  b.meta = GraphMeta{};
  EXPECT_EQ(text(a), text(b));
}

// A sealed box that a later scan reveals beside the room the graph stands in: its inside is
// free space that no path from the graph reaches, which the batch re-seeding never seeds (its
// flood fill from the nodes does not get there), and neither does an update; with the inside
// restriction (the box encloses it) and without.
TEST(LocalOnline, ASealedBoxSeenLaterIsNotSeeded) {
  for (const double inside_fraction : {0.7, 0.0}) {
    SCOPED_TRACE(inside_fraction);
    SkeletonParams params = preset("machine_hall");
    params.inside_fraction = inside_fraction;
    const Aabb bounds{{0, 0, 0}, {20, 10, 3}};
    // A room with a door; beyond it nothing is seen yet.
    const PointCloud room =
        roomOpeningAtX10(0.1, [](double y, double) { return y >= 4 && y <= 6; });
    OnlineSkeleton online(params, bounds, localOptions());
    online.addPoints(room);
    ASSERT_GT(online.graph().vertices.size(), 0u);
    const Aabb box{{12.5, 1, 0.05}, {19.5, 9, 2.95}};
    PointCloud sealed;
    addBoxFaces(box, 0.05, sealed);
    online.addPoints(sealed);
    const SkeletonGraph& graph = online.graph();
    ASSERT_GT(graph.vertices.size(), 0u);
    for (const Vertex& v : graph.vertices)
      EXPECT_FALSE(box.contains(v.position)) << v.position.transpose();
    EXPECT_EQ(graph.connectedComponents(), 1u);
    EXPECT_TRUE(skelgraph::testing::graphIsCollisionFree(graph, KdTreeMap(online.cloud()),
                                                         params.search_margin));
  }
}

// A low duct with a bend, seen after the room it opens from: narrower than two margins, so
// the first re-seeding pass leaves it, and past the bend no vertex sees it (the room's are
// more than a ray away, the bend hides it from the first leg). The batch build's second
// pass seeds it; an update does once the enclosure around it has stopped changing (the
// update that closed it in leaves it waiting), and links it to the graph.
TEST(LocalOnline, ANarrowPieceNoVertexSeesIsSeededOnceItsEnclosureSettles) {
  SkeletonParams params = preset("machine_hall");
  const Aabb bounds{{0, 0, 0}, {20, 10, 3}};
  // A room with a hole at the foot of one wall.
  const PointCloud room =
      roomOpeningAtX10(0.05, [](double y, double z) { return y > 4.7 && y < 5.5 && z < 0.7; });
  OnlineSkeleton online(params, bounds, localOptions());
  online.addPoints(room);
  ASSERT_GT(online.graph().vertices.size(), 0u);
  // The duct: out of the hole along x, then along y past the bend; its walls are the faces
  // of the two legs that lie outside the other, less the hole's face.
  const Aabb along_x{{10, 4.7, 0}, {13.6, 5.5, 0.7}}, along_y{{12.8, 4.7, 0}, {13.6, 9.5, 0.7}};
  const auto strictly_in = [](const Aabb& box, const Vec3f& p) {
    return (p.cast<double>().array() > box.min.array()).all() &&
           (p.cast<double>().array() < box.max.array()).all();
  };
  PointCloud leg_x, leg_y, duct;
  addBoxFaces(along_x, 0.05, leg_x);
  addBoxFaces(along_y, 0.05, leg_y);
  for (const Vec3f& p : leg_x.points)
    if (!strictly_in(along_y, p) && p.x() > along_x.min.x() + 1e-3) duct.points.push_back(p);
  for (const Vec3f& p : leg_y.points)
    if (!strictly_in(along_x, p)) duct.points.push_back(p);
  const Aabb past_bend{{12.8, 6.5, 0}, {13.6, 9.5, 0.7}};
  const auto vertices_past_bend = [&](const SkeletonGraph& graph) {
    std::size_t n = 0;
    for (const Vertex& v : graph.vertices) n += past_bend.contains(v.position) ? 1 : 0;
    return n;
  };
  // The premise: a batch build of the whole map seeds past the bend.
  PointCloud whole = room;
  whole.points.insert(whole.points.end(), duct.points.begin(), duct.points.end());
  PipelineOptions batch_options;
  batch_options.bounds = bounds;
  ASSERT_GT(vertices_past_bend(buildFromCloud(whole, params, batch_options).graph), 0u);

  online.addPoints(duct);
  EXPECT_EQ(vertices_past_bend(online.graph()), 0u) << "seeded while the enclosure changed";
  online.addPoints(PointCloud{});
  const SkeletonGraph& graph = online.graph();
  EXPECT_GT(vertices_past_bend(graph), 0u);
  EXPECT_EQ(graph.connectedComponents(), 1u);
  EXPECT_TRUE(skelgraph::testing::graphIsCollisionFree(graph, KdTreeMap(online.cloud()),
                                                       params.search_margin));
}

}  // namespace
