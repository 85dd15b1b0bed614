// Planning on skeleton graphs and on the occupancy-grid baseline: exactness of A* against a
// brute-force Dijkstra, attachment edge cases, clearance of shortcut paths, the clearance
// weight, and the grid A* on maps with hand-computed answers.

#include "map/occupancy_grid.hpp"
#include "plan/clearance_field.hpp"
#include "plan/grid_search.hpp"
#include "plan/pair_cache.hpp"
#include "plan_test_maps.hpp"
#include "skelgraph/clearance.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace skelgraph {
namespace {

using plan_test::addBlock;
using plan_test::addBoxWalls;

double unit(std::mt19937_64& rng) {
  return double(rng() >> 11) * 0x1.0p-53;
}

// ---------------------------------------------------------------------------------------
// A* against Dijkstra

SkeletonGraph randomGraph(std::mt19937_64& rng) {
  SkeletonGraph graph;
  const auto n = std::uint32_t(2 + rng() % 50);
  for (std::uint32_t i = 0; i < n; ++i) {
    graph.addVertex(VertexKind::Node, Vec3(10 * unit(rng), 10 * unit(rng), 0.05 + 5 * unit(rng)));
  }
  // Sparse enough that many graphs fall apart into several components.
  const std::uint64_t edges = rng() % (2 * std::uint64_t(n));
  for (std::uint64_t k = 0; k < edges; ++k) {
    const auto a = std::uint32_t(rng() % n);
    const auto b = std::uint32_t(rng() % n);
    if (a != b) graph.addEdge(a, b);
  }
  return graph;
}

// The documented cost model, written out independently of the planner.
std::vector<double> documentedCosts(const SkeletonGraph& graph, const DistanceMap& map, double w) {
  std::vector<double> costs;
  for (const Edge& e : graph.edges) {
    const Vec3& a = graph.vertices[e.source].position;
    const Vec3& b = graph.vertices[e.target].position;
    const double c = std::max(1e-3, std::min(map.distance(a), map.distance(b)));
    costs.push_back((a - b).norm() * (1 + w / c));
  }
  return costs;
}

// Plain O(n^2) Dijkstra over the edge list.
std::vector<double> dijkstra(const SkeletonGraph& graph, const std::vector<double>& costs,
                             std::uint32_t from) {
  const std::size_t n = graph.vertices.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<bool> done(n, false);
  dist[from] = 0;
  for (;;) {
    std::size_t best = n;
    for (std::size_t v = 0; v < n; ++v) {
      if (!done[v] && std::isfinite(dist[v]) && (best == n || dist[v] < dist[best])) best = v;
    }
    if (best == n) return dist;
    done[best] = true;
    for (std::size_t i = 0; i < graph.edges.size(); ++i) {
      const Edge& e = graph.edges[i];
      if (e.source == best) dist[e.target] = std::min(dist[e.target], dist[best] + costs[i]);
      if (e.target == best) dist[e.source] = std::min(dist[e.source], dist[best] + costs[i]);
    }
  }
}

void expectMatchesDijkstra(double clearance_weight, std::size_t distance_table_max_vertices) {
  const plan_test::FloorMap map(0.0);
  std::mt19937_64 rng(42);
  int compared = 0;
  int unreachable = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const SkeletonGraph graph = randomGraph(rng);
    const std::vector<double> costs = documentedCosts(graph, map, clearance_weight);
    // Cheapest edge between each pair, to check the returned path's cost.
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> edge_cost;
    for (std::size_t i = 0; i < graph.edges.size(); ++i) {
      const auto key = std::make_pair(graph.edges[i].source, graph.edges[i].target);
      const auto it = edge_cost.find(key);
      edge_cost[key] = it == edge_cost.end() ? costs[i] : std::min(it->second, costs[i]);
    }
    GraphPlannerOptions options;
    options.clearance_weight = clearance_weight;
    options.distance_table_max_vertices = distance_table_max_vertices;
    GraphPlanner planner(graph, map, options);
    const auto n = std::uint32_t(graph.vertices.size());
    for (int q = 0; q < 10; ++q) {
      const auto from = std::uint32_t(rng() % n);
      const auto to = std::uint32_t(rng() % n);
      const double expected = dijkstra(graph, costs, from)[to];
      const VertexPath path = planner.shortestPath(from, to);
      ASSERT_EQ(path.found, std::isfinite(expected)) << "trial " << trial;
      if (!path.found) {
        EXPECT_TRUE(path.vertices.empty());
        ++unreachable;
        continue;
      }
      ++compared;
      EXPECT_NEAR(path.cost, expected, 1e-9 * (1 + expected)) << "trial " << trial;
      ASSERT_FALSE(path.vertices.empty());
      EXPECT_EQ(path.vertices.front(), from);
      EXPECT_EQ(path.vertices.back(), to);
      double sum = 0;
      double length = 0;
      for (std::size_t i = 1; i < path.vertices.size(); ++i) {
        const std::uint32_t a = std::min(path.vertices[i - 1], path.vertices[i]);
        const std::uint32_t b = std::max(path.vertices[i - 1], path.vertices[i]);
        const auto it = edge_cost.find({a, b});
        ASSERT_NE(it, edge_cost.end()) << "path steps along a non-edge in trial " << trial;
        sum += it->second;
        length += (graph.vertices[a].position - graph.vertices[b].position).norm();
      }
      EXPECT_NEAR(sum, path.cost, 1e-9 * (1 + sum));
      EXPECT_NEAR(length, path.length_m, 1e-9 * (1 + length));
    }
  }
  // Both outcomes must have been exercised for the comparison to mean something.
  EXPECT_GT(compared, 1000);
  EXPECT_GT(unreachable, 100);
}

// The graphs have at most 51 vertices: the default limit gives them all a distance table
// (the A* heuristic), 0 none (the Euclidean heuristic alone).
TEST(GraphPlanner, AStarMatchesDijkstraOnRandomGraphs) {
  expectMatchesDijkstra(0.0, GraphPlannerOptions{}.distance_table_max_vertices);
  expectMatchesDijkstra(0.0, 0);
}

TEST(GraphPlanner, AStarMatchesDijkstraWithClearanceWeight) {
  expectMatchesDijkstra(0.7, GraphPlannerOptions{}.distance_table_max_vertices);
  expectMatchesDijkstra(0.7, 0);
}

