#pragma once
// String pulling: straight segments in place of runs of waypoints, where the map allows.

#include "skelgraph/distance_map.hpp"

#include <vector>

namespace skelgraph::plan {

/// Sum of the segment lengths of a polyline.
double polylineLength(const std::vector<Vec3>& points);

/// Writes into `out` a sub-sequence of `in` (first and last kept) in which every segment
/// between non-consecutive input waypoints passes segmentClear(map, ., ., margin); segments
/// between consecutive input waypoints are kept as they are. From each kept waypoint it
/// jumps to the farthest later one it can see among the last one and the next `window`
/// (0: all of them, exact farthest-visible; the window bounds the work on long paths).
void shortcutPath(const DistanceMap& map, double margin, std::size_t window,
                  const std::vector<Vec3>& in, std::vector<Vec3>& out);

}  // namespace skelgraph::plan
