#include "view_slice.hpp"

#include <algorithm>

namespace skelgraph::view {

std::optional<HeightSlice> defaultHeightSlice(const FloorCeiling& layers,
                                              const SkeletonGraph& graph) {
  if (!layers.ceiling) return std::nullopt;
  double top = *layers.ceiling - kSliceBelowCeiling;
  // A vertex a little over the band (one placed close under a low ceiling) must not be cut
  // off: the point of the default is to show the graph.
  constexpr double kVertexHeadroom = 0.05;
  for (const Vertex& v : graph.vertices) top = std::max(top, v.position.z() + kVertexHeadroom);
  if (layers.floor && top <= *layers.floor) return std::nullopt;
  HeightSlice slice;
  slice.max = top;
  return slice;
}

PointCloud pointsInSlice(const PointCloud& cloud, const HeightSlice& slice) {
  PointCloud out;
  out.points.reserve(cloud.points.size());
  for (const Vec3f& p : cloud.points)
    if (slice.contains(p.z())) out.points.push_back(p);
  return out;
}

}  // namespace skelgraph::view
