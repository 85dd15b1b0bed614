// Observed space: the cells a sensor saw free (a scan's rays, an OctoMap's free voxels), and
// the online skeleton and the batch build that keep to them.

#include "map/occupancy_grid.hpp"
#include "map/seen_cells.hpp"
#include "maze_scans_fixture.hpp"
#include "skeleton_checks.hpp"

#include "skelgraph/evaluate.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/online_skeleton.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/scan_sequence.hpp"
#include "skelgraph/scenes.hpp"
#include "skelgraph/tiled_build.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

namespace {

using namespace skelgraph;

bool bitSet(const std::vector<std::uint64_t>& bits, std::size_t c) {
  return ((bits[c >> 6] >> (c & 63)) & 1u) != 0;
}

// A grid of 0.3 m cells over a 6 x 4 x 3 m box, every cell free (its one point is far off).
map_detail::OccupancyGrid emptyGrid() {
  PointCloud far;
  far.points.emplace_back(100.0f, 100.0f, 100.0f);
  static const KdTreeMap map(far);
  return map_detail::OccupancyGrid(map, Aabb{{0, 0, 0}, {6, 4, 3}}, 0.3, 0.3, 1u << 20);
}

// Every cell the segment passes through, but the end's, is marked; a cell it misses is not
// (against a walk of the segment at steps of a thousandth of a cell, which can miss only
// cells the segment grazes at a corner or an edge).
TEST(SeenCells, ARayMarksTheCellsItCrossesBeforeItsEnd) {
  const map_detail::OccupancyGrid grid = emptyGrid();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-1, 7), y(-1, 5), z(-1, 4);
  std::size_t grazed = 0, sampled_cells = 0;
  for (int ray = 0; ray < 200; ++ray) {
    const Vec3 sensor(x(rng), y(rng), z(rng)), end(x(rng), y(rng), z(rng));
    std::vector<std::uint64_t> bits((grid.cellCount() + 63) / 64, 0);
    std::vector<std::size_t> newly;
    map_detail::markSeenAlongRays(grid, sensor, {end}, bits, newly);
    const auto end_cell = grid.cellOf(end);
    std::set<std::size_t> sampled;
    const int steps = int(std::ceil((end - sensor).norm() / 0.0003));
    for (int k = 0; k <= steps; ++k) {
      const auto c = grid.cellOf(sensor + (end - sensor) * (double(k) / steps));
      if (c && c != end_cell) sampled.insert(*c);
    }
    for (const std::size_t c : sampled) EXPECT_TRUE(bitSet(bits, c)) << "ray " << ray;
    if (end_cell) EXPECT_FALSE(bitSet(bits, *end_cell)) << "ray " << ray;
    std::set<std::size_t> marked(newly.begin(), newly.end());
    EXPECT_EQ(marked.size(), newly.size()) << "a cell reported twice";
    for (const std::size_t c : marked) {
      EXPECT_TRUE(bitSet(bits, c));
      grazed += sampled.count(c) ? 0 : 1;
    }
    sampled_cells += sampled.size();
  }
  ASSERT_GT(sampled_cells, 1000u);
  EXPECT_LT(double(grazed), 0.01 * double(sampled_cells));
}

TEST(SeenCells, AnEndInTheCellOfAnEarlierOneIsSkippedAndASeenCellIsNotNewAgain) {
  const map_detail::OccupancyGrid grid = emptyGrid();
  std::vector<std::uint64_t> bits((grid.cellCount() + 63) / 64, 0);
  std::vector<std::size_t> newly;
  map_detail::markSeenAlongRays(grid, {0.1, 2, 1.55}, {{5.0, 2.0, 1.55}, {5.05, 2.05, 1.6}}, bits,
                                newly);
  EXPECT_EQ(newly.size(), 16u);  // x from 0.1 to 4.8: cells 0..15 of the row
  newly.clear();
  map_detail::markSeenAlongRays(grid, {0.1, 2, 1.55}, {{5.0, 2.0, 1.55}}, bits, newly);
  EXPECT_TRUE(newly.empty());
}