TEST(GraphPlanner, ShortestPathRejectsBadIds) {
  SkeletonGraph graph;
  graph.addVertex(VertexKind::Node, Vec3::Zero());
  const plan_test::EmptyMap map;
  GraphPlanner planner(graph, map);
  EXPECT_TRUE(planner.shortestPath(0, 0).found);
  EXPECT_THROW(planner.shortestPath(0, 1), std::out_of_range);
}

TEST(GraphPlanner, RejectsMalformedGraphs) {
  const plan_test::EmptyMap map;
  SkeletonGraph dangling;
  dangling.addVertex(VertexKind::Node, Vec3::Zero());
  dangling.edges.push_back(Edge{0, 5, 1.0});
  EXPECT_THROW(GraphPlanner(dangling, map), std::invalid_argument);
  SkeletonGraph nan;
  nan.addVertex(VertexKind::Node, Vec3(std::nan(""), 0, 0));
  EXPECT_THROW(GraphPlanner(nan, map), std::invalid_argument);
  SkeletonGraph fine;
  GraphPlannerOptions negative;
  negative.clearance_weight = -1;
  EXPECT_THROW(GraphPlanner(fine, map, negative), std::invalid_argument);
  negative.clearance_weight = 0;
  negative.margin = -0.1;
  EXPECT_THROW(GraphPlanner(fine, map, negative), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Attachment and query edge cases: two closed rooms side by side, a closed cage in the
// left one, a three-vertex graph on the left and a two-vertex graph on the right.

struct TwoRooms {
  PointCloud cloud;
  SkeletonGraph graph;
  Vec3 in_cage{2.0, 5.0, 1.5};

  TwoRooms() {
    addBoxWalls(cloud, Vec3(0, 0, 0), Vec3(10, 10, 3), 0.2);
    addBlock(cloud, Vec3(5, 0, 0), Vec3(5, 10, 3), 0.2);  // the dividing wall, no door
    addBoxWalls(cloud, Vec3(1.5, 4.5, 1.0), Vec3(2.5, 5.5, 2.0), 0.1);  // the cage
    graph.meta.bounds = Aabb{Vec3(0, 0, 0), Vec3(10, 10, 3)};
    graph.meta.params = {{"resolution", "0.2"}, {"search_margin", "0.25"}};
    const auto l0 = graph.addVertex(VertexKind::Node, Vec3(2, 2, 1.5));
    const auto l1 = graph.addVertex(VertexKind::Node, Vec3(2, 8, 1.5));
    const auto l2 = graph.addVertex(VertexKind::Gate, Vec3(3.5, 5, 1.5));
    const auto r0 = graph.addVertex(VertexKind::Node, Vec3(7, 2, 1.5));
    const auto r1 = graph.addVertex(VertexKind::Node, Vec3(8, 8, 1.5));
    graph.addEdge(l0, l2);
    graph.addEdge(l2, l1);
    graph.addEdge(r0, r1);
  }
};

void expectPathShape(const PlanResult& r, const Vec3& start, const Vec3& goal) {
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_EQ(r.reason, PlanStatus::Found);
  EXPECT_TRUE(r.message.empty());
  ASSERT_FALSE(r.waypoints.empty());
  EXPECT_EQ(r.waypoints.front(), start);
  EXPECT_EQ(r.waypoints.back(), goal);
  for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
    EXPECT_NE(r.waypoints[i], r.waypoints[i - 1]) << "repeated waypoint " << i;
  }
  EXPECT_LE(r.length_m, r.raw_length_m + 1e-9);
  EXPECT_GE(r.length_m, (goal - start).norm() - 1e-9);
  EXPECT_GE(r.time_us, 0);
}

TEST(GraphPlanner, ReadsTheMarginFromTheGraphAndAllowsAnOverride) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  EXPECT_DOUBLE_EQ(GraphPlanner(scene.graph, map).margin(), 0.25);
  GraphPlannerOptions options;
  options.margin = 0.4;
  EXPECT_DOUBLE_EQ(GraphPlanner(scene.graph, map, options).margin(), 0.4);
  SkeletonGraph bare;
  EXPECT_DOUBLE_EQ(graphSearchMargin(bare), SkeletonParams{}.search_margin);
}

TEST(GraphPlanner, PlansWithinARoom) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlanner planner(scene.graph, map);
  const Vec3 start(2.0, 1.0, 1.5);
  const Vec3 goal(2.0, 9.0, 1.5);
  const PlanResult r = planner.plan(start, goal);
  expectPathShape(r, start, goal);
  // The cage stands between them, so the straight segment is no option.
  EXPECT_GT(r.length_m, (goal - start).norm() + 0.05);
}

TEST(GraphPlanner, StartEqualsGoal) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlanner planner(scene.graph, map);
  const Vec3 p(3, 3, 1);
  const PlanResult r = planner.plan(p, p);
  ASSERT_TRUE(r.found);
  ASSERT_EQ(r.waypoints.size(), 1u);
  EXPECT_EQ(r.waypoints[0], p);
  EXPECT_EQ(r.length_m, 0);
  EXPECT_EQ(r.raw_length_m, 0);
  // Even inside the cage, where no vertex is visible, staying put is a valid plan.
  EXPECT_TRUE(planner.plan(scene.in_cage, scene.in_cage).found);
}

TEST(GraphPlanner, StartAndGoalExactlyOnVertices) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlannerOptions options;
  options.shortcut = false;
  GraphPlanner planner(scene.graph, map, options);
  const Vec3 start = scene.graph.vertices[0].position;
  const Vec3 goal = scene.graph.vertices[1].position;
  const PlanResult r = planner.plan(start, goal);
  expectPathShape(r, start, goal);
  ASSERT_EQ(r.waypoints.size(), 3u);  // l0, l2, l1: no repeated end points
  EXPECT_EQ(r.waypoints[1], scene.graph.vertices[2].position);
  EXPECT_DOUBLE_EQ(r.length_m, r.raw_length_m);
}

TEST(GraphPlanner, ReportsEndsInObstacles) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlanner planner(scene.graph, map);
  const Vec3 free(3, 3, 1.5);
  PlanResult r = planner.plan(Vec3(5.0, 5.0, 1.5), free);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.reason, PlanStatus::StartInObstacle);
  EXPECT_NE(r.message.find("margin"), std::string::npos) << r.message;
  r = planner.plan(free, Vec3(4.9, 5.0, 1.5));
  EXPECT_EQ(r.reason, PlanStatus::GoalInObstacle);
  EXPECT_TRUE(r.waypoints.empty());
  // The same point is fine with a smaller margin.
  GraphPlannerOptions options;
  options.margin = 0.05;
  EXPECT_TRUE(GraphPlanner(scene.graph, map, options).plan(free, Vec3(4.9, 5.0, 1.5)).found);
}

