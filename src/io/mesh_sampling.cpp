#include "io/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skelgraph::io_detail {

std::size_t triangleSteps(const Vec3& a, const Vec3& b, const Vec3& c, double spacing) {
  const double longest = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()});
  // The slack keeps 1.0 / 0.1 at 10 steps despite rounding in the division.
  return std::max<std::size_t>(1, std::size_t(std::ceil(longest / spacing - 1e-9)));
}

void sampleTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double spacing,
                    std::vector<Vec3f>& out) {
  const std::size_t n = triangleSteps(a, b, c, spacing);
  const Vec3 u = (b - a) / double(n), v = (c - a) / double(n);
  for (std::size_t i = 0; i <= n; ++i)
    for (std::size_t j = 0; i + j <= n; ++j)
      out.push_back((a + double(i) * u + double(j) * v).cast<float>());
}

PointCloud sampleMeshSurface(const TriangleMesh& mesh, double spacing,
                             std::size_t memory_limit_bytes, LoadReport& report) {
  if (!(spacing > 0)) throw std::invalid_argument("mesh sampling spacing must be positive");
  if (mesh.triangles.empty()) throw std::runtime_error("the mesh has no triangles");
  const auto corner = [&](std::uint32_t index) -> Vec3 {
    if (index >= mesh.vertices.size())
      throw std::runtime_error("face refers to vertex " + std::to_string(index) +
                               " but there are " + std::to_string(mesh.vertices.size()) +
                               " vertices");
    return mesh.vertices[index].cast<double>();
  };
  // Count first, so that a huge mesh at a fine resolution fails before it allocates.
  std::size_t samples = 0;
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = corner(t[0]), b = corner(t[1]), c = corner(t[2]);
    const std::size_t n = triangleSteps(a, b, c, spacing);
    samples += (n + 1) * (n + 2) / 2;
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  checkMemoryLimit("sampling the mesh surface at " + std::to_string(spacing) + " m",
                   samples * sizeof(Vec3f), memory_limit_bytes);
  PointCloud cloud;
  cloud.points.reserve(samples);
  for (const auto& t : mesh.triangles)
    sampleTriangle(corner(t[0]), corner(t[1]), corner(t[2]), spacing, cloud.points);
  report.triangles = mesh.triangles.size();
  report.surface_area = area;
  return cloud;
}

}  // namespace skelgraph::io_detail
