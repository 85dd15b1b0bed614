#pragma once
// Convex hull of unit directions with Qhull (reentrant libqhull_r). The paper (Sec. IV-D)
// builds each node's polyhedron from the hull of its black vertices projected on the unit
// sphere; the same call gives the fixed direction mesh.

#include "skelgraph/types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace skelgraph::detail {

/// Triangles of the convex hull of `points` (indices into points), oriented so that
/// (b - a) x (c - a) points away from the hull's interior. Throws std::runtime_error if
/// Qhull fails (fewer than 4 points, all coplanar, ...).
std::vector<std::array<std::uint32_t, 3>> sphereHull(const std::vector<Vec3>& points);

}  // namespace skelgraph::detail
