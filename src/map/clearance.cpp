#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <cmath>

namespace skelgraph {

bool segmentClear(const DistanceMap& map, const Vec3& a, const Vec3& b, double margin,
                  double tolerance) {
  const Vec3 d = b - a;
  const double length = d.norm();
  if (!std::isfinite(length)) return false;
  double t = 0;
  for (;;) {
    const Vec3 p = length > 0 ? Vec3(a + d * (t / length)) : a;
    const double slack = map.distance(p) - margin;
    if (!(slack >= tolerance)) return false;  // also catches NaN
    if (t >= length) return true;
    // Every point within `slack` of p is still at least `margin` away (1-Lipschitz).
    t = std::min(length, t + slack);
  }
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
