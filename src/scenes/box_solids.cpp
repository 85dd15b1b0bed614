#include "scenes/box_solids.hpp"

#include "scenes/surface_sampling.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace skelgraph::scenes_detail {

namespace {

// A face point p belongs to the union's surface unless p pushed a little outwards (along
// the face normal) is strictly inside another box. Strictly: points on a shared edge survive.
constexpr double kProbe = 1e-4;

// Boxes bucketed on a horizontal grid so that each point is tested against its neighbours
// only (scenes hold hundreds of walls and a million points).
class BoxIndex {
 public:
  explicit BoxIndex(const std::vector<SolidBox>& boxes) : boxes_(boxes) {
    lo_ = Vec3::Constant(1e300);
    Vec3 hi = Vec3::Constant(-1e300);
    for (const SolidBox& b : boxes) {
      lo_ = lo_.cwiseMin(b.min);
      hi = hi.cwiseMax(b.max);
    }
    cell_ = std::max({1.0, (hi.x() - lo_.x()) / 64, (hi.y() - lo_.y()) / 64});
    nx_ = cellOf(hi.x(), lo_.x()) + 1;
    ny_ = cellOf(hi.y(), lo_.y()) + 1;
    cells_.resize(nx_ * ny_);
    for (std::size_t i = 0; i < boxes.size(); ++i)
      for (std::size_t cx = cellOf(boxes[i].min.x(), lo_.x());
           cx <= cellOf(boxes[i].max.x(), lo_.x()); ++cx)
        for (std::size_t cy = cellOf(boxes[i].min.y(), lo_.y());
             cy <= cellOf(boxes[i].max.y(), lo_.y()); ++cy)
          cells_[cx * ny_ + cy].push_back(i);
  }

  bool strictlyInsideAny(const Vec3& q) const {
    const std::size_t cx = std::min(cellOf(q.x(), lo_.x()), nx_ - 1);
    const std::size_t cy = std::min(cellOf(q.y(), lo_.y()), ny_ - 1);
    const double tol = kProbe / 2;
    for (const std::size_t i : cells_[cx * ny_ + cy]) {
      const SolidBox& b = boxes_[i];
      if ((q.array() > b.min.array() + tol).all() && (q.array() < b.max.array() - tol).all())
        return true;
    }
    return false;
  }

 private:
  std::size_t cellOf(double v, double lo) const {
    return v <= lo ? 0 : std::size_t((v - lo) / cell_);
  }

  const std::vector<SolidBox>& boxes_;
  Vec3 lo_;
  double cell_ = 1;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::size_t>> cells_;
};

void sampleFace(const SolidBox& box, int axis, bool at_max, double spacing, const BoxIndex& index,
                PointCloud& out) {
  const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
  Vec3 origin = box.min, u = Vec3::Zero(), v = Vec3::Zero(), normal = Vec3::Zero();
  if (at_max) origin[axis] = box.max[axis];
  u[u_axis] = box.max[u_axis] - box.min[u_axis];
  v[v_axis] = box.max[v_axis] - box.min[v_axis];
  normal[axis] = at_max ? 1 : -1;
  sampleParallelogram(origin, u, v, spacing, out,
                      [&](const Vec3& p) { return !index.strictlyInsideAny(p + kProbe * normal); });
}

}  // namespace

void sampleBoxUnion(const std::vector<SolidBox>& boxes, double spacing, PointCloud& out) {
  if (boxes.empty()) return;
  const BoxIndex index(boxes);
  for (const SolidBox& box : boxes)
    for (int axis = 0; axis < 3; ++axis)
      for (const bool at_max : {false, true})
        if (box.faces & (1u << (2 * axis + (at_max ? 1 : 0))))
          sampleFace(box, axis, at_max, spacing, index, out);
}

SolidBox wallBox(const Vec3& a, const Vec3& b, double thickness, double z0, double z1,
                 bool extend_ends) {
  const double h = thickness / 2;
  const bool along_x = std::abs(b.x() - a.x()) >= std::abs(b.y() - a.y());
  const double hx = along_x && !extend_ends ? 0 : h;
  const double hy = !along_x && !extend_ends ? 0 : h;
  SolidBox box;
  box.min = Vec3(std::min(a.x(), b.x()) - hx, std::min(a.y(), b.y()) - hy, z0);
  box.max = Vec3(std::max(a.x(), b.x()) + hx, std::max(a.y(), b.y()) + hy, z1);
  box.faces = kSideFaces;
  return box;
}

}  // namespace skelgraph::scenes_detail
