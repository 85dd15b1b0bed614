#include "skelgraph/kdtree_map.hpp"

#include "map/point_bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

double KdTreeMap::distance(const Vec3& p) const {
  // No point to report, so no ties between equally near points to break as nearest() does:
  // the wide tree's search (4 children a node, float boxes) finds the same least distance.
  // The skeleton asks this for every vertex's clearance, where nearest() took 3 % of a build.
  return distanceUpTo(p, std::numeric_limits<double>::infinity());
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
  return RayContact{c->t, c->point.cast<double>()};
}

void KdTreeMap::castSpheres(std::span<const SphereCast> casts, double radius, double tolerance,
                            std::span<std::optional<RayContact>> out) const {
  // The index's contacts carry its float copy of the point: converted batch by batch.
  constexpr std::size_t kBatch = 128;
  std::array<std::optional<detail::PointBvh::Contact>, kBatch> contacts;
  for (std::size_t first = 0; first < casts.size(); first += kBatch) {
    const std::size_t n = std::min(kBatch, casts.size() - first);
    index_->tree.firstContacts(casts.data() + first, n, radius + tolerance, contacts.data());
    for (std::size_t i = 0; i < n; ++i) {
      const auto& c = contacts[i];
      out[first + i] =
          c ? std::optional<RayContact>(RayContact{c->t, c->point.cast<double>()}) : std::nullopt;
    }
  }
}

void KdTreeMap::classifyLattice(const Lattice& lattice, double radius,
                                std::vector<std::uint8_t>& free) const {
  // Splatting, one index leaf at a time: the lattice points within `radius` of the leaf's
  // box are each tested against the leaf's points (up to 32, nearby) until one is within
  // `radius`, and a lattice point already blocked is skipped. Exact, linear in the points,
  // where querying every lattice point costs a tree search each; per leaf, not per point,
  // because the points of a wall are far denser than the lattice (0.1 m against 0.25 m).
  free.assign(lattice.size(), 1);
  const auto& dims = lattice.dims;
  const double r2 = radius * radius, inv_s = 1.0 / lattice.spacing;
  // Four points at a time in floats where the index keeps them grouped: a lattice point
  // nearer than radius - pad to one of them is blocked, one farther than radius + pad from
  // all four is not, and only the rare ones in between take the exact test (pad: the
  // index's float margin for the lattice's coordinates).
  double extent = 0;
  for (int a = 0; a < 3; ++a) {
    extent =
        std::max({extent, std::abs(lattice.origin[a]),
                  std::abs(lattice.origin[a] + lattice.spacing * double(dims[std::size_t(a)]))});
  }
  const double pad = detail::PointBvh::floatMargin(extent);
  const auto inner2 = float(std::max(0.0, radius - pad) * std::max(0.0, radius - pad) * (1 - 1e-6));
  const auto outer2 = float((radius + pad) * (radius + pad) * (1 + 1e-6));
  index_->tree.forEachLeafGrouped([&](const float* box_lo, const float* box_hi, const Vec3f* points,
                                      std::uint32_t count,
                                      const detail::PointBvh::PointGroup* groups) {
    std::array<std::size_t, 3> lo{}, hi{};
    for (std::size_t a = 0; a < 3; ++a) {
      const double l = std::ceil((double(box_lo[a]) - radius - lattice.origin[a]) * inv_s);
      const double h = std::floor((double(box_hi[a]) + radius - lattice.origin[a]) * inv_s);
      const double hmax = double(dims[a]) - 1;
      if (h < 0 || l > hmax) return;
      lo[a] = std::size_t(std::max(0.0, l));
      hi[a] = std::size_t(std::min(hmax, h));
    }
    const auto blocked_exact = [&](const Vec3& c, std::uint32_t first, std::uint32_t end) {
      for (std::uint32_t n = first; n < end; ++n) {
        if ((points[n].cast<double>() - c).squaredNorm() < r2) return true;
      }
      return false;
    };
    std::uint32_t last_blocking = 0;
    const auto blocked = [&](const Vec3& c) {
#if defined(__SSE2__)
      if (groups) {
        const __m128 cx = _mm_set1_ps(float(c.x())), cy = _mm_set1_ps(float(c.y())),
                     cz = _mm_set1_ps(float(c.z()));
        const __m128 in2 = _mm_set1_ps(inner2), out2 = _mm_set1_ps(outer2);
        // The groups from the one that blocked the last point on: the next lattice point of
        // the row is mostly blocked by it too (a blocking test took 3.5 groups from the
        // first; whichever group blocks, the answer is the same).
        const std::uint32_t group_count = (count + 3) / 4;
        for (std::uint32_t step = 0, q = last_blocking; step < group_count;
             ++step, q = q + 1 == group_count ? 0 : q + 1) {
          const std::uint32_t k = 4 * q;
          const auto& g = groups[q];
          const __m128 dx = _mm_sub_ps(_mm_load_ps(g.x), cx), dy = _mm_sub_ps(_mm_load_ps(g.y), cy),
                       dz = _mm_sub_ps(_mm_load_ps(g.z), cz);
          const __m128 d2 =
              _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
          if (_mm_movemask_ps(_mm_cmplt_ps(d2, in2)) != 0 ||
              (_mm_movemask_ps(_mm_cmplt_ps(d2, out2)) != 0 &&
               blocked_exact(c, k, std::min(count, k + 4)))) {
            last_blocking = q;
            return true;
          }
        }
        return false;
      }
#endif
      return blocked_exact(c, 0, count);
    };
    // The corners of that range are farther than `radius` from the box, so from every point
    // in it: a lattice point whose distance to the box is at least `radius` (with a relative
    // slack far above rounding) is skipped, as the exact test would find nothing. Squared
    // gaps to the box per axis, summed.
    const auto gap2 = [&](std::size_t a, double c) {
      const double g = std::max({double(box_lo[a]) - c, 0.0, c - double(box_hi[a])});
      return g * g;
    };
    const double beyond2 = r2 * (1 + 1e-9);
    for (std::size_t k = lo[2]; k <= hi[2]; ++k) {
      const double gz = gap2(2, lattice.origin.z() + lattice.spacing * double(k));
      for (std::size_t j = lo[1]; j <= hi[1]; ++j) {
        const double gyz = gap2(1, lattice.origin.y() + lattice.spacing * double(j)) + gz;
        if (gyz >= beyond2) continue;
        const std::size_t row = dims[0] * (j + dims[1] * k);
        for (std::size_t i = lo[0]; i <= hi[0]; ++i) {
          if (!free[row + i]) continue;
          const Vec3 c = lattice.point(i, j, k);
          if (gap2(0, c.x()) + gyz < beyond2 && blocked(c)) free[row + i] = 0;
        }
      }
    }
  });
}

}  // namespace skelgraph
