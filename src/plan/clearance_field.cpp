#include "plan/clearance_field.hpp"

#include "core/format.hpp"
#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skelgraph::plan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
// How far ahead (in cells) a segment check looks for witnesses before it queries the map.
constexpr double kWitnessLookahead = 8.0;
// How far (in cells) a segment check steps over a stretch it can neither certify nor block.
constexpr double kUndecidedJump = 0.25;

// Squared distance from q to the segment a + t u, t in [0, length] (u a unit vector).
double squaredDistanceToSegment(const Vec3& q, const Vec3& a, const Vec3& u, double length) {
  const Vec3 aq = q - a;
  const double t = std::clamp(aq.dot(u), 0.0, length);
  return (aq - t * u).squaredNorm();
}

}  // namespace

ClearanceField::ClearanceField(const DistanceMap& map, const Aabb& box, double resolution,
                               bool concave_bound, std::size_t max_nodes,
                               std::size_t memory_limit_bytes)
    : map_(&map), min_(box.min), h_(resolution), concave_(concave_bound) {
  if (!box.min.allFinite() || !box.max.allFinite() || !box.isValid()) {
    throw std::invalid_argument("clearance field: bounds " + core::formatPoint(box.min) + " - " +
                                core::formatPoint(box.max) + " are not a valid box");
  }
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("clearance field: resolution must be > 0, got " +
                                std::to_string(resolution));
  }
  std::array<double, 3> cells{};
  double count = 1;
  for (int a = 0; a < 3; ++a) {
    cells[std::size_t(a)] = std::max(1.0, std::ceil(box.extent()[a] / resolution - 1e-9));
    count *= cells[std::size_t(a)] + 1;
  }
  if (!(count <= double(max_nodes))) {
    throw std::invalid_argument("clearance field: " + std::to_string(count) +
                                " nodes exceed the limit of " + std::to_string(max_nodes));
  }
  const double bytes = count * double(kBytesPerNode);
  checkMemoryLimit("clearance field of " + std::to_string(std::size_t(std::min(count, 1e18))) +
                       " nodes at " + core::formatMetres(resolution),
                   bytes < 9.2e18 ? std::size_t(bytes) : std::size_t(9.2e18), memory_limit_bytes);
  nx_ = std::size_t(cells[0]) + 1;
  ny_ = std::size_t(cells[1]) + 1;
  nz_ = std::size_t(cells[2]) + 1;
  max_ = min_ + resolution * Vec3(cells[0], cells[1], cells[2]);
  // The k-d tree map searches with float coordinates, and the nodes store floats: both are
  // off by far less than this (about 1e-7 of the coordinates and distances involved).
  const double scale = std::max(min_.cwiseAbs().maxCoeff(), max_.cwiseAbs().maxCoeff());
  eps_ = 1e-4 + 1e-6 * (scale + (max_ - min_).norm());
  for (std::size_t c = 0; c < 8; ++c) {
    corner_[c] = (c & 1) + nx_ * (((c >> 1) & 1) + ny_ * ((c >> 2) & 1));
  }
  distance_.assign(nx_ * ny_ * nz_, kNaNf);
  witness_.assign(distance_.size(), {kNaNf, kNaNf, kNaNf});
}

Vec3 ClearanceField::position(std::size_t index) const {
  const std::size_t i = index % nx_;
  const std::size_t j = (index / nx_) % ny_;
  const std::size_t k = index / (nx_ * ny_);
  return min_ + h_ * Vec3(double(i), double(j), double(k));
}

void ClearanceField::compute(std::size_t index) {
  const Vec3 p = position(index);
  const NearestObstacle o = map_->nearest(p);
  // NaN marks "not computed", so a NaN from the map is stored as "no bound at all".
  distance_[index] =
      o.distance == o.distance ? float(o.distance) : -std::numeric_limits<float>::infinity();
  // A witness is only trusted where it is as far as the distance says: an obstacle point,
  // which bounds the distance from above everywhere.
  if (std::isfinite(o.distance) && o.point.allFinite() &&
      std::abs((o.point - p).norm() - o.distance) <= 1e-6 * (1 + o.distance)) {
    witness_[index] = {float(o.point.x()), float(o.point.y()), float(o.point.z())};
  }
  ++filled_;
}