TEST(GraphPlanner, ReportsEndsOutsideTheBounds) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlanner planner(scene.graph, map);
  const Vec3 free(3, 3, 1.5);
  EXPECT_EQ(planner.plan(Vec3(11, 5, 1.5), free).reason, PlanStatus::StartOutsideBounds);
  EXPECT_EQ(planner.plan(free, Vec3(3, 3, -1)).reason, PlanStatus::GoalOutsideBounds);
  EXPECT_EQ(planner.plan(Vec3(std::nan(""), 0, 0), free).reason, PlanStatus::InvalidPoint);
}

TEST(GraphPlanner, ReportsEndsThatSeeNoVertex) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlanner planner(scene.graph, map);
  const Vec3 free(3, 3, 1.5);
  PlanResult r = planner.plan(scene.in_cage, free);
  EXPECT_EQ(r.reason, PlanStatus::StartNotConnected) << r.message;
  r = planner.plan(free, scene.in_cage);
  EXPECT_EQ(r.reason, PlanStatus::GoalNotConnected) << r.message;

  SkeletonGraph empty;
  empty.meta = scene.graph.meta;
  GraphPlanner nothing(empty, map);
  r = nothing.plan(free, Vec3(4, 4, 1.5));
  EXPECT_EQ(r.reason, PlanStatus::StartNotConnected);
  EXPECT_NE(r.message.find("no vertices"), std::string::npos) << r.message;
}

TEST(GraphPlanner, ReportsGoalsInAnotherComponent) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlanner planner(scene.graph, map);
  const PlanResult r = planner.plan(Vec3(3, 3, 1.5), Vec3(7, 3, 1.5));
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.reason, PlanStatus::Unreachable) << r.message;
  // Within the right-hand component it works.
  const Vec3 start(6.5, 3, 1.5);
  const Vec3 goal(8.5, 7.5, 1.0);
  expectPathShape(planner.plan(start, goal), start, goal);
}

TEST(GraphPlanner, AttachesToAnotherCandidateToJoinComponents) {
  // A lone vertex right next to the start is its nearest, but the cage hides it from the
  // goal, whose nearest visible vertex is l1. The start also sees l0 and l2 (of l1's
  // component), which must be used instead.
  TwoRooms scene;
  const auto lone = scene.graph.addVertex(VertexKind::Node, Vec3(2.0, 4.0, 1.5));
  const KdTreeMap map(scene.cloud);
  GraphPlannerOptions options;
  options.shortcut = false;
  GraphPlanner planner(scene.graph, map, options);
  const Vec3 start(2.0, 3.7, 1.5);
  const Vec3 goal(2.0, 6.5, 1.5);
  const PlanResult r = planner.plan(start, goal);
  expectPathShape(r, start, goal);
  for (const Vec3& w : r.waypoints) EXPECT_NE(w, scene.graph.vertices[lone].position);
}

TEST(GraphPlanner, ReusesTheResultBuffer) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlanner planner(scene.graph, map);
  PlanResult r;
  planner.plan(Vec3(2, 1, 1.5), Vec3(2, 9, 1.5), r);
  ASSERT_TRUE(r.found);
  planner.plan(Vec3(5, 5, 1.5), Vec3(2, 9, 1.5), r);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.waypoints.empty());
  planner.plan(Vec3(2, 1, 1.5), Vec3(2, 9, 1.5), r);
  EXPECT_TRUE(r.found);
  EXPECT_TRUE(r.message.empty());
}

// ---------------------------------------------------------------------------------------
// Shortcutting on a field of pillars with a lattice graph of a few hundred vertices.

struct PillarField {
  PointCloud cloud;
  SkeletonGraph graph;
  double margin = 0.25;

  PillarField() {
    std::mt19937_64 rng(7);
    addBlock(cloud, Vec3(0, 0, 0), Vec3(20, 20, 0), 0.25);  // floor
    addBlock(cloud, Vec3(0, 0, 2), Vec3(20, 20, 2), 0.25);  // ceiling
    for (int i = 0; i < 40; ++i) {
      const Vec3 c(1 + 18 * unit(rng), 1 + 18 * unit(rng), 0);
      const double half = 0.2 + 0.5 * unit(rng);
      addBlock(cloud, c - Vec3(half, half, 0), c + Vec3(half, half, 2), 0.15);
    }
    graph.meta.bounds = Aabb{Vec3(0, 0, 0), Vec3(20, 20, 2)};
    graph.meta.params = {{"search_margin", "0.25"}};
  }

  // Lattice vertices every metre at mid height, joined to their 8 neighbours where the
  // segment keeps the margin.
  void buildLattice(const DistanceMap& map) {
    std::map<std::pair<int, int>, std::uint32_t> ids;
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) {
        const Vec3 p(0.5 + i, 0.5 + j, 1.0);
        if (map.distance(p) >= margin + 0.05) {
          ids[{i, j}] = graph.addVertex(VertexKind::Node, p, map.distance(p));
        }
      }
    }
    for (const auto& [key, id] : ids) {
      for (const auto& [di, dj] : {std::pair{1, 0}, {0, 1}, {1, 1}, {1, -1}}) {
        const auto it = ids.find({key.first + di, key.second + dj});
        if (it == ids.end()) continue;
        if (segmentClear(map, graph.vertices[id].position, graph.vertices[it->second].position,
                         margin)) {
          graph.addEdge(id, it->second);
        }
      }
    }
  }

  Vec3 randomFree(std::mt19937_64& rng, const DistanceMap& map) const {
    for (;;) {
      const Vec3 p(20 * unit(rng), 20 * unit(rng), 0.5 + unit(rng));
      if (map.distance(p) >= margin + 0.01) return p;
    }
  }
};

// Plans `queries` random queries in the field; every path found has the expected shape and
// every segment at least `min_clearance` from the map (dense sampling, independent of
// segmentClear's stepping). Returns the count found.
int pathsKeepingClearance(GraphPlanner& planner, const PillarField& field, const KdTreeMap& map,
                          std::mt19937_64& rng, int queries, double min_clearance) {
  int found = 0;
  for (int q = 0; q < queries; ++q) {
    const Vec3 start = field.randomFree(rng, map);
    const Vec3 goal = field.randomFree(rng, map);
    const PlanResult r = planner.plan(start, goal);
    if (!r.found) continue;
    ++found;
    expectPathShape(r, start, goal);
    for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
      const double c = segmentClearance(map, r.waypoints[i - 1], r.waypoints[i], 0.005);
      EXPECT_GE(c, min_clearance) << "segment " << i << " of query " << q;
    }
  }
  return found;
}

