#pragma once
// String pulling: straight segments in place of runs of waypoints, where the map allows.

#include "skelgraph/distance_map.hpp"

#include <cstddef>
#include <functional>
#include <vector>

namespace skelgraph::plan {

/// Sum of the segment lengths of a polyline.
double polylineLength(const std::vector<Vec3>& points);

/// visible(i, j), i < j - 1: whether the straight segment in[i] -> in[j] may replace the
/// waypoints between them.
using Visibility = std::function<bool(std::size_t, std::size_t)>;

/// Writes into `out` a sub-sequence of `in` (first and last kept) in which every segment
/// between non-consecutive input waypoints passed visible(); segments between consecutive
/// input waypoints are kept as they are. From each kept waypoint it jumps to the farthest
/// later one it can see among the last one and the next `window` (0: all of them, exact
/// farthest-visible; the window bounds the work on long paths).
void shortcutPath(std::size_t window, const std::vector<Vec3>& in, const Visibility& visible,
                  std::vector<Vec3>& out);

}  // namespace skelgraph::plan
