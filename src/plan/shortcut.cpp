#include "plan/shortcut.hpp"

#include "skelgraph/clearance.hpp"

#include <algorithm>

namespace skelgraph::plan {

double polylineLength(const std::vector<Vec3>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

namespace {

// The farthest waypoint after `from` that it can see among the next `window` ones and the
// last one, or from + 1 if none of those beyond it.
std::size_t farthestVisible(const DistanceMap& map, double margin, std::size_t window,
                            const std::vector<Vec3>& in, std::size_t from) {
  const std::size_t last = in.size() - 1;
  if (from + 1 >= last) return last;
  if (segmentClear(map, in[from], in[last], margin)) return last;
  // Scanning back from the far end, the first visible waypoint is the farthest one.
  const std::size_t far = window == 0 ? last - 1 : std::min(last - 1, from + window);
  for (std::size_t j = far; j > from + 1; --j) {
    if (segmentClear(map, in[from], in[j], margin)) return j;
  }
  return from + 1;
}

}  // namespace

void shortcutPath(const DistanceMap& map, double margin, std::size_t window,
                  const std::vector<Vec3>& in, std::vector<Vec3>& out) {
  out.clear();
  if (in.empty()) return;
  out.push_back(in.front());
  for (std::size_t i = 0; i + 1 < in.size();) {
    i = farthestVisible(map, margin, window, in, i);
    out.push_back(in[i]);
  }
}

}  // namespace skelgraph::plan
