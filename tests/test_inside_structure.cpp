// The inside restriction on an open scan: a bent tunnel, open at both ends, in a box much
// larger than the tunnel (as a mine or cave scan's bounding box is). With inside_fraction
// the skeleton stays in the tunnel; without, growth and re-seeding fill the box around it.
// The evaluation's inside mode samples the tunnel only and counts what lies outside.

#include "skelgraph/evaluate.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace skelgraph {
namespace {

// An L-shaped tube of radius 1.5 m: along x from (2, 5, 5) to (14, 5, 5), then along y to
// (14, 15, 5); both ends open. The box is 20 x 20 x 10 m.
PointCloud bentTunnel() {
  PointCloud cloud;
  const double r = 1.5, step = 0.08;
  for (double t = 2; t <= 14; t += step)
    for (double a = 0; a < 2 * M_PI; a += step / r)
      cloud.points.emplace_back(float(t), float(5 + r * std::cos(a)), float(5 + r * std::sin(a)));
  for (double t = 5; t <= 15; t += step)
    for (double a = 0; a < 2 * M_PI; a += step / r)
      cloud.points.emplace_back(float(14 + r * std::cos(a)), float(t), float(5 + r * std::sin(a)));
  return cloud;
}

struct Built {
  SkeletonGraph graph;
  EvalReport report;
};

Built buildAndEvaluate(const PointCloud& cloud, double inside_fraction) {
  SkeletonParams params = preset("cave");
  params.inside_fraction = inside_fraction;
  PipelineOptions options;
  options.bounds = Aabb{Vec3(0, 0, 0), Vec3(20, 20, 10)};
  options.start = Vec3(6, 5, 5);
  BuildResult result = buildFromCloud(cloud, params, options);
  const KdTreeMap map(cloud);
  EvalOptions eval;
  eval.inside = true;
  eval.inside_fraction = 0.7;
  eval.queries = 30;
  eval.coverage_samples = 500;
  return {result.graph, evaluate(result.graph, map, eval)};
}

TEST(InsideStructure, GrowthStaysInAnOpenTunnel) {
  const PointCloud cloud = bentTunnel();
  const Built inside = buildAndEvaluate(cloud, 0.7);
  const Built everywhere = buildAndEvaluate(cloud, 0);

  EXPECT_EQ(inside.report.vertices_outside, 0u);
  EXPECT_EQ(inside.report.valid_vertex_fraction, 1.0);
  EXPECT_EQ(inside.report.valid_edge_fraction, 1.0);
  EXPECT_GE(inside.report.coverage, 0.97);
  EXPECT_GE(inside.report.success_rate, 0.97);
  // Every vertex within the tube: no more than its radius from the axis.
  for (const Vertex& v : inside.graph.vertices) {
    const Vec3& p = v.position;
    const double off_x_leg = std::hypot(p.y() - 5, p.z() - 5);
    const double off_y_leg = std::hypot(p.x() - 14, p.z() - 5);
    EXPECT_LT(std::min(p.x() <= 15.5 ? off_x_leg : 1e9, p.y() >= 3.5 ? off_y_leg : 1e9), 1.5)
        << p.transpose();
  }

  // Without the restriction the box around the tube gets vertices too, and many more.
  EXPECT_GT(everywhere.report.vertices_outside, everywhere.graph.vertices.size() / 4);
  EXPECT_GT(everywhere.graph.vertices.size(), 2 * inside.graph.vertices.size());
  // Both modes of the evaluation see the same enclosed space.
  EXPECT_EQ(inside.report.grid_inside_cells, everywhere.report.grid_inside_cells);
}

// Bounds that crop the tunnel on all four sides, which has a hole in its wall (as scans
// have gaps) inside them: the scan goes on past the cuts, so the space around the tube
// stays outside and the graph keeps to the tube. Cut sides that blocked would enclose that
// space, and re-seeding would fill it through the hole.
TEST(InsideStructure, GrowthStaysInAnOpenTunnelCutByTheBounds) {
  PointCloud cloud;
  for (const Vec3f& p : bentTunnel().points) {
    const bool hole = p.x() > 6 && p.x() < 8 && p.y() > 6 && p.z() > 4.5 && p.z() < 5.5;
    if (!hole) cloud.points.push_back(p);
  }
  PipelineOptions options;
  // In z the tube's own extent: the bounds crop its sides only.
  options.bounds = Aabb{Vec3(3, 3.8, 3.4), Vec3(12, 9, 6.6)};
  options.start = Vec3(6, 5, 5);
  const BuildResult result = buildFromCloud(cloud, preset("cave"), options);
  ASSERT_GE(result.graph.vertices.size(), 2u);
  double reach = 0;
  for (const Vertex& v : result.graph.vertices) {
    const Vec3& p = v.position;
    EXPECT_LT(std::hypot(p.y() - 5, p.z() - 5), 1.5) << p.transpose();
    reach = std::max(reach, p.x());
  }
  EXPECT_GT(reach, 10.0);  // along the tube towards the crop's end
}

TEST(InsideStructure, AStartOutsideTheScanIsRefusedWithTheParameterNamed) {
  SkeletonParams params = preset("cave");
  PipelineOptions options;
  options.bounds = Aabb{Vec3(0, 0, 0), Vec3(20, 20, 10)};
  options.start = Vec3(6, 5, 8.5);  // above the tunnel
  try {
    buildFromCloud(bentTunnel(), params, options);
    FAIL() << "a start outside the enclosed space was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inside_fraction"), std::string::npos) << e.what();
  }
}

TEST(InsideStructure, TheAutomaticStartLiesInTheTunnel) {
  SkeletonParams params = preset("cave");
  PipelineOptions options;
  options.bounds = Aabb{Vec3(0, 0, 0), Vec3(20, 20, 10)};
  const BuildResult result = buildFromCloud(bentTunnel(), params, options);
  const Vec3 s = result.graph.meta.start;
  EXPECT_LT(std::min(std::hypot(s.y() - 5, s.z() - 5), std::hypot(s.x() - 14, s.z() - 5)), 1.5)
      << s.transpose();
}

}  // namespace
}  // namespace skelgraph
