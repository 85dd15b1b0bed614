#pragma once
// Exact clearance checks of points and straight segments against a DistanceMap.

#include "skelgraph/distance_map.hpp"

namespace skelgraph {

/// True if every point of segment [a, b] is at least `margin` from every obstacle.
/// Exact for an exact map: it steps by (distance - margin), which the 1-Lipschitz distance
/// allows without skipping anything, and reports "blocked" once the slack falls below
/// `tolerance` (so a segment grazing at exactly the margin counts as blocked).
bool segmentClear(const DistanceMap& map, const Vec3& a, const Vec3& b, double margin,
                  double tolerance = 1e-3);

/// Smallest obstacle distance along [a, b], sampled every `step` metres (for reports).
double segmentClearance(const DistanceMap& map, const Vec3& a, const Vec3& b, double step);

}  // namespace skelgraph
