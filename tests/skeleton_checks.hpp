#pragma once
// Property checks on built skeletons shared by the end-to-end tests.

#include "skelgraph/clearance.hpp"
#include "skelgraph/graph.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace skelgraph::testing {

/// Every vertex and every edge (sampled every 2 cm) at least `margin` from every map point.
inline ::testing::AssertionResult graphIsCollisionFree(const SkeletonGraph& g,
                                                       const DistanceMap& map, double margin) {
  for (std::size_t i = 0; i < g.vertices.size(); ++i) {
    const double c = map.distance(g.vertices[i].position);
    if (c < margin) {
      return ::testing::AssertionFailure()
             << "vertex " << i << " has clearance " << c << " < " << margin;
    }
  }
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const auto& e = g.edges[i];
    const double c =
        segmentClearance(map, g.vertices[e.source].position, g.vertices[e.target].position, 0.02);
    if (c < margin - 1e-6) {
      return ::testing::AssertionFailure()
             << "edge " << i << " (" << e.source << "-" << e.target << ") has clearance " << c;
    }
  }
  return ::testing::AssertionSuccess();
}

/// Fraction of probes that see some vertex (collision-free segment at `margin`, <= max_dist).
inline double probeCoverage(const SkeletonGraph& g, const DistanceMap& map,
                            const std::vector<Vec3>& probes, double margin, double max_dist,
                            std::vector<Vec3>* missed = nullptr) {
  std::size_t seen = 0;
  for (const Vec3& p : probes) {
    bool ok = false;
    for (const auto& v : g.vertices) {
      if ((v.position - p).norm() <= max_dist && segmentClear(map, p, v.position, margin)) {
        ok = true;
        break;
      }
    }
    seen += ok;
    if (!ok && missed) missed->push_back(p);
  }
  return probes.empty() ? 1.0 : double(seen) / double(probes.size());
}

/// Independent cycles of the graph: E - V + C.
inline long cyclomaticNumber(const SkeletonGraph& g) {
  return long(g.edges.size()) - long(g.vertices.size()) + long(g.connectedComponents());
}

}  // namespace skelgraph::testing