void ClearanceField::fillAll() {
  for (std::size_t i = 0; i < distance_.size(); ++i) {
    if (distance_[i] != distance_[i]) compute(i);
  }
}

std::size_t ClearanceField::cellOf(const Vec3& p, double& u, double& v, double& w) const {
  const Vec3 f = (p - min_) / h_;
  const auto axis = [](double x, std::size_t nodes, double& frac) {
    const double cell = std::clamp(std::floor(x), 0.0, double(nodes - 2));
    frac = std::clamp(x - cell, 0.0, 1.0);
    return std::size_t(cell);
  };
  const std::size_t i = axis(f.x(), nx_, u);
  const std::size_t j = axis(f.y(), ny_, v);
  const std::size_t k = axis(f.z(), nz_, w);
  return i + nx_ * (j + ny_ * k);
}

double ClearanceField::lowerBound(const Vec3& p) {
  if (!contains(p)) return -kInf;
  double u = 0;
  double v = 0;
  double w = 0;
  const std::size_t base = cellOf(p, u, v, w);
  std::array<double, 8> d{};
  bool finite = true;
  for (std::size_t c = 0; c < 8; ++c) {
    d[c] = double(distance(base + corner_[c]));
    finite = finite && std::isfinite(d[c]);
  }
  // 1-Lipschitz: d(p) >= d_i - |p - c_i| for each node; a -infinity (unknown) node adds
  // nothing, an infinite one means an empty map. The best near a node, and near obstacles,
  // where some nodes lie on them.
  double best = -kInf;
  for (std::size_t c = 0; c < 8; ++c) {
    const Vec3 offset(u - double(c & 1), v - double((c >> 1) & 1), w - double((c >> 2) & 1));
    const double bound = d[c] - h_ * offset.norm();
    if (bound > best) best = bound;
  }
  if (concave_ && finite) {
    // The best elsewhere, by far where all the nodes keep their distance.
    const double u0 = 1 - u;
    const double v0 = 1 - v;
    const double w0 = 1 - w;
    const double interpolated =
        w0 *
            (v0 * (u0 * d[0] * d[0] + u * d[1] * d[1]) + v * (u0 * d[2] * d[2] + u * d[3] * d[3])) +
        w * (v0 * (u0 * d[4] * d[4] + u * d[5] * d[5]) + v * (u0 * d[6] * d[6] + u * d[7] * d[7]));
    const double squared = interpolated - h_ * h_ * (u * u0 + v * v0 + w * w0);
    if (squared > best * best) best = std::sqrt(squared);
  }
  return best - eps_;
}

void ClearanceField::witnesses(std::size_t cell, Witnesses& out) {
  out.count = 0;
  for (std::size_t c = 0; c < 8; ++c) {
    const std::size_t index = cell + corner_[c];
    distance(index);  // computes the node (and its witness) if needed
    const std::array<float, 3>& q = witness_[index];
    if (q[0] == q[0]) out.points[out.count++] = Vec3(double(q[0]), double(q[1]), double(q[2]));
  }
}

SegmentChecker::SegmentChecker(const DistanceMap& map, ClearanceField* field, double tolerance)
    : map_(&map), field_(field), tolerance_(tolerance) {}

bool SegmentChecker::pointClear(const Vec3& p, double margin) {
  if (field_ != nullptr && field_->contains(p)) {
    if (field_->lowerBound(p) >= margin) return true;
    const double reject = margin - field_->slack();
    if (reject > 0) {
      field_->witnesses(field_->cellIndex(p), witnesses_);
      for (std::size_t i = 0; i < witnesses_.count; ++i) {
        if ((witnesses_.points[i] - p).squaredNorm() < reject * reject) return false;
      }
    }
  }
  ++stats_.map_queries;
  return map_->distance(p) >= margin;
}

