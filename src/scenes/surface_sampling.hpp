#pragma once
// Surface point lattices shared by the scenes: every surface is sampled on a regular grid
// whose step is the requested spacing (rounded so that the edges are hit exactly).

#include "skelgraph/types.hpp"

#include <cstddef>
#include <functional>
#include <vector>

namespace skelgraph::scenes_detail {

/// Number of lattice intervals that cover `length` with steps no longer than `spacing`.
std::size_t latticeSteps(double length, double spacing);

void addPoint(PointCloud& cloud, const Vec3& p);

/// Lattice on the parallelogram origin + a*u + b*v, a and b in [0, 1], edges included.
/// Points for which `keep` returns false are left out (holes, trapezoids).
void sampleParallelogram(const Vec3& origin, const Vec3& u, const Vec3& v, double spacing,
                         PointCloud& out, const std::function<bool(const Vec3&)>& keep = {});

/// The side of a vertical cylinder (no caps): rings every `spacing` from base.z to
/// base.z + height.
void sampleCylinder(const Vec3& base, double radius, double height, double spacing,
                    PointCloud& out);

/// Near-uniform points on a sphere (Fibonacci lattice), about one per spacing^2 of area.
std::vector<Vec3> sphereLattice(const Vec3& center, double radius, double spacing);

}  // namespace skelgraph::scenes_detail
