#pragma once
// Small exact geometric primitives used by the polyhedron store and frontier code.

#include "skelgraph/types.hpp"

#include <cmath>
#include <optional>

namespace skelgraph::detail {

/// Möller-Trumbore: distance t >= 0 along unit `dir` at which the ray from `origin` meets
/// triangle (a, b, c), either side; nullopt if it misses or t > max_t. Inline: polyhedron
/// rays test ~13 triangles each, and the call cost a tenth of the test.
inline std::optional<double> rayTriangle(const Vec3& origin, const Vec3& dir, const Vec3& a,
                                         const Vec3& b, const Vec3& c, double max_t) {
  const Vec3 e1 = b - a;
  const Vec3 e2 = c - a;
  const Vec3 pvec = dir.cross(e2);
  const double det = e1.dot(pvec);
  if (std::abs(det) < 1e-14) return std::nullopt;  // ray parallel to the plane
  const Vec3 tvec = origin - a;
  // Most triangles a ray is tested against are misses: reject them on u, v and t scaled by
  // det, before the division. Only clear misses are rejected here (a relative slack far
  // above the rounding of the division), so the exact test below decides the same as
  // without this step, bit for bit.
  const double sign = det > 0 ? 1.0 : -1.0;
  const double scale = std::abs(det) * (1 + 1e-12);
  const double su = sign * tvec.dot(pvec);
  if (su < 0 || su > scale) return std::nullopt;
  const Vec3 qvec = tvec.cross(e1);
  const double sv = sign * dir.dot(qvec);
  if (sv < 0 || su + sv > scale) return std::nullopt;
  const double st = sign * e2.dot(qvec);
  if (st < 0 || st > max_t * scale) return std::nullopt;
  const double inv = 1.0 / det;
  // sign * s undoes the scaling exactly (a negation), so u, v, t are the plain products.
  const double u = (sign * su) * inv;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const double v = (sign * sv) * inv;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = (sign * st) * inv;
  if (t < 0.0 || t > max_t) return std::nullopt;
  return t;
}

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// True if the projection of p on the plane of (a, b, c) falls inside the triangle.
bool projectsInsideTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace skelgraph::detail
