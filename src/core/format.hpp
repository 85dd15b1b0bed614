#pragma once
// Short text forms of numbers and points for messages (map grids, planners).

#include "skelgraph/types.hpp"

#include <cstdio>
#include <string>

namespace skelgraph::core {

inline std::string formatMetres(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f m", value);
  return buffer;
}

inline std::string formatPoint(const Vec3& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return buffer;
}

}  // namespace skelgraph::core