TEST(GraphPlanner, ShortcutSegmentsKeepTheClearance) {
  PillarField field;
  const KdTreeMap map(field.cloud);
  field.buildLattice(map);
  ASSERT_GT(field.graph.vertices.size(), 250u);
  std::mt19937_64 rng(3);
  for (const std::size_t window : {std::size_t(4), std::size_t(0), std::size_t(1)}) {
    GraphPlannerOptions options;
    options.shortcut_window = window;
    GraphPlanner planner(field.graph, map, options);
    EXPECT_GT(pathsKeepingClearance(planner, field, map, rng, 150, field.margin), 130)
        << "window " << window;
  }
}

// A margin above the graph's: its edges were checked at the graph's own, so those closer
// than the planner's must not carry a path (a path keeps the margin it reports, every segment
// of it).
TEST(GraphPlanner, AMarginAboveTheGraphsKeepsEverySegmentOfThePath) {
  PillarField field;
  const KdTreeMap map(field.cloud);
  field.buildLattice(map);
  const double margin = field.margin + 0.15;
  std::size_t closer_edges = 0;
  for (const Edge& e : field.graph.edges) {
    closer_edges += !segmentClear(map, field.graph.vertices[e.source].position,
                                  field.graph.vertices[e.target].position, margin, 0.0);
  }
  ASSERT_GT(closer_edges, 10u) << "the premise: edges closer than the planner's margin";
  for (const bool shortcut : {false, true}) {
    GraphPlannerOptions options;
    options.margin = margin;
    options.shortcut = shortcut;
    GraphPlanner planner(field.graph, map, options);
    std::mt19937_64 rng(5);
    EXPECT_GT(pathsKeepingClearance(planner, field, map, rng, 100, margin - 1e-3), 10)
        << "shortcut " << shortcut;
  }
}

TEST(GraphPlanner, ShortcutShortensAndCanBeTurnedOff) {
  PillarField field;
  const KdTreeMap map(field.cloud);
  field.buildLattice(map);
  GraphPlannerOptions raw_options;
  raw_options.shortcut = false;
  GraphPlanner raw(field.graph, map, raw_options);
  GraphPlanner pulled(field.graph, map);
  std::mt19937_64 rng(11);
  double raw_total = 0;
  double pulled_total = 0;
  for (int q = 0; q < 50; ++q) {
    const Vec3 start = field.randomFree(rng, map);
    const Vec3 goal = field.randomFree(rng, map);
    const PlanResult a = raw.plan(start, goal);
    const PlanResult b = pulled.plan(start, goal);
    ASSERT_EQ(a.found, b.found);
    if (!a.found) continue;
    EXPECT_DOUBLE_EQ(a.length_m, a.raw_length_m);
    EXPECT_DOUBLE_EQ(a.raw_length_m, b.raw_length_m);
    raw_total += a.length_m;
    pulled_total += b.length_m;
  }
  // The lattice zig-zags; pulling the string must save a good part of it.
  EXPECT_LT(pulled_total, 0.95 * raw_total);
}

TEST(GraphPlanner, QueryTimeOnALatticeOfAFewHundredVertices) {
  PillarField field;
  const KdTreeMap map(field.cloud);
  field.buildLattice(map);
  GraphPlanner planner(field.graph, map);
  std::mt19937_64 rng(5);
  std::vector<std::pair<Vec3, Vec3>> queries;
  for (int q = 0; q < 400; ++q)
    queries.emplace_back(field.randomFree(rng, map), field.randomFree(rng, map));
  PlanResult r;
  std::vector<double> times;
  for (const auto& [start, goal] : queries) {
    planner.plan(start, goal, r);
    if (r.found) times.push_back(r.time_us);
  }
  ASSERT_FALSE(times.empty());
  std::sort(times.begin(), times.end());
  std::cout << "[ timing   ] " << field.graph.vertices.size() << " vertices, "
            << field.graph.edges.size() << " edges, " << field.cloud.size()
            << " map points: median query " << times[times.size() / 2] << " us, 90% "
            << times[times.size() * 9 / 10] << " us\n";
}

// ---------------------------------------------------------------------------------------
// Clearance weight: a short route through a narrow gap against a long one round the end of
// the wall.

TEST(GraphPlanner, ClearanceWeightPrefersTheWidePassage) {
  PointCloud cloud;
  addBlock(cloud, Vec3(5, -3, -1), Vec3(5, -0.6, 1), 0.1);
  addBlock(cloud, Vec3(5, 0.6, -1), Vec3(5, 3, 1), 0.1);
  SkeletonGraph graph;
  graph.meta.bounds = Aabb{Vec3(-2, -8, -2), Vec3(12, 8, 2)};
  const auto a = graph.addVertex(VertexKind::Node, Vec3(0, 0, 0));
  const auto narrow = graph.addVertex(VertexKind::Gate, Vec3(5, 0, 0));
  const auto wide = graph.addVertex(VertexKind::Gate, Vec3(5, 5, 0));
  const auto b = graph.addVertex(VertexKind::Node, Vec3(10, 0, 0));
  graph.addEdge(a, narrow);
  graph.addEdge(narrow, b);
  graph.addEdge(a, wide);
  graph.addEdge(wide, b);
  const KdTreeMap map(cloud);

  const auto route = [&](double w) {
    GraphPlannerOptions options;
    options.clearance_weight = w;
    options.shortcut = false;
    GraphPlanner planner(graph, map, options);
    EXPECT_EQ(planner.shortestPath(a, b).vertices.size(), 3u);
    return planner.shortestPath(a, b).vertices[1];
  };
  EXPECT_EQ(route(0.0), narrow);
  EXPECT_EQ(route(2.0), wide);

  // The same through plan(): the waypoints pass the wide gate.
  GraphPlannerOptions options;
  options.clearance_weight = 2.0;
  options.shortcut = false;
  GraphPlanner planner(graph, map, options);
  const PlanResult r = planner.plan(Vec3(-1, 0, 0), Vec3(11, 0, 0));
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_NE(std::find(r.waypoints.begin(), r.waypoints.end(), graph.vertices[wide].position),
            r.waypoints.end());
}

