#include "plan/shortcut.hpp"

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
std::size_t farthestVisible(std::size_t window, std::size_t last, const Visibility& visible,
                            std::size_t from) {
  if (from + 1 >= last) return last;
  if (visible(from, last)) return last;
  // Scanning back from the far end, the first visible waypoint is the farthest one.
  const std::size_t far = window == 0 ? last - 1 : std::min(last - 1, from + window);
  for (std::size_t j = far; j > from + 1; --j) {
    if (visible(from, j)) return j;
  }
  return from + 1;
}

}  // namespace

void shortcutPath(std::size_t window, const std::vector<Vec3>& in, const Visibility& visible,
                  std::vector<Vec3>& out) {
  out.clear();
  if (in.empty()) return;
  out.push_back(in.front());
  for (std::size_t i = 0; i + 1 < in.size();) {
    i = farthestVisible(window, in.size() - 1, visible, i);
    out.push_back(in[i]);
  }
}

}  // namespace skelgraph::plan
