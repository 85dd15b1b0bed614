#include "skeleton/directions.hpp"

#include "skeleton/sphere_hull.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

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
  // Each directed edge's triangle, then each triangle's neighbour across the reverse edge.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edge_owner;
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
    for (std::uint32_t e = 0; e < 3; ++e)
      edge_owner[{mesh.triangles[f][e], mesh.triangles[f][(e + 1) % 3]}] = f;
  mesh.across.resize(mesh.triangles.size());
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
    for (std::uint32_t e = 0; e < 3; ++e) {
      const auto it = edge_owner.find({mesh.triangles[f][(e + 1) % 3], mesh.triangles[f][e]});
      if (it == edge_owner.end()) throw std::runtime_error("direction mesh is not closed");
      mesh.across[f][e] = it->second;
    }
  return mesh;
}

}  // namespace skelgraph::detail