// ---------------------------------------------------------------------------------------
// The planner's clearance field and the segment checks built on it: bounds that never
// exceed the map's distance, and answers identical to segmentClear's.

// Counts the queries made through it (and hides the k-d tree's type: a plain DistanceMap).
class CountingMap final : public DistanceMap {
 public:
  explicit CountingMap(const DistanceMap& map) : map_(&map) {}
  NearestObstacle nearest(const Vec3& p) const override {
    ++queries;
    return map_->nearest(p);
  }
  mutable std::size_t queries = 0;

 private:
  const DistanceMap* map_;
};

Vec3 uniformIn(std::mt19937_64& rng, const Aabb& box) {
  return box.min + Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(box.extent());
}

// A point whose clearance lies in [lo, hi], found by bisecting between a free point and its
// nearest obstacle point.
Vec3 pointWithClearance(std::mt19937_64& rng, const DistanceMap& map, const Aabb& box, double lo,
                        double hi) {
  for (;;) {
    const Vec3 free = uniformIn(rng, box);
    const NearestObstacle o = map.nearest(free);
    if (!(o.distance > hi)) continue;
    double near = 0;  // fractions of the way from the obstacle point to `free`
    double far = 1;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (near + far);
      const Vec3 p = o.point + mid * (free - o.point);
      const double d = map.distance(p);
      if (d >= lo && d <= hi) return p;
      (d < lo ? near : far) = mid;
    }
  }
}

TEST(ClearanceField, LowerBoundsNeverExceedTheMap) {
  PillarField field;
  const KdTreeMap map(field.cloud);
  const plan_test::FloorMap floor(0.0);
  const Aabb& box = field.graph.meta.bounds;
  std::mt19937_64 rng(21);
  struct Case {
    const DistanceMap* map;
    double resolution;
    bool concave;
  };
  for (const Case& c : {Case{&map, 0.3, true}, Case{&map, 0.7, true}, Case{&map, 0.3, false},
                        Case{&floor, 0.45, false}}) {
    plan::ClearanceField grid(*c.map, box, c.resolution, c.concave, 10'000'000);
    EXPECT_EQ(grid.filledCount(), 0u);  // lazy until asked
    double gap_sum = 0;
    int samples = 0;
    for (int i = 0; i < 20000; ++i) {
      Vec3 p = uniformIn(rng, box);
      if (i % 4 == 0) {
        // On nodes, edges and faces of cells too, where rounding picks the cell.
        for (int a = 0; a < 3; ++a) {
          if (rng() % 2 == 0)
            p[a] = box.min[a] + c.resolution * std::round((p[a] - box.min[a]) / c.resolution);
        }
        p = p.cwiseMin(box.max);
      }
      const double exact = c.map->distance(p);
      const double bound = grid.lowerBound(p);
      ASSERT_LE(bound, exact) << "at " << p.transpose() << ", resolution " << c.resolution
                              << (c.concave ? " (concave)" : " (Lipschitz)");
      if (exact >= field.margin) {
        gap_sum += exact - bound;
        ++samples;
      }
      // Every witness is an obstacle point: no nearer to p than p's clearance.
      plan::ClearanceField::Witnesses w;
      grid.witnesses(grid.cellIndex(p), w);
      EXPECT_GT(w.count, 0u);
      for (std::size_t k = 0; k < w.count; ++k) EXPECT_GE((w.points[k] - p).norm(), exact - 1e-4);
    }
    // And tight enough to be worth it in free space: the concave bound at 0.3 m is off by
    // centimetres.
    if (c.concave && c.resolution < 0.5) EXPECT_LT(gap_sum / samples, 0.05);
    EXPECT_LT(gap_sum / samples, 0.25);
    EXPECT_FALSE(grid.contains(box.max + Vec3(0, 0, grid.resolution() + 1e-9)));
    EXPECT_EQ(grid.lowerBound(box.min - Vec3(1, 1, 1)), -std::numeric_limits<double>::infinity());
  }
  // No obstacles at all: every bound is infinite.
  const plan_test::EmptyMap empty;
  plan::ClearanceField open(empty, box, 1.0, true, 2000);
  EXPECT_EQ(open.lowerBound(Vec3(3.3, 4.4, 1.1)), std::numeric_limits<double>::infinity());
  EXPECT_THROW(plan::ClearanceField(empty, box, 0.01, true, 1000), std::invalid_argument);
  EXPECT_THROW(plan::ClearanceField(empty, Aabb{}, 1.0, true, 1000), std::invalid_argument);
  EXPECT_THROW(plan::ClearanceField(empty, box, 0.0, true, 1000), std::invalid_argument);
}

TEST(ClearanceField, FillAllComputesEveryNodeOnce) {
  PillarField field;
  const KdTreeMap kd(field.cloud);
  const CountingMap map(kd);
  plan::ClearanceField grid(map, field.graph.meta.bounds, 0.5, true, 100000);
  EXPECT_EQ(grid.dims(), (std::array<std::size_t, 3>{41, 41, 5}));
  grid.lowerBound(Vec3(1, 1, 1));
  EXPECT_EQ(map.queries, 8u);
  grid.fillAll();
  EXPECT_EQ(map.queries, grid.nodeCount());
  EXPECT_EQ(grid.filledCount(), grid.nodeCount());
  grid.lowerBound(Vec3(7, 3, 0.5));
  EXPECT_EQ(map.queries, grid.nodeCount());
}

