// The automatic start on open ground under a high ceiling: the point of largest clearance
// lies where no node ray reaches the map, so the build starts at the best point that sees
// the map in enough directions instead of refusing.

#include "skelgraph/params.hpp"
#include "skelgraph/pipeline.hpp"

#include <gtest/gtest.h>

namespace {

using namespace skelgraph;

TEST(StartFallback, OpenGroundUnderAHighCeilingStillBuilds) {
  PointCloud cloud;
  // The ground, a hair lower at the first corner: the start search's best point (its
  // clearance just under the ray length, above the ground) is in that corner, 0.25 m from two
  // sides of the bounds, where fewer than 4 of a node's rays meet the map.
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j)
      cloud.points.push_back(Vec3f(0.1f * i, 0.1f * j, i < 4 && j < 4 ? -0.05f : 0.0f));
  // Walls in the far corner; everything else is open ground 9 m below the ceiling.
  for (int i = 0; i <= 30; ++i)
    for (int k = 0; k <= 25; ++k) {
      cloud.points.push_back(Vec3f(35.0f + 0.1f * i, 35.0f, 0.1f * k));
      cloud.points.push_back(Vec3f(35.0f, 35.0f + 0.1f * i, 0.1f * k));
    }
  PipelineOptions options;
  options.bounds = Aabb{Vec3(0, 0, 0), Vec3(40, 40, 9)};
  const SkeletonParams params = preset("outdoor");
  const BuildResult result = buildFromCloud(cloud, params, options);
  EXPECT_GT(result.graph.vertices.size(), 10u);
  // Not the corner's point, which no node could grow from.
  EXPECT_GT(result.graph.meta.start.x() + result.graph.meta.start.y(), 2.0);
}

}  // namespace
