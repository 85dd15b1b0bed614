// The unseen points of a tile, kept across its piece builds, are those a search over every
// vertex finds at each step.

#include "skeleton/obstacle_field.hpp"
#include "skelgraph/clearance.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/scenes.hpp"
#include "tiles/tile_pieces.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace skelgraph {
namespace {

// The plain definition: every lattice point two margins clear, in order of clearance
// (lattice order among equals), that no vertex within a ray sees.
std::vector<Vec3> unseenByEveryVertex(const DistanceMap& field, const Aabb& own,
                                      const SkeletonGraph& graph, const SkeletonParams& params) {
  const double spacing = std::max(1.0, params.reseed_spacing);
  const Vec3 extent = own.extent();
  int n[3];
  Vec3 step;
  for (int axis = 0; axis < 3; ++axis) {
    n[axis] = std::max(1, int(extent[axis] / spacing));
    step[axis] = extent[axis] / n[axis];
  }
  std::vector<std::pair<double, Vec3>> unseen;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const Vec3 p = own.min + step.cwiseProduct(Vec3(i + 0.5, j + 0.5, k + 0.5));
        const double clearance = field.distance(p);
        if (clearance < 2 * params.search_margin) continue;
        const bool seen =
            std::any_of(graph.vertices.begin(), graph.vertices.end(), [&](const auto& v) {
              return (v.position - p).norm() <= params.max_ray_length &&
                     segmentClear(field, p, v.position, params.search_margin);
            });
        if (!seen) unseen.emplace_back(clearance, p);
      }
  std::stable_sort(unseen.begin(), unseen.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Vec3> out;
  for (const auto& entry : unseen) out.push_back(entry.second);
  return out;
}

TEST(UnseenPoints, AreThoseNoVertexSeesAfterEveryPieceAdded) {
  SceneOptions options;
  options.size = 20;
  const Scene scene = generateScene("maze", options);
  const KdTreeMap map(scene.cloud);
  const SkeletonParams params = preset(scene.preset);
  const detail::ObstacleField field(map, scene.bounds, params);
  const Aabb own = scene.bounds;
  detail::UnseenPoints lattice(field, own, params);

  SkeletonGraph graph;
  const std::vector<Vec3> before = lattice.update(graph);
  ASSERT_EQ(before, unseenByEveryVertex(field, own, graph, params));
  ASSERT_GT(before.size(), 4u);
  // Pieces of one vertex each, at unseen points, until few are left; the second vertex of
  // each piece lies exactly a ray away along x from the first, where a cube of the search's
  // buckets may end.
  std::size_t steps = 0;
  for (std::vector<Vec3> unseen = before; !unseen.empty() && steps < 6; ++steps) {
    SkeletonGraph piece;
    Vertex v;
    v.position = unseen.front();
    piece.vertices.push_back(v);
    v.position = unseen.front() + Vec3(params.max_ray_length, 0, 0);
    piece.vertices.push_back(v);
    detail::appendPiece(graph, piece);
    unseen = lattice.update(graph);
    const std::vector<Vec3> expected = unseenByEveryVertex(field, own, graph, params);
    ASSERT_EQ(unseen, expected) << "after piece " << steps;
    EXPECT_LT(unseen.size(), before.size());
  }
  EXPECT_EQ(steps, 6u);
}

}  // namespace
}  // namespace skelgraph