TEST(SegmentChecker, AgreesWithSegmentClear) {
  PillarField field;
  const KdTreeMap kd(field.cloud);
  const CountingMap map(kd);
  const Aabb& box = field.graph.meta.bounds;
  const double margin = field.margin;
  std::mt19937_64 rng(8);
  // Ends near margin + tolerance (1 mm), where segmentClear's samples decide.
  const auto near_margin = [&] {
    return pointWithClearance(rng, kd, box, margin + 0.5e-3, margin + 3e-3);
  };
  // Segments with random ends, ends near the margin, and segments grazing an obstacle:
  // through a point at about the margin, across the direction to its nearest obstacle.
  std::vector<std::pair<Vec3, Vec3>> segments;
  for (int i = 0; i < 3000; ++i) {
    const int kind = i % 4;
    if (kind == 0) {
      segments.emplace_back(uniformIn(rng, box), uniformIn(rng, box));
    } else if (kind == 1) {
      const Vec3 a = near_margin();
      segments.emplace_back(a, a + 3 * (uniformIn(rng, box) - a).normalized());
    } else {
      const Vec3 p = pointWithClearance(rng, kd, box, margin - 2e-3, margin + 4e-3);
      const Vec3 normal = (p - kd.nearest(p).point).normalized();
      Vec3 along = normal.cross(Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5));
      along = along.normalized() * (0.2 + 4 * unit(rng));
      segments.emplace_back(p - along, p + along);
    }
    // Keep the ends in the box (the checker only helps inside the field).
    segments.back().first = segments.back().first.cwiseMax(box.min).cwiseMin(box.max);
    segments.back().second = segments.back().second.cwiseMax(box.min).cwiseMin(box.max);
  }
  map.queries = 0;
  std::vector<bool> expected;
  for (const auto& [a, b] : segments) expected.push_back(segmentClear(map, a, b, margin));
  const std::size_t plain_queries = map.queries;
  const auto accepted = std::count(expected.begin(), expected.end(), true);
  EXPECT_GT(accepted, 300);
  EXPECT_LT(accepted, 2700);

  struct Case {
    double resolution;
    bool concave;
    bool eager;
  };
  for (const Case& c : {Case{0.3, true, true}, Case{0.3, true, false}, Case{0.6, true, true},
                        Case{0.3, false, true}}) {
    plan::ClearanceField grid(map, box, c.resolution, c.concave, 10'000'000);
    if (c.eager) grid.fillAll();
    plan::SegmentChecker checker(map, &grid);
    map.queries = 0;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const auto& [a, b] = segments[i];
      ASSERT_EQ(checker.segmentClear(a, b, margin), expected[i])
          << "segment " << i << " " << a.transpose() << " -> " << b.transpose() << ", resolution "
          << c.resolution;
    }
    // The checker's own queries and those of its fallbacks, not the field's fills.
    const std::size_t checker_queries = map.queries - (c.eager ? 0 : grid.filledCount());
    EXPECT_GE(checker_queries, checker.stats().map_queries);
    // Much cheaper than the plain checks, fallbacks included, on these mostly hard cases.
    EXPECT_LT(double(checker_queries), (c.resolution < 0.5 ? 0.5 : 0.6) * double(plain_queries))
        << "resolution " << c.resolution;
    EXPECT_LT(checker.stats().fallbacks, segments.size() / 10);
    // Without a field it is segmentClear.
    plan::SegmentChecker plain(map, nullptr);
    for (std::size_t i = 0; i < 200; ++i) {
      EXPECT_EQ(plain.segmentClear(segments[i].first, segments[i].second, margin), expected[i]);
    }
    // Points: the same verdict as map.distance(p) >= margin, near the margin too.
    for (int i = 0; i < 2000; ++i) {
      const Vec3 p = i % 2 == 0 ? uniformIn(rng, box)
                                : pointWithClearance(rng, kd, box, margin - 1e-4, margin + 1e-4);
      ASSERT_EQ(checker.pointClear(p, margin), kd.distance(p) >= margin) << p.transpose();
    }
  }
}

TEST(SegmentChecker, AgreesWithSegmentClearOnALipschitzMap) {
  // A map that is no k-d tree (the distance to a plane): the Lipschitz bound only.
  const plan_test::FloorMap map(0.0);
  const Aabb box{Vec3(0, 0, 0), Vec3(8, 8, 3)};
  plan::ClearanceField grid(map, box, 0.4, false, 100000);
  plan::SegmentChecker checker(map, &grid);
  std::mt19937_64 rng(4);
  for (int i = 0; i < 3000; ++i) {
    Vec3 a = uniformIn(rng, box);
    Vec3 b = uniformIn(rng, box);
    if (i % 3 == 0) a.z() = b.z() = 0.25 + 1e-3 + 1e-3 * unit(rng);  // along the margin
    if (i % 3 == 1) a.z() = 0.2505 + 1e-3 * unit(rng);               // starting at it
    ASSERT_EQ(checker.segmentClear(a, b, 0.25), segmentClear(map, a, b, 0.25))
        << a.transpose() << " -> " << b.transpose();
  }
}

TEST(GraphPlanner, ClearanceFieldKeepsTheAnswers) {
  // The same waypoints, reasons and lengths with no field, the default one (filled at
  // construction), a lazily filled one and a coarse one; ends are drawn anywhere, some in
  // obstacles or outside the bounds.
  PillarField field;
  const KdTreeMap map(field.cloud);
  field.buildLattice(map);
  GraphPlannerOptions none;
  none.clearance_field_resolution = -1;
  GraphPlannerOptions lazy;
  lazy.clearance_field_resolution = 0.3;
  lazy.precompute_clearance_field = false;
  GraphPlannerOptions coarse;
  coarse.clearance_field_resolution = 0.9;
  coarse.shortcut_window = 0;
  GraphPlannerOptions none_window0 = none;
  none_window0.shortcut_window = 0;
  GraphPlanner reference(field.graph, map, none);
  GraphPlanner reference0(field.graph, map, none_window0);
  GraphPlanner automatic(field.graph, map);
  GraphPlanner lazily(field.graph, map, lazy);
  GraphPlanner coarsely(field.graph, map, coarse);
  std::mt19937_64 rng(17);
  const Aabb wide{Vec3(-0.5, -0.5, -0.2), Vec3(20.5, 20.5, 2.2)};
  int found = 0;
  for (int q = 0; q < 300; ++q) {
    const bool anywhere = q % 5 == 0;
    const Vec3 start = anywhere ? uniformIn(rng, wide) : field.randomFree(rng, map);
    const Vec3 goal = q % 7 == 0
                          ? pointWithClearance(rng, map, field.graph.meta.bounds, 0.2505, 0.2525)
                          : field.randomFree(rng, map);
    const PlanResult expected = reference.plan(start, goal);
    found += expected.found ? 1 : 0;
    for (GraphPlanner* planner : {&automatic, &lazily}) {
      const PlanResult r = planner->plan(start, goal);
      ASSERT_EQ(r.reason, expected.reason) << "query " << q << ": " << r.message;
      EXPECT_EQ(r.message, expected.message);
      EXPECT_EQ(r.waypoints, expected.waypoints) << "query " << q;
      EXPECT_EQ(r.length_m, expected.length_m);
      EXPECT_EQ(r.raw_length_m, expected.raw_length_m);
    }
    const PlanResult expected0 = reference0.plan(start, goal);
    const PlanResult r0 = coarsely.plan(start, goal);
    ASSERT_EQ(r0.reason, expected0.reason) << "query " << q;
    EXPECT_EQ(r0.waypoints, expected0.waypoints) << "query " << q;
  }
  EXPECT_GT(found, 200);
}

