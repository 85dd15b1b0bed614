// evaluate() on a hand-built graph in a closed corridor with a thin column, where the
// answers are known: one edge grazes the column, one vertex is isolated, and the far end of
// the corridor is more than max_segment from every vertex.

#include "plan_test_maps.hpp"
#include "skelgraph/evaluate.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace skelgraph {
namespace {

using plan_test::addBlock;
using plan_test::addBoxWalls;

// Corridor [0, 12] x [0, 2] x [0, 2]; a column at x = 4, y = 1.3, full height.
//   v0 (1, 1, 1) - v1 (3, 0.6, 1) - v2 (5, 0.6, 1) - v3 (5, 1.7, 1): valid edges
//   v1 - v3: passes 0.13 m from the column (invalid at margin 0.25)
//   v4 (1, 1.6, 1.5): no edges
// With max_segment 6 m nothing sees the last ~0.8 m of the free corridor (x > ~10.95), about
// 6.7% of the free volume.
struct Corridor {
  PointCloud cloud;
  SkeletonGraph graph;

  Corridor() {
    addBoxWalls(cloud, Vec3(0, 0, 0), Vec3(12, 2, 2), 0.1);
    addBlock(cloud, Vec3(4, 1.3, 0), Vec3(4, 1.3, 2), 0.05);
    graph.meta.bounds = Aabb{Vec3(0, 0, 0), Vec3(12, 2, 2)};
    graph.meta.params = {{"resolution", "0.2"}, {"search_margin", "0.25"}};
    const auto v0 = graph.addVertex(VertexKind::Node, Vec3(1, 1, 1));
    const auto v1 = graph.addVertex(VertexKind::Node, Vec3(3, 0.6, 1));
    const auto v2 = graph.addVertex(VertexKind::Node, Vec3(5, 0.6, 1));
    const auto v3 = graph.addVertex(VertexKind::Gate, Vec3(5, 1.7, 1));
    graph.addVertex(VertexKind::Node, Vec3(1, 1.6, 1.5));
    graph.addEdge(v0, v1);
    graph.addEdge(v1, v2);
    graph.addEdge(v2, v3);
    graph.addEdge(v1, v3);
  }
};

EvalOptions smallRun() {
  EvalOptions options;
  options.queries = 40;
  options.coverage_samples = 2000;
  return options;
}

TEST(Evaluate, CountsTheStructure) {
  Corridor c;
  const KdTreeMap map(c.cloud);
  const EvalReport r = evaluate(c.graph, map, smallRun());
  EXPECT_EQ(r.nodes, 4u);
  EXPECT_EQ(r.gates, 1u);
  EXPECT_EQ(r.edges, 4u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.largest_component, 4u);
  EXPECT_DOUBLE_EQ(r.margin, 0.25);
  EXPECT_DOUBLE_EQ(r.grid_resolution, 0.2);
}

TEST(Evaluate, FindsTheEdgeThatGrazesTheColumn) {
  Corridor c;
  const KdTreeMap map(c.cloud);
  const EvalReport r = evaluate(c.graph, map, smallRun());
  EXPECT_EQ(r.invalid_vertices, 0u);
  EXPECT_DOUBLE_EQ(r.valid_vertex_fraction, 1.0);
  EXPECT_EQ(r.invalid_edges, 1u);
  EXPECT_DOUBLE_EQ(r.valid_edge_fraction, 0.75);
  ASSERT_EQ(r.worst_edges.size(), 1u);
  const Offender& e = r.worst_edges[0];
  EXPECT_EQ(e.id, 3u);
  EXPECT_EQ(e.source, 1u);
  EXPECT_EQ(e.target, 3u);
  // The segment's closest approach to the column line is 0.3 / |(2, 1.1)| = 0.131 m.
  EXPECT_NEAR(e.clearance, 0.131, 0.01);
  EXPECT_NEAR(e.position.x(), 3.9, 0.15);

  // At a margin of 0.1 m the same edge is fine.
  EvalOptions lenient = smallRun();
  lenient.margin = 0.1;
  const EvalReport l = evaluate(c.graph, map, lenient);
  EXPECT_EQ(l.invalid_edges, 0u);
  EXPECT_DOUBLE_EQ(l.valid_edge_fraction, 1.0);
}

TEST(Evaluate, ListsInvalidVerticesWorstFirst) {
  Corridor c;
  c.graph.addVertex(VertexKind::Node, Vec3(4, 1.1, 1));   // 0.20 m from the column
  c.graph.addVertex(VertexKind::Node, Vec3(4, 1.45, 1));  // 0.15 m
  const KdTreeMap map(c.cloud);
  EvalOptions options = smallRun();
  options.queries = 0;
  EvalReport r = evaluate(c.graph, map, options);
  EXPECT_EQ(r.invalid_vertices, 2u);
  EXPECT_NEAR(r.valid_vertex_fraction, 5.0 / 7.0, 1e-12);
  ASSERT_EQ(r.worst_vertices.size(), 2u);
  EXPECT_EQ(r.worst_vertices[0].id, 6u);
  EXPECT_NEAR(r.worst_vertices[0].clearance, 0.15, 1e-3);
  EXPECT_EQ(r.worst_vertices[1].id, 5u);
  EXPECT_NEAR(r.worst_vertices[1].clearance, 0.20, 1e-3);
  options.max_offenders = 1;
  r = evaluate(c.graph, map, options);
  ASSERT_EQ(r.worst_vertices.size(), 1u);
  EXPECT_EQ(r.worst_vertices[0].id, 6u);
}

TEST(Evaluate, MeasuresTheCoverageGapAtTheFarEnd) {
  Corridor c;
  const KdTreeMap map(c.cloud);
  const EvalReport r = evaluate(c.graph, map, smallRun());
  // The column does not split the free space: one component holds every free cell.
  EXPECT_GT(r.component_cells, 0u);
  EXPECT_EQ(r.component_cells, r.grid_free_cells);
  EXPECT_EQ(r.coverage_samples, 2000u);
  EXPECT_NEAR(r.coverage, 0.933, 0.025);
  ASSERT_FALSE(r.uncovered_examples.empty());
  for (const Vec3& p : r.uncovered_examples) EXPECT_GT(p.x(), 10.8) << p.transpose();

  // Allowing 8 m segments closes the gap.
  EvalOptions longer = smallRun();
  longer.max_segment = 8;
  EXPECT_DOUBLE_EQ(evaluate(c.graph, map, longer).coverage, 1.0);
}

TEST(Evaluate, ComparesQueriesWithTheGrid) {
  Corridor c;
  const KdTreeMap map(c.cloud);
  const EvalReport r = evaluate(c.graph, map, smallRun());
  EXPECT_EQ(r.queries, 40u);
  EXPECT_GE(r.success_rate, 0.95);
  EXPECT_EQ(
      r.queries_found +
          [&] {
            std::size_t failed = 0;
            for (const auto& f : r.failures) failed += f.second;
            return failed;
          }(),
      r.queries);
  // Shortcut graph paths are near straight here; 26-connected grid paths are a little longer.
  EXPECT_GT(r.median_length_ratio, 0.8);
  EXPECT_LT(r.median_length_ratio, 1.05);
  EXPECT_LT(r.max_length_ratio, 1.5);
  EXPECT_GT(r.median_query_time_us, 0);
  EXPECT_GT(r.median_grid_query_time_us, 0);
}

TEST(Evaluate, IsDeterministicForASeed) {
  Corridor c;
  const KdTreeMap map(c.cloud);
  const EvalReport a = evaluate(c.graph, map, smallRun());
  const EvalReport b = evaluate(c.graph, map, smallRun());
  EXPECT_EQ(a.covered_samples, b.covered_samples);
  EXPECT_EQ(a.uncovered_examples, b.uncovered_examples);
  EXPECT_EQ(a.queries_found, b.queries_found);
  EXPECT_EQ(a.median_length_ratio, b.median_length_ratio);
  EXPECT_EQ(a.max_length_ratio, b.max_length_ratio);
  EvalOptions other = smallRun();
  other.seed = 2;
  const EvalReport d = evaluate(c.graph, map, other);
  EXPECT_NE(a.uncovered_examples, d.uncovered_examples);
}

TEST(Evaluate, RejectsUnusableInput) {
  Corridor c;
  const KdTreeMap map(c.cloud);
  SkeletonGraph empty;
  empty.meta = c.graph.meta;
  EXPECT_THROW(evaluate(empty, map), std::invalid_argument);
  SkeletonGraph unbounded = c.graph;
  unbounded.meta.bounds = Aabb{};
  EXPECT_THROW(evaluate(unbounded, map), std::invalid_argument);
  EvalOptions huge = smallRun();
  huge.grid_resolution = 0.001;
  EXPECT_THROW(evaluate(c.graph, map, huge), std::invalid_argument);
  EvalOptions bad = smallRun();
  bad.max_segment = 0;
  EXPECT_THROW(evaluate(c.graph, map, bad), std::invalid_argument);
}

TEST(Evaluate, HandlesAGraphOutsideTheFreeSpace) {
  // Every vertex inside the column's blocked core: no free component to sample from.
  Corridor c;
  SkeletonGraph graph;
  graph.meta = c.graph.meta;
  graph.addVertex(VertexKind::Node, Vec3(4, 1.3, 1));
  const KdTreeMap map(c.cloud);
  const EvalReport r = evaluate(graph, map, smallRun());
  EXPECT_EQ(r.invalid_vertices, 1u);
  EXPECT_EQ(r.component_cells, 0u);
  EXPECT_EQ(r.coverage_samples, 0u);
  EXPECT_TRUE(std::isnan(r.coverage));
  EXPECT_EQ(r.queries, 0u);
  EXPECT_TRUE(std::isnan(r.success_rate));
}

}  // namespace
}  // namespace skelgraph
