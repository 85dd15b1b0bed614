#pragma once
// The check every graph writer makes first: no file format spells NaN or infinity.

#include "skelgraph/graph.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skelgraph::detail {

/// Throws std::runtime_error naming the first vertex whose position or clearance is not
/// finite.
inline void checkFiniteVertices(const SkeletonGraph& graph) {
  for (std::size_t i = 0; i < graph.vertices.size(); ++i) {
    const Vertex& v = graph.vertices[i];
    if (!v.position.allFinite() || !std::isfinite(v.clearance)) {
      throw std::runtime_error("cannot write graph: vertex " + std::to_string(i) +
                               ": position or clearance is not finite");
    }
  }
}

}  // namespace skelgraph::detail
