#pragma once
// Frontier verification (paper Sec. IV-B; docs/algorithm.md "Processing a frontier"): from
// a point on a frontier, cast along a direction and decide where a new node would go.

#include "skeleton/obstacle_field.hpp"
#include "skeleton/polyhedron_store.hpp"
#include "skelgraph/params.hpp"

#include <optional>
#include <vector>

namespace skelgraph::detail {

/// Starts 2 x search_margin out from `origin` along unit `dir` (invalid if that start is
/// within search_margin of an obstacle or polyhedron) and casts with cut-off
/// max_expansion_ray_length measured from `origin`. No hit: the candidate is origin + half
/// the cut-off. A hit farther than frontier_creation_threshold from origin: the midpoint of
/// origin and the hit. Otherwise, or if the candidate is outside the bounds, not clear, or
/// inside a polyhedron: nullopt.
std::optional<Vec3> verifyFrontierDirection(const ObstacleField& field,
                                            const PolyhedronStore& polyhedra,
                                            const SkeletonParams& params, const Vec3& origin,
                                            const Vec3& dir,
                                            std::vector<std::uint32_t>* blockers = nullptr);

}  // namespace skelgraph::detail
