#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <cmath>

namespace skelgraph {

bool segmentClear(const DistanceMap& map, const Vec3& a, const Vec3& b, double margin,
                  double tolerance) {
  const Vec3 d = b - a;
  const double length = d.norm();
  if (!std::isfinite(length) || !a.allFinite()) return false;
  // A contact anywhere on the segment (closer than margin + tolerance) blocks it; the
  // backend answers in one traversal or by sphere tracing.
  const Vec3 dir = length > 0 ? Vec3(d / length) : Vec3::UnitX();
  return !map.castSphere(a, dir, length, margin, tolerance);
}

double segmentClearance(const DistanceMap& map, const Vec3& a, const Vec3& b, double step) {
  const double length = (b - a).norm();
  const int n = std::max(1, int(std::ceil(length / std::max(step, 1e-6))));
  double worst = map.distance(a);
  for (int i = 1; i <= n; ++i) {
    worst = std::min(worst, map.distance(a + (b - a) * (double(i) / n)));
  }
  return worst;
}

}  // namespace skelgraph