TEST(SeenCells, ABoxMarksTheCellsWhoseCentreItHolds) {
  const map_detail::OccupancyGrid grid = emptyGrid();
  std::vector<std::uint64_t> bits((grid.cellCount() + 63) / 64, 0);
  std::vector<std::size_t> newly;
  const Aabb box{{0.4, 0.2, -1}, {1.05, 0.45, 0.15}};
  map_detail::markSeenInBoxes(grid, {box, Aabb{{9, 9, 9}, {10, 10, 10}}}, bits, newly);
  for (std::size_t c = 0; c < grid.cellCount(); ++c)
    EXPECT_EQ(bitSet(bits, c), box.contains(grid.center(c))) << c;
  EXPECT_EQ(newly.size(), 3u);  // centres x 0.45, 0.75, 1.05 (closed), y 0.45, z 0.15
}

OnlineOptions observedOptions(int threads = 1) {
  OnlineOptions o;
  o.observed_space = true;
  o.build.threads = threads;
  return o;
}

// p in or beside a cell seen free, as the skeleton keeps to it: the cell holding p or one of
// its 26 neighbours, asked of seenFree cell by cell.
bool nearSeen(const OnlineSkeleton& online, const Vec3& p, double cell) {
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (online.seenFree(p + cell * Vec3(dx, dy, dz))) return true;
  return false;
}

class ObservedOnlineTest : public skelgraph::testing::MazeScansTest {};

// After every scan: clear of the map as it is then, and every vertex and every point of every
// edge (at a quarter of a cell) in or beside a cell the scans' rays crossed.
TEST_F(ObservedOnlineTest, EveryUpdateKeepsToTheSpaceTheRaysSaw) {
  const SkeletonParams params = preset(scene_->preset);
  const double cell = params.search_margin;
  OnlineSkeleton online(params, scene_->bounds, observedOptions());
  std::size_t seen_before = 0;
  for (std::size_t k = 0; k < scans_->size(); ++k) {
    online.addScan((*scans_)[k].cloud, (*scans_)[k].sensor);
    const SkeletonGraph& graph = online.graph();
    ASSERT_GT(graph.vertices.size(), 0u) << "step " << k;
    EXPECT_TRUE(skelgraph::testing::graphIsCollisionFree(graph, KdTreeMap(online.cloud()),
                                                         params.search_margin))
        << "step " << k;
    EXPECT_EQ(online.outsideSeenSpace(graph), 0u) << "step " << k;
    for (const Vertex& v : graph.vertices)
      EXPECT_TRUE(nearSeen(online, v.position, cell))
          << "step " << k << " " << v.position.transpose();
    for (const Edge& e : graph.edges) {
      const Vec3 a = graph.vertices[e.source].position, b = graph.vertices[e.target].position;
      const int steps = std::max(1, int(std::ceil((b - a).norm() / (0.25 * cell))));
      for (int s = 0; s <= steps; ++s) {
        const Vec3 p = a + (b - a) * (double(s) / steps);
        ASSERT_TRUE(nearSeen(online, p, cell)) << "step " << k << " edge point " << p.transpose();
      }
    }
    // The sensor's own place is seen from the first scan on, and the seen space only grows.
    EXPECT_TRUE(online.seenFree((*scans_)[k].sensor)) << "step " << k;
    std::size_t seen = 0;
    for (double x = scene_->bounds.min.x(); x < scene_->bounds.max.x(); x += cell)
      for (double y = scene_->bounds.min.y(); y < scene_->bounds.max.y(); y += cell)
        seen += online.seenFree({x, y, (*scans_)[k].sensor.z()}) ? 1 : 0;
    EXPECT_GE(seen, seen_before) << "step " << k;
    seen_before = seen;
  }
}

