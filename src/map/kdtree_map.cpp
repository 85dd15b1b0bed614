#include "skelgraph/kdtree_map.hpp"

#include "map/point_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skelgraph {

Aabb boundingBox(const PointCloud& cloud) {
  Aabb box;
  box.min = Vec3::Constant(std::numeric_limits<double>::infinity());
  box.max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  for (const Vec3f& p : cloud.points) {
    box.min = box.min.cwiseMin(p.cast<double>());
    box.max = box.max.cwiseMax(p.cast<double>());
  }
  return box;
}

struct KdTreeMap::Index {
  PointCloud cloud;
  detail::PointBvh tree;
  explicit Index(PointCloud c) : cloud(std::move(c)), tree(cloud.points) {}
};

KdTreeMap::KdTreeMap(PointCloud cloud) : index_(std::make_unique<Index>(std::move(cloud))) {}
KdTreeMap::~KdTreeMap() = default;
KdTreeMap::KdTreeMap(KdTreeMap&&) noexcept = default;
KdTreeMap& KdTreeMap::operator=(KdTreeMap&&) noexcept = default;

const PointCloud& KdTreeMap::cloud() const {
  return index_->cloud;
}

std::size_t KdTreeMap::memoryBytes() const {
  return index_->cloud.points.capacity() * sizeof(Vec3f) + index_->tree.memoryBytes();
}

NearestObstacle KdTreeMap::nearest(const Vec3& p) const {
  NearestObstacle out;
  if (index_->tree.empty()) return out;
  const auto n = index_->tree.nearest(p);
  out.point = index_->cloud.points[n.index].cast<double>();
  out.distance = n.distance;
  return out;
}

double KdTreeMap::distanceUpTo(const Vec3& p, double cap) const {
  if (index_->tree.empty()) return cap;
  return index_->tree.nearestWithin(p, cap);
}

std::optional<RayContact> KdTreeMap::castSphere(const Vec3& origin, const Vec3& dir, double max_t,
                                                double radius, double tolerance) const {
  // Exact: the first contact with the points inflated by radius + tolerance, the same
  // threshold at which sphere tracing stops, so that backends agree on what is blocked.
  const auto c = index_->tree.firstContact(origin, dir, max_t, radius + tolerance);
  if (!c) return std::nullopt;
  return RayContact{c->t, index_->cloud.points[c->index].cast<double>()};
}

void KdTreeMap::classifyLattice(const Lattice& lattice, double radius,
                                std::vector<std::uint8_t>& free) const {
  // Splatting, one index leaf at a time: the lattice points within `radius` of the leaf's
  // box are each tested against the leaf's points (up to 16, nearby) until one is within
  // `radius`, and a lattice point already blocked is skipped. Exact, linear in the points,
  // where querying every lattice point costs a tree search each; per leaf, not per point,
  // because the points of a wall are far denser than the lattice (0.1 m against 0.25 m).
  free.assign(lattice.size(), 1);
  const auto& dims = lattice.dims;
  const double r2 = radius * radius, inv_s = 1.0 / lattice.spacing;
  index_->tree.forEachLeaf(
      [&](const float* box_lo, const float* box_hi, const Vec3f* points, std::uint32_t count) {
        std::array<std::size_t, 3> lo{}, hi{};
        for (std::size_t a = 0; a < 3; ++a) {
          const double l = std::ceil((double(box_lo[a]) - radius - lattice.origin[a]) * inv_s);
          const double h = std::floor((double(box_hi[a]) + radius - lattice.origin[a]) * inv_s);
          const double hmax = double(dims[a]) - 1;
          if (h < 0 || l > hmax) return;
          lo[a] = std::size_t(std::max(0.0, l));
          hi[a] = std::size_t(std::min(hmax, h));
        }
        for (std::size_t k = lo[2]; k <= hi[2]; ++k) {
          for (std::size_t j = lo[1]; j <= hi[1]; ++j) {
            const std::size_t row = dims[0] * (j + dims[1] * k);
            for (std::size_t i = lo[0]; i <= hi[0]; ++i) {
              if (!free[row + i]) continue;
              const Vec3 c = lattice.point(i, j, k);
              for (std::uint32_t n = 0; n < count; ++n) {
                if ((points[n].cast<double>() - c).squaredNorm() < r2) {
                  free[row + i] = 0;
                  break;
                }
              }
            }
          }
        }
      });
}

}  // namespace skelgraph
