#include "skeleton/directions.hpp"

#include "skeleton/polyhedron_store.hpp"
#include "skeleton/sphere_hull.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace skelgraph::detail {

std::vector<Vec3> fibonacciDirections(int count) {
  std::vector<Vec3> dirs;
  dirs.reserve(std::size_t(count));
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    // z spaced evenly in (-1, 1) by half-steps, so no direction sits exactly on a pole.
    const double z = 1.0 - (2.0 * i + 1.0) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * i;
    dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return dirs;
}

DirectionMesh makeDirectionMesh(int count) {
  DirectionMesh mesh;
  mesh.directions = fibonacciDirections(count);
  mesh.triangles = sphereHull(mesh.directions);
  mesh.neighbours.assign(mesh.directions.size(), {});
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      mesh.neighbours[t[e]].push_back(t[(e + 1) % 3]);
      mesh.neighbours[t[(e + 1) % 3]].push_back(t[e]);
    }
  }
  for (auto& n : mesh.neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  mesh.across = facetsAcrossEdges(mesh.triangles);
  for (const auto& across : mesh.across)
    for (const std::uint32_t f : across)
      if (f == Polyhedron::kNoFacet) throw std::runtime_error("direction mesh is not closed");
  return mesh;
}

}  // namespace skelgraph::detail
