#pragma once
// Convex hull of unit directions. The paper (Sec. IV-D) builds each node's polyhedron from the
// hull of its black vertices projected on the unit sphere; the same call gives the fixed
// direction mesh. That is ~300 hulls of 50-100 points per build, where Qhull's per-call set-up
// costs far more than the hull itself, so points on the unit sphere go through our own
// incremental hull (incremental_hull.cpp), whose output is validated; Qhull (libqhull_r) is the
// fallback for anything else and for any hull that fails validation.

#include "skelgraph/types.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace skelgraph::detail {

using HullTriangles = std::vector<std::array<std::uint32_t, 3>>;

/// What the validation of both fast hull codes (incremental_hull.cpp, subset_hull.cpp) lets
/// points stick out of face planes: the dents of nearly co-circular points (~1e-12), with a
/// wide margin.
inline constexpr double kHullTolerance = 1e-9;

/// Rotates each triangle to start at its smallest index (keeping its orientation) and sorts
/// them: sphereHull's canonical order, so every hull code gives the same list for the same
/// triangle set.
void canonicalOrder(HullTriangles& triangles);

/// Triangles of the convex hull of `points` (indices into points), oriented so that
/// (b - a) x (c - a) points away from the hull's interior, in a canonical order (each triangle
/// rotated to start at its smallest index, triangles sorted), so the result does not depend on
/// which of the two hull codes made it. Coplanar hull faces (co-circular points) are split into
/// triangles in an unspecified but deterministic way. Throws std::runtime_error if there are
/// fewer than 4 points or Qhull fails (all coplanar, ...).
HullTriangles sphereHull(const std::vector<Vec3>& points);

/// The fast path alone: the hull of points within 1e-6 of the unit sphere, built incrementally
/// and validated with isClosedConvexHull; std::nullopt where it does not apply (other input,
/// nearly coplanar start, too many points) or its result failed validation.
std::optional<HullTriangles> incrementalSphereHull(const std::vector<Vec3>& points);

/// The fallback alone: Qhull's triangulated hull (same orientation, Qhull's order). Throws
/// std::runtime_error as sphereHull does.
HullTriangles qhullHull(const std::vector<Vec3>& points);

/// Whether `triangles` is the boundary of a convex polytope holding every point: each directed
/// edge appears once and its reverse once (a closed oriented surface), F = 2V - 4 for the V
/// points used (a sphere), no triangle is degenerate, and every point lies at most `tolerance`
/// above every triangle's plane (so each triangle faces outward and the surface is convex).
bool isClosedConvexHull(const std::vector<Vec3>& points, const HullTriangles& triangles,
                        double tolerance);

}  // namespace skelgraph::detail