TEST(GraphPlanner, RejectsUnusableClearanceFieldOptions) {
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  GraphPlannerOptions options;
  options.clearance_field_resolution = std::nan("");
  EXPECT_THROW(GraphPlanner(scene.graph, map, options), std::invalid_argument);
  options.clearance_field_resolution = 0.001;  // 3e10 nodes
  EXPECT_THROW(GraphPlanner(scene.graph, map, options), std::invalid_argument);
  // The automatic resolution coarsens instead, and a tiny limit leaves no field at all.
  options.clearance_field_resolution = 0;
  options.clearance_field_max_nodes = 10;
  GraphPlanner planner(scene.graph, map, options);
  expectPathShape(planner.plan(Vec3(2, 1, 1.5), Vec3(2, 9, 1.5)), Vec3(2, 1, 1.5), Vec3(2, 9, 1.5));
}

TEST(PairCache, RemembersPairsInOrderAndStaysBounded) {
  plan::PairCache cache(5000);
  EXPECT_FALSE(cache.find(1, 2).has_value());
  for (std::uint32_t i = 0; i < 3000; ++i) cache.insert(i, 2 * i + 1, i % 3 == 0);
  EXPECT_EQ(cache.size(), 3000u);
  for (std::uint32_t i = 0; i < 3000; ++i) {
    ASSERT_TRUE(cache.find(i, 2 * i + 1).has_value()) << i;
    EXPECT_EQ(*cache.find(i, 2 * i + 1), i % 3 == 0);
    if (2 * i + 1 != i) EXPECT_FALSE(cache.find(2 * i + 1, i).has_value());  // ordered pairs
  }
  cache.insert(7, 15, true);  // overwrite
  EXPECT_TRUE(*cache.find(7, 15));
  EXPECT_EQ(cache.size(), 3000u);
  // Past its limit it starts over rather than growing.
  for (std::uint32_t i = 0; i < 20000; ++i) cache.insert(100000 + i, i, true);
  EXPECT_LE(cache.size(), 5000u);
  EXPECT_TRUE(*cache.find(100000 + 19999, 19999));
}

// ---------------------------------------------------------------------------------------
// Grid baseline.

TEST(GridPlanner, OctileLengthInEmptySpace) {
  const plan_test::EmptyMap map;
  GridPlanner grid(map, Aabb{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.1, 0.25);
  EXPECT_EQ(grid.cellCount(), 1000u);
  EXPECT_EQ(grid.freeCellCount(), 1000u);
  const Vec3 start(0.05, 0.05, 0.05);
  const Vec3 goal(0.95, 0.55, 0.25);  // 9, 5 and 2 cells away
  const PlanResult r = grid.plan(start, goal);
  ASSERT_TRUE(r.found) << r.message;
  const double expected = 0.1 * (2 * std::sqrt(3.0) + 3 * std::sqrt(2.0) + 4);
  EXPECT_NEAR(r.length_m, expected, 1e-9);
  EXPECT_EQ(r.waypoints.front(), start);
  EXPECT_EQ(r.waypoints.back(), goal);
}

TEST(GridPlanner, KnownShortestPathAroundAWall) {
  // One layer of 7 x 5 cells of 1 m. Points at the centres of cells (3, 0) .. (3, 3) block
  // exactly those cells (their neighbours are 1 m away, above the 0.5 m margin). The way
  // round goes through (3, 4), entered and left straight, since a diagonal step may not
  // cut past the blocked (3, 3): 2 x (2 + 2 sqrt 2) + 2 = 6 + 4 sqrt 2 metres.
  PointCloud cloud;
  for (int y = 0; y <= 3; ++y) cloud.points.emplace_back(3.5f, float(y) + 0.5f, 0.5f);
  const KdTreeMap map(cloud);
  GridPlanner grid(map, Aabb{Vec3(0, 0, 0), Vec3(7, 5, 1)}, 1.0, 0.5);
  EXPECT_EQ(grid.freeCellCount(), 35u - 4u);
  const PlanResult r = grid.plan(Vec3(0.5, 0.5, 0.5), Vec3(6.5, 0.5, 0.5));
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_NEAR(r.length_m, 6 + 4 * std::sqrt(2.0), 1e-9);
  EXPECT_DOUBLE_EQ(r.raw_length_m, r.length_m);
  for (const Vec3& w : r.waypoints) EXPECT_GE(map.distance(w), 0.5);
}

TEST(GridPlanner, ReportsBlockedEndsAndUnreachableGoals) {
  PointCloud cloud;
  for (int y = 0; y <= 4; ++y) cloud.points.emplace_back(3.5f, float(y) + 0.5f, 0.5f);
  const KdTreeMap map(cloud);
  GridPlanner grid(map, Aabb{Vec3(0, 0, 0), Vec3(7, 5, 1)}, 1.0, 0.5);
  EXPECT_EQ(grid.plan(Vec3(0.5, 0.5, 0.5), Vec3(6.5, 0.5, 0.5)).reason, PlanStatus::Unreachable);
  EXPECT_EQ(grid.plan(Vec3(3.5, 1.5, 0.5), Vec3(0.5, 0.5, 0.5)).reason,
            PlanStatus::StartInObstacle);
  EXPECT_EQ(grid.plan(Vec3(0.5, 0.5, 0.5), Vec3(3.6, 2.5, 0.5)).reason, PlanStatus::GoalInObstacle);
  EXPECT_EQ(grid.plan(Vec3(0.5, 0.5, 0.5), Vec3(8, 0.5, 0.5)).reason,
            PlanStatus::GoalOutsideBounds);
  // A start in a free cell (its centre 0.64 m from a point in the cell's corner) but 0.14 m
  // from that point.
  PointCloud corner;
  corner.points.emplace_back(0.05f, 0.05f, 0.5f);
  const KdTreeMap corner_map(corner);
  GridPlanner corner_grid(corner_map, Aabb{Vec3(0, 0, 0), Vec3(7, 5, 1)}, 1.0, 0.5);
  const PlanResult near = corner_grid.plan(Vec3(0.15, 0.15, 0.5), Vec3(6.5, 0.5, 0.5));
  EXPECT_EQ(near.reason, PlanStatus::StartInObstacle) << near.message;
  EXPECT_TRUE(corner_grid.plan(Vec3(0.5, 0.5, 0.5), Vec3(6.5, 0.5, 0.5)).found);
  const PlanResult same = grid.plan(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5));
  EXPECT_TRUE(same.found);
  EXPECT_EQ(same.waypoints.size(), 1u);
}

