#pragma once
// Small exact geometric primitives used by the polyhedron store and frontier code.

#include "skelgraph/types.hpp"

#include <optional>

namespace skelgraph::detail {

/// Möller-Trumbore: distance t >= 0 along unit `dir` at which the ray from `origin` meets
/// triangle (a, b, c), either side; nullopt if it misses or t > max_t.
std::optional<double> rayTriangle(const Vec3& origin, const Vec3& dir, const Vec3& a, const Vec3& b,
                                  const Vec3& c, double max_t);

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// True if the projection of p on the plane of (a, b, c) falls inside the triangle.
bool projectsInsideTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace skelgraph::detail