TEST_F(ObservedOnlineTest, AReplayIsDeterministicAtEveryThreadCount) {
  const SkeletonParams params = preset(scene_->preset);
  std::vector<std::string> graphs;
  for (const int threads : {1, 2, 1}) {
    OnlineSkeleton online(params, scene_->bounds, observedOptions(threads));
    for (const Scan& scan : *scans_) online.addScan(scan.cloud, scan.sensor);
    graphs.push_back(graphToJson(online.graph(), false));
  }
  EXPECT_EQ(graphs[0], graphs[1]);
  EXPECT_EQ(graphs[0], graphs[2]);
}

// A batch build of the final map kept to the same space (BuildOptions::seen_free) from the
// online skeleton's start: the graphs serve the same space, and both evaluate fully valid
// and inside it.
TEST_F(ObservedOnlineTest, TheBatchBuildKeepsToTheSameSpace) {
  const SkeletonParams params = preset(scene_->preset);
  OnlineSkeleton online(params, scene_->bounds, observedOptions());
  for (const Scan& scan : *scans_) online.addScan(scan.cloud, scan.sensor);
  const auto seen = [&online](const Vec3& p) { return online.seenFree(p); };
  PipelineOptions batch_options;
  batch_options.bounds = scene_->bounds;
  batch_options.start = online.graph().meta.start;
  batch_options.build.seen_free = seen;
  const BuildResult batch = buildFromCloud(online.cloud(), params, batch_options);
  ASSERT_GT(batch.graph.vertices.size(), 0u);
  EXPECT_EQ(online.outsideSeenSpace(batch.graph), 0u);
  const KdTreeMap map(online.cloud());
  EvalOptions eval;
  eval.inside = true;
  eval.seen_free = seen;
  eval.queries = 100;
  const EvalReport online_eval = evaluate(online.graph(), map, eval);
  const EvalReport batch_eval = evaluate(batch.graph, map, eval);
  for (const EvalReport* r : {&online_eval, &batch_eval}) {
    EXPECT_EQ(r->invalid_vertices + r->invalid_edges, 0u);
    EXPECT_EQ(r->vertices_outside, 0u);
  }
  EXPECT_NEAR(online_eval.coverage, batch_eval.coverage, 0.02);
  EXPECT_NEAR(online_eval.success_rate, batch_eval.success_rate, 0.03);
  // Without the restriction the batch build stands in space no ray crossed.
  PipelineOptions open_options;
  open_options.bounds = scene_->bounds;
  open_options.start = online.graph().meta.start;
  EXPECT_GT(online.outsideSeenSpace(buildFromCloud(online.cloud(), params, open_options).graph),
            0u);
}

// The floor, ceiling and walls of a closed room of 10 x 10 x 3 m, points 0.1 m apart.
PointCloud closedRoom() {
  PointCloud room;
  for (double u = 0; u <= 10 + 1e-9; u += 0.1)
    for (double v = 0; v <= 10 + 1e-9; v += 0.1) {
      room.points.emplace_back(float(u), float(v), 0.0f);
      room.points.emplace_back(float(u), float(v), 3.0f);
    }
  for (double s = 0; s <= 10 + 1e-9; s += 0.1)
    for (double w = 0; w <= 3 + 1e-9; w += 0.1) {
      room.points.emplace_back(float(s), 0.0f, float(w));
      room.points.emplace_back(float(s), 10.0f, float(w));
      room.points.emplace_back(0.0f, float(s), float(w));
      room.points.emplace_back(10.0f, float(s), float(w));
    }
  return room;
}

