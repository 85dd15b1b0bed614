#pragma once
// The height band `skelgraph view` and `skelgraph render` show first. A building's ceiling
// is a slab of points over the whole map: seen from above it hides the skeleton, so the
// first picture stops just under it.

#include "skelgraph/graph.hpp"
#include "skelgraph/map_setup.hpp"
#include "skelgraph/types.hpp"

#include <limits>
#include <optional>

namespace skelgraph::view {

/// A band of heights (m), bounds included; -inf / +inf: open on that side.
struct HeightSlice {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();

  bool contains(double z) const { return z >= min && z <= max; }
};

/// How far under a detected ceiling the default band stops (m): the ceiling layer's own
/// spread (a 0.1 m histogram bin and the scan's noise) stays out of the picture.
inline constexpr double kSliceBelowCeiling = 0.25;

/// Everything from the bottom up to kSliceBelowCeiling under the detected ceiling, though
/// never under the highest vertex (the whole graph stays in view). nullopt (all heights)
/// for a map without a ceiling, or where that band would not reach above its floor.
std::optional<HeightSlice> defaultHeightSlice(const FloorCeiling& layers,
                                              const SkeletonGraph& graph);

/// The points of `cloud` inside `slice`, in their order.
PointCloud pointsInSlice(const PointCloud& cloud, const HeightSlice& slice);

}  // namespace skelgraph::view