bool SegmentChecker::segmentClear(const Vec3& a, const Vec3& b, double margin) {
  ++stats_.segments;
  const Vec3 d = b - a;
  const double length = d.norm();
  if (!std::isfinite(length)) return false;
  if (field_ == nullptr || !field_->contains(a) || !field_->contains(b)) {
    ++stats_.fallbacks;
    return skelgraph::segmentClear(*map_, a, b, margin, tolerance_);
  }
  const double eps = field_->slack();
  // Certified stretches keep this much clearance, so each of segmentClear's samples in them
  // has its tolerance over the margin whatever the map's rounding.
  const double certified = margin + tolerance_ + eps;
  // A point of the segment nearer than this to an obstacle point (so to an obstacle) makes
  // segmentClear reject, which only accepts segments that keep the margin everywhere.
  const double reject = margin - eps;
  const double reject2 = reject > 0 ? reject * reject : -1.0;
  const Vec3 u = length > 0 ? Vec3(d / length) : Vec3::Zero();
  // Below this slack, one map query gains more than many small steps on the bound.
  const double min_field_step = 0.02 * field_->resolution();
  // Steps on map queries stop at segmentClear's own smallest one.
  const double min_map_step = std::max(tolerance_, 1e-6);
  // segmentClear's own parametrisation, so that its samples can be replayed exactly.
  const auto at = [&](double t) { return length > 0 ? Vec3(a + d * (t / length)) : a; };
  const auto blocks = [&](const Vec3& q) {
    return squaredDistanceToSegment(q, a, u, length) < reject2;
  };
  const auto trusted = [](const NearestObstacle& o, const Vec3& p) {
    return std::isfinite(o.distance) && o.point.allFinite() &&
           std::abs((o.point - p).norm() - o.distance) <= 1e-6 * (1 + o.distance);
  };

  double t = 0;
  // Where the field cannot vouch for the first point, replay segmentClear's samples (same
  // points, same test) until it can: the verdict up to there is then exactly its verdict.
  // This is the common way to be near the margin: a start or goal close to it.
  if (field_->lowerBound(a) - certified < min_field_step) {
    for (;;) {
      const Vec3 p = at(t);
      if (t > 0 && field_->lowerBound(p) - certified >= min_field_step) break;
      ++stats_.map_queries;
      const double slack = map_->distance(p) - margin;
      if (!(slack >= tolerance_)) return false;
      if (t >= length) return true;
      t = std::min(length, t + slack);
    }
  }

  std::size_t tested_cell = std::numeric_limits<std::size_t>::max();
  double witnesses_until = -1;  // the stretch whose cells' witnesses have been tested
  // Set once a stretch could be neither certified nor proven blocked: the walk then only
  // looks for proof of a block further on, and without one segmentClear decides.
  bool undecided = false;
  const auto finish = [&] {
    if (!undecided) return true;
    ++stats_.fallbacks;
    return skelgraph::segmentClear(*map_, a, b, margin, tolerance_);
  };
  for (;;) {
    const Vec3 p = at(t);
    double slack = field_->lowerBound(p) - certified;
    if (slack >= 0 && t + slack >= length) return finish();
    if (slack >= min_field_step) {
      t += slack;
      continue;
    }
    // Close to an obstacle: before a map query, the witnesses of the cells around p and a
    // little ahead, where a blocked segment meets the obstacle.
    if (reject2 > 0 && t >= witnesses_until) {
      const double step = 0.5 * field_->resolution();
      const double end = std::min(length, t + kWitnessLookahead * field_->resolution());
      for (double s = t;; s += step) {
        const double x = std::min(s, end);
        const std::size_t cell = field_->cellIndex(at(x));
        if (cell != tested_cell) {
          field_->witnesses(cell, witnesses_);
          for (std::size_t i = 0; i < witnesses_.count; ++i) {
            if (blocks(witnesses_.points[i])) return false;
          }
          tested_cell = cell;
        }
        if (x >= end) break;
      }
      witnesses_until = end;
    }
    ++stats_.map_queries;
    const NearestObstacle o = map_->nearest(p);
    if (o.distance < reject) return false;
    if (reject2 > 0 && trusted(o, p) && blocks(o.point)) return false;
    slack = o.distance - certified;
    if (slack >= 0 && t + slack >= length) return finish();
    if (slack >= min_map_step) {
      t += slack;
      continue;
    }
    // Within about two tolerances of margin + tolerance, where segmentClear's verdict hangs
    // on where exactly its samples fall. Step over it (a graze is a few centimetres long)
    // and look on for an obstacle that blocks the segment anyway.
    undecided = true;
    t += std::max(slack, 0.0) + kUndecidedJump * field_->resolution();
    if (t >= length) return finish();
  }
}

}  // namespace skelgraph::plan