TEST(GridPlanner, RefusesHugeGrids) {
  const plan_test::EmptyMap map;
  try {
    GridPlanner grid(map, Aabb{Vec3(0, 0, 0), Vec3(100, 100, 100)}, 0.01, 0.25);
    FAIL() << "a 10^12-cell grid was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the limit"), std::string::npos) << e.what();
  }
  GridPlannerOptions small;
  small.max_cells = 999;
  EXPECT_THROW(GridPlanner(map, Aabb{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.1, 0.25, small),
               std::invalid_argument);
  EXPECT_THROW(GridPlanner(map, Aabb{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.0, 0.25),
               std::invalid_argument);
  EXPECT_THROW(GridPlanner(map, Aabb{}, 0.1, 0.25), std::invalid_argument);
}

TEST(GridPlanner, GraphPathIsNoLongerThanTheGridPathAmongPillars) {
  // Both planners on the same map: the shortcut graph path should be close to the grid's
  // (which is itself up to ~8% above the true shortest path) or shorter.
  PillarField field;
  const KdTreeMap map(field.cloud);
  field.buildLattice(map);
  GraphPlanner graph_planner(field.graph, map);
  GridPlanner grid_planner(map, field.graph.meta.bounds, 0.2, field.margin);
  std::mt19937_64 rng(9);
  int compared = 0;
  for (int q = 0; q < 20; ++q) {
    const Vec3 start = field.randomFree(rng, map);
    const Vec3 goal = field.randomFree(rng, map);
    const PlanResult g = graph_planner.plan(start, goal);
    const PlanResult d = grid_planner.plan(start, goal);
    if (!g.found || !d.found) continue;
    ++compared;
    EXPECT_LT(g.length_m / d.length_m, 1.3) << "query " << q;
  }
  EXPECT_GT(compared, 10);
}

TEST(GridAStar, LandmarksKeepTheShortestPathsAndVisitLess) {
  // Two rooms split by a wall (two free components), the left one with a closed cage; the
  // landmarks are placed in the left room only.
  TwoRooms scene;
  const KdTreeMap map(scene.cloud);
  const map_detail::OccupancyGrid grid(map, scene.graph.meta.bounds, 0.2, 0.25, 10'000'000);
  plan::GridAStar plain(grid);
  plan::GridAStar alt(grid);
  const auto left = grid.cellOf(Vec3(3, 3, 1.5));
  ASSERT_TRUE(left && grid.isFree(*left));
  alt.addLandmarks(*left, 4);
  EXPECT_EQ(alt.landmarkCount(), 4u);
  std::mt19937_64 rng(12);
  std::vector<std::size_t> free;
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    if (grid.isFree(c)) free.push_back(c);
  }
  std::size_t plain_visits = 0;
  std::size_t alt_visits = 0;
  int found = 0;
  int unreachable = 0;
  for (int q = 0; q < 150; ++q) {
    const std::size_t from = free[rng() % free.size()];
    const std::size_t to = free[rng() % free.size()];
    double a = 0;
    double b = 0;
    const bool pa = plain.run(from, to, a);
    const bool pb = alt.run(from, to, b);
    ASSERT_EQ(pa, pb) << "query " << q;
    if (!pa) {
      ++unreachable;
      continue;
    }
    ++found;
    EXPECT_NEAR(a, b, 1e-9 * (1 + a)) << "query " << q;
    ASSERT_FALSE(alt.path().empty());
    EXPECT_EQ(alt.path().front(), from);
    EXPECT_EQ(alt.path().back(), to);
    double along = 0;  // the path's own steps add up to its length
    for (std::size_t i = 1; i < alt.path().size(); ++i) {
      along += (grid.center(alt.path()[i]) - grid.center(alt.path()[i - 1])).norm();
    }
    EXPECT_NEAR(along, b, 1e-9 * (1 + b));
    plain_visits += plain.visitedCount();
    alt_visits += alt.visitedCount();
  }
  EXPECT_GT(found, 50);
  EXPECT_GT(unreachable, 25);
  EXPECT_LE(alt_visits, plain_visits);  // in open rooms the octile distance is about right
  alt.addLandmarks(*left, 0);
  EXPECT_EQ(alt.landmarkCount(), 0u);
}

TEST(GridAStar, LandmarksVisitLessInASerpentine) {
  // Walls across a 12 x 10 m hall every 2 m, open at alternate ends: the octile distance
  // says little about the way round.
  PointCloud cloud;
  addBoxWalls(cloud, Vec3(0, 0, 0), Vec3(12, 10, 1), 0.1);
  for (int i = 1; i < 6; ++i) {
    const double x = 2.0 * i;
    const bool low_gap = i % 2 == 0;
    addBlock(cloud, Vec3(x, low_gap ? 1.5 : 0.0, 0), Vec3(x, low_gap ? 10.0 : 8.5, 1), 0.1);
  }
  const KdTreeMap map(cloud);
  const map_detail::OccupancyGrid grid(map, Aabb{Vec3(0, 0, 0), Vec3(12, 10, 1)}, 0.2, 0.3,
                                       1'000'000);
  plan::GridAStar plain(grid);
  plan::GridAStar alt(grid);
  const auto from = grid.cellOf(Vec3(1, 5, 0.5));
  const auto to = grid.cellOf(Vec3(11, 5, 0.5));
  ASSERT_TRUE(from && to && grid.isFree(*from) && grid.isFree(*to));
  alt.addLandmarks(*from, 4);
  double a = 0;
  double b = 0;
  ASSERT_TRUE(plain.run(*from, *to, a));
  ASSERT_TRUE(alt.run(*from, *to, b));
  EXPECT_NEAR(a, b, 1e-9 * a);
  EXPECT_GT(a, 40);  // the serpentine, not the 10 m straight line
  // Plain A* visits about every free cell; with landmarks little beyond the equally short
  // paths, which fill much of each 2 m corridor.
  EXPECT_LT(double(alt.visitedCount()), 0.8 * double(plain.visitedCount()));
}

TEST(PlanStatus, HasStableNames) {
  EXPECT_STREQ(toString(PlanStatus::Found), "found");
  EXPECT_STREQ(toString(PlanStatus::StartInObstacle), "start_in_obstacle");
  EXPECT_STREQ(toString(PlanStatus::Unreachable), "unreachable");
}

}  // namespace
}  // namespace skelgraph
