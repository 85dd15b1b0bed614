// Routes along grid paths (bridges between pieces, closed cycles) keep their corners in the
// bounds. The grid's last cell along an axis overhangs the bounds when their extent is no
// multiple of the cell, and its centre, beyond the bounds, must not become a vertex: here the
// only way between two halves of a room is through that column of cells.

#include "skelgraph/online_skeleton.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/pipeline.hpp"

#include <gtest/gtest.h>

namespace {

using namespace skelgraph;

// Points `step` apart on the rectangle of the plane `axis` = `at` spanned by the two other
// axes over [lo, hi].
void addSheet(int axis, double at, const Vec3& lo, const Vec3& hi, double step, PointCloud& cloud) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  for (double a = lo[u]; a <= hi[u] + 1e-9; a += step)
    for (double b = lo[v]; b <= hi[v] + 1e-9; b += step) {
      Vec3 p;
      p[axis] = at;
      p[u] = a;
      p[v] = b;
      cloud.points.push_back(p.cast<float>());
    }
}

// A closed room 10.6 x 10 x 2.5 m split at y = 5 by a wall that stops at x = 9.85: the two
// halves meet only in the last 0.75 m of x, past the bounds' end at x = 10.1.
PointCloud roomSplitPastTheBounds() {
  const double step = 0.05, x = 10.6, y = 10, h = 2.5;
  PointCloud cloud;
  addSheet(2, 0, {0, 0, 0}, {x, y, 0}, step, cloud);
  addSheet(2, h, {0, 0, 0}, {x, y, 0}, step, cloud);
  addSheet(0, 0, {0, 0, 0}, {0, y, h}, step, cloud);
  addSheet(0, x, {0, 0, 0}, {0, y, h}, step, cloud);
  addSheet(1, 0, {0, 0, 0}, {x, 0, h}, step, cloud);
  addSheet(1, y, {0, 0, 0}, {x, 0, h}, step, cloud);
  addSheet(1, 5, {0, 0, 0}, {9.85, 0, h}, step, cloud);
  return cloud;
}

const Aabb kBounds{Vec3(0, 0, 0), Vec3(10.1, 10, 2.5)};

void expectInBounds(const SkeletonGraph& graph) {
  ASSERT_GT(graph.vertices.size(), 0u);
  for (const Vertex& v : graph.vertices)
    EXPECT_TRUE(kBounds.contains(v.position)) << v.position.transpose();
}

TEST(RouteBounds, ABatchBuildKeepsItsRoutesInTheBounds) {
  PipelineOptions options;
  options.bounds = kBounds;
  expectInBounds(buildFromCloud(roomSplitPastTheBounds(), preset("maze"), options).graph);
}

TEST(RouteBounds, AnOnlineUpdateKeepsItsRoutesInTheBounds) {
  SkeletonParams params = preset("maze");
  params.inside_fraction = 0;
  OnlineOptions options;
  options.voxel_size = 0;
  OnlineSkeleton online(params, kBounds, options);
  online.addPoints(roomSplitPastTheBounds());
  expectInBounds(online.graph());
  // A second update, as small as can be: its bridges and cycles are an update's own.
  PointCloud two;
  two.points.emplace_back(2.0f, 2.0f, 0.3f);
  two.points.emplace_back(2.0f, 8.0f, 0.3f);
  online.addPoints(two);
  expectInBounds(online.graph());
}

}  // namespace
