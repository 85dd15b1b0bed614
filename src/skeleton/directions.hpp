#pragma once
// Ray directions (docs/algorithm.md "Inputs and set-up"): a Fibonacci lattice on the unit
// sphere and the fixed triangle mesh over it given by their convex hull (which rays are
// neighbours).

#include "skelgraph/types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace skelgraph::detail {

/// `count` unit vectors on a Fibonacci (golden-angle) lattice; deterministic.
std::vector<Vec3> fibonacciDirections(int count);

struct DirectionMesh {
  std::vector<Vec3> directions;
  std::vector<std::array<std::uint32_t, 3>>
      triangles;  ///< outward (counter-clockwise seen from outside)
  std::vector<std::vector<std::uint32_t>>
      neighbours;  ///< mesh neighbours of each direction, ascending
  /// Per triangle, the triangle across edge v[i] -> v[i + 1] (the mesh is closed).
  std::vector<std::array<std::uint32_t, 3>> across;
};

/// Directions plus their hull mesh. Throws std::runtime_error if the hull fails.
DirectionMesh makeDirectionMesh(int count);

}  // namespace skelgraph::detail
