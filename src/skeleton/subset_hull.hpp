#pragma once
// The hull of a node's kept directions, from the direction mesh's own hull: a node keeps a
// subset of the mesh's directions (its black rays, less those on the floor and ceiling
// planes), and the hull of a subset of points on a sphere is the hull of all of them with the
// others deleted one by one. Deleting a point opens a hole bounded by its neighbours, which
// is closed by cutting ears whose plane has no other neighbour above it (on the sphere: whose
// circumcircle holds none), as a Delaunay triangulation deletes a vertex. That takes a few
// plane tests per deleted point, where building the hull anew inserted every kept point
// (maze60: 68 of 100 directions kept on average, the hull 4.8 % of the build's samples).
//
// The result is validated like the incremental hull's and is the same hull: the hull of
// points in general position has one triangulation, and the canonical order makes the lists
// alike. Where four points are co-circular the two codes may split the quad differently, so
// subsetHull gives up (nullopt) on any ear test too close to call, and the caller builds the
// hull anew.

#include "skeleton/directions.hpp"
#include "skeleton/sphere_hull.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace skelgraph::detail {

/// sphereHull(points) for points[i] == mesh.directions[kept[i]] (kept ascending, at least
/// 4; triangles index into `points`); nullopt where the deletion cannot decide an ear safely
/// or its result fails the validation.
std::optional<HullTriangles> subsetHull(const DirectionMesh& mesh,
                                        const std::vector<std::uint32_t>& kept,
                                        const std::vector<Vec3>& points);

}  // namespace skelgraph::detail