// A closed room whose every wall is in the map, but whose free voxels are
// only those of the half x < 5 so far (an OctoMap that has not looked into the other half):
// the graph stays in that half. When the other half's voxels come, with no new point, the
// graph grows into it.
TEST(ObservedOnline, NewlyObservedFreeSpaceIsGrownInto) {
  const SkeletonParams params = preset("machine_hall");
  const double cell = params.search_margin;
  const Aabb bounds{{-0.5, -0.5, -0.5}, {10.5, 10.5, 3.5}};
  const PointCloud room = closedRoom();
  OnlineSkeleton online(params, bounds, observedOptions());
  online.addObserved(room, {Aabb{{0, 0, 0}, {5, 10, 3}}});
  const auto farthest_x = [](const SkeletonGraph& g) {
    double x = -HUGE_VAL;
    for (const Vertex& v : g.vertices) x = std::max(x, v.position.x());
    return x;
  };
  ASSERT_GT(online.graph().vertices.size(), 0u);
  EXPECT_LE(farthest_x(online.graph()), 5 + 1.5 * cell);
  EXPECT_EQ(online.outsideSeenSpace(online.graph()), 0u);
  // The premise: the map alone (every wall seen) has vertices in the far half.
  PipelineOptions options;
  options.bounds = bounds;
  ASSERT_GT(farthest_x(buildFromCloud(room, params, options).graph), 7.0);

  online.addObserved(PointCloud{}, {Aabb{{5, 0, 0}, {10, 10, 3}}});
  EXPECT_GT(farthest_x(online.graph()), 7.0);
  EXPECT_EQ(online.outsideSeenSpace(online.graph()), 0u);
  EXPECT_EQ(online.graph().connectedComponents(), 1u);
  EXPECT_TRUE(skelgraph::testing::graphIsCollisionFree(online.graph(), KdTreeMap(room),
                                                       params.search_margin));
}

// Free voxels given before the map has a point wait for the first one.
TEST(ObservedOnline, SpaceSeenBeforeAnyPointIsKept) {
  const SkeletonParams params = preset("machine_hall");
  const Aabb bounds{{-0.5, -0.5, -0.5}, {10.5, 10.5, 3.5}};
  OnlineSkeleton online(params, bounds, observedOptions());
  online.addObserved(PointCloud{}, {Aabb{{1, 1, 0.5}, {4, 4, 2.5}}});
  EXPECT_EQ(online.graph().vertices.size(), 0u);
  online.addPoints(closedRoom());
  EXPECT_TRUE(online.seenFree({2.5, 2.5, 1.5}));
  EXPECT_FALSE(online.seenFree({6, 6, 1.5}));
  ASSERT_GT(online.graph().vertices.size(), 0u);
  EXPECT_EQ(online.outsideSeenSpace(online.graph()), 0u);
}

TEST(ObservedOnline, RefusesWhatItCannotKeep) {
  const SkeletonParams params = preset("machine_hall");
  const Aabb bounds{{0, 0, 0}, {10, 10, 3}};
  OnlineSkeleton points_only(params, bounds, OnlineOptions{});
  EXPECT_THROW(points_only.addScan(PointCloud{}, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(points_only.addObserved(PointCloud{}, {}), std::invalid_argument);
  EXPECT_FALSE(points_only.seenFree({5, 5, 1}));
  OnlineSkeleton observed(params, bounds, observedOptions());
  EXPECT_THROW(observed.addScan(PointCloud{}, Vec3(0, std::nan(""), 0)), std::invalid_argument);
  EXPECT_THROW(observed.addScan(PointCloud{}, Vec3(-2e6, 0, 0)), std::invalid_argument);
  // A tiled build cannot keep to a seen space: refused, not ignored.
  PointCloud floor;
  for (double u = 0; u <= 10; u += 0.1)
    for (double v = 0; v <= 10; v += 0.1) floor.points.emplace_back(float(u), float(v), 0.0f);
  TiledBuildOptions tiled;
  tiled.tiles.tile_size = 5;
  tiled.build.seen_free = [](const Vec3&) { return true; };
  EXPECT_THROW(buildTiled(floor, bounds, params, tiled), std::invalid_argument);
  OnlineOptions tiles = observedOptions();
  tiles.engine = OnlineEngine::Tiles;
  EXPECT_THROW(OnlineSkeleton(params, bounds, tiles), std::invalid_argument);
}

}  // namespace
