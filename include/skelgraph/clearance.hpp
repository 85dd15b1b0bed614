#pragma once
// Exact clearance checks of points and straight segments against a DistanceMap.

#include "skelgraph/distance_map.hpp"

namespace skelgraph {

/// True if every point of segment [a, b] is at least `margin` from every obstacle, through
/// DistanceMap::castSphere: exact for an exact map. A segment that comes closer than
/// margin + tolerance may count as blocked (so one grazing at exactly the margin does).
bool segmentClear(const DistanceMap& map, const Vec3& a, const Vec3& b, double margin,
                  double tolerance = 1e-3);

/// Smallest obstacle distance along [a, b], sampled every `step` metres (for reports).
double segmentClearance(const DistanceMap& map, const Vec3& a, const Vec3& b, double step);

}  // namespace skelgraph
