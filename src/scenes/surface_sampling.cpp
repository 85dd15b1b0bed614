#include "scenes/surface_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace skelgraph::scenes_detail {

std::size_t latticeSteps(double length, double spacing) {
  // The small slack keeps 3.0 / 0.1 at 30 steps despite rounding in the division.
  return std::max<std::size_t>(1, std::size_t(std::ceil(length / spacing - 1e-9)));
}

void addPoint(PointCloud& cloud, const Vec3& p) {
  cloud.points.push_back(p.cast<float>());
}

void sampleParallelogram(const Vec3& origin, const Vec3& u, const Vec3& v, double spacing,
                         PointCloud& out, const std::function<bool(const Vec3&)>& keep) {
  const std::size_t nu = latticeSteps(u.norm(), spacing);
  const std::size_t nv = latticeSteps(v.norm(), spacing);
  for (std::size_t i = 0; i <= nu; ++i) {
    for (std::size_t j = 0; j <= nv; ++j) {
      const Vec3 p = origin + u * (double(i) / double(nu)) + v * (double(j) / double(nv));
      if (!keep || keep(p)) addPoint(out, p);
    }
  }
}

void sampleCylinder(const Vec3& base, double radius, double height, double spacing,
                    PointCloud& out) {
  const std::size_t rings = latticeSteps(height, spacing);
  const std::size_t around = latticeSteps(2 * std::numbers::pi * radius, spacing);
  for (std::size_t i = 0; i <= rings; ++i) {
    const double z = base.z() + height * double(i) / double(rings);
    for (std::size_t k = 0; k < around; ++k) {
      const double a = 2 * std::numbers::pi * double(k) / double(around);
      addPoint(out, Vec3(base.x() + radius * std::cos(a), base.y() + radius * std::sin(a), z));
    }
  }
}

std::vector<Vec3> sphereLattice(const Vec3& center, double radius, double spacing) {
  const double area = 4 * std::numbers::pi * radius * radius;
  const auto n = std::max<std::size_t>(8, std::size_t(std::ceil(area / (spacing * spacing))));
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));  // golden angle
  std::vector<Vec3> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1 - 2 * (double(i) + 0.5) / double(n);
    const double r = std::sqrt(1 - z * z);
    const double a = golden * double(i);
    out.push_back(center + radius * Vec3(r * std::cos(a), r * std::sin(a), z));
  }
  return out;
}

}  // namespace skelgraph::scenes_detail
