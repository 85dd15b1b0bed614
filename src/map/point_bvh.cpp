#include "map/point_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skelgraph::detail {

namespace {

// Spreads the low 21 bits of v so that there are two zero bits between each.
std::uint64_t spreadBits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// LSD radix sort of (code, index) pairs, 16 bits per pass: linear time, and stable, so equal
// codes keep the input order (determinism).
void radixSort(std::vector<std::uint64_t>& codes, std::vector<std::uint32_t>& index) {
  const std::size_t n = codes.size();
  std::vector<std::uint64_t> codes_tmp(n);
  std::vector<std::uint32_t> index_tmp(n);
  std::vector<std::uint32_t> count(1 << 16);
  for (int shift = 0; shift < 64; shift += 16) {
    std::fill(count.begin(), count.end(), 0);
    for (std::uint64_t c : codes) ++count[(c >> shift) & 0xffff];
    if (count[codes.empty() ? 0 : (codes[0] >> shift) & 0xffff] == n) continue;  // one bucket
    std::uint32_t sum = 0;
    for (auto& c : count) {
      const std::uint32_t k = c;
      c = sum;
      sum += k;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t slot = count[(codes[i] >> shift) & 0xffff]++;
      codes_tmp[slot] = codes[i];
      index_tmp[slot] = index[i];
    }
    codes.swap(codes_tmp);
    index.swap(index_tmp);
  }
}

}  // namespace

PointBvh::PointBvh(const std::vector<Vec3f>& points) {
  if (points.empty()) return;
  if (points.size() >= std::numeric_limits<std::uint32_t>::max() / 2) {
    throw std::length_error("point index: more than 2^31 points");
  }
  Vec3f lo = points[0], hi = points[0];
  for (const Vec3f& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // One scale for all axes keeps Morton cells cubic, so nodes stay compact in space.
  const double extent = std::max(1e-9, double((hi - lo).maxCoeff()));
  const double scale = double((1 << 21) - 1) / extent;
  std::vector<std::uint64_t> codes(points.size());
  source_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3f& p = points[i];
    std::uint64_t q[3];
    for (int a = 0; a < 3; ++a) q[a] = std::uint64_t(double(p[a] - lo[a]) * scale);
    codes[i] = spreadBits(q[0]) | spreadBits(q[1]) << 1 | spreadBits(q[2]) << 2;
    source_[i] = std::uint32_t(i);
  }
  radixSort(codes, source_);
  points_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) points_[i] = points[source_[i]];
  nodes_.reserve(2 * (points.size() / 4 + 1));
  buildNode(codes, 0, std::uint32_t(points.size()));
}

std::size_t PointBvh::memoryBytes() const {
  return points_.capacity() * sizeof(Vec3f) + source_.capacity() * sizeof(std::uint32_t) +
         nodes_.capacity() * sizeof(Node);
}

std::uint32_t PointBvh::buildNode(const std::vector<std::uint64_t>& codes, std::uint32_t lo,
                                  std::uint32_t hi) {
  const auto id = std::uint32_t(nodes_.size());
  nodes_.emplace_back();
  if (hi - lo <= kLeafSize) {
    Node& n = nodes_[id];
    n.begin = lo;
    n.count = hi - lo;
    for (int a = 0; a < 3; ++a) {
      n.lo[a] = n.hi[a] = points_[lo][a];
      for (std::uint32_t i = lo + 1; i < hi; ++i) {
        n.lo[a] = std::min(n.lo[a], points_[i][a]);
        n.hi[a] = std::max(n.hi[a], points_[i][a]);
      }
    }
    return id;
  }
  // Split where the highest differing bit of the range flips (codes are sorted, so it flips
  // once); identical codes (coincident points) are split in the middle.
  std::uint32_t split = lo + (hi - lo) / 2;
  const std::uint64_t diff = codes[lo] ^ codes[hi - 1];
  if (diff != 0) {
    const std::uint64_t bit = std::uint64_t(1) << (63 - __builtin_clzll(diff));
    split = std::uint32_t(std::partition_point(codes.begin() + lo, codes.begin() + hi,
                                               [&](std::uint64_t c) { return (c & bit) == 0; }) -
                          codes.begin());
  }
  const std::uint32_t left = buildNode(codes, lo, split);
  const std::uint32_t right = buildNode(codes, split, hi);
  Node& n = nodes_[id];
  n.begin = right;
  n.count = 0;
  for (int a = 0; a < 3; ++a) {
    n.lo[a] = std::min(nodes_[left].lo[a], nodes_[right].lo[a]);
    n.hi[a] = std::max(nodes_[left].hi[a], nodes_[right].hi[a]);
  }
  return id;
}

double PointBvh::boxDistanceSquared(const Node& n, const Vec3& p) const {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double below = double(n.lo[a]) - p[a];
    const double above = p[a] - double(n.hi[a]);
    const double d = std::max({below, above, 0.0});
    d2 += d * d;
  }
  return d2;
}

PointBvh::Nearest PointBvh::nearest(const Vec3& p) const {
  Nearest n = nearestBelow(p, std::numeric_limits<double>::infinity());
  if (n.index == kNoPoint) n.index = source_[0];  // only if every distance is infinite or NaN
  return n;
}

double PointBvh::nearestWithin(const Vec3& p, double cap) const {
  if (nodes_.empty()) return cap;
  const Nearest n = nearestBelow(p, cap * cap);
  return n.index == kNoPoint ? cap : std::min(cap, n.distance);
}

PointBvh::Nearest PointBvh::nearestBelow(const Vec3& p, double bound2) const {
  double best2 = bound2;
  std::uint32_t best = kNoPoint;
  struct Entry {
    std::uint32_t node;
    double d2;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, boxDistanceSquared(nodes_[0], p)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 >= best2) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (std::uint32_t i = n.begin; i < n.begin + n.count; ++i) {
        const double d2 = (points_[i].cast<double>() - p).squaredNorm();
        if (d2 < best2) {
          best2 = d2;
          best = i;
        }
      }
      continue;
    }
    const std::uint32_t a = e.node + 1, b = n.begin;
    const double da = boxDistanceSquared(nodes_[a], p), db = boxDistanceSquared(nodes_[b], p);
    // The nearer child goes on top, so it is searched first and tightens best2 early.
    if (da <= db) {
      if (db < best2) stack[top++] = {b, db};
      if (da < best2) stack[top++] = {a, da};
    } else {
      if (da < best2) stack[top++] = {a, da};
      if (db < best2) stack[top++] = {b, db};
    }
  }
  return {std::sqrt(best2), best == kNoPoint ? kNoPoint : source_[best]};
}

namespace {

// 1 / d per axis for the slab test; an axis the ray does not move along gets a huge finite
// factor instead of infinity, so (l - o) * inv is never 0 * inf = NaN: the slab then spans
// all t when l <= o <= h and none otherwise, as it should.
Vec3 slabFactors(const Vec3& dir) {
  Vec3 inv;
  for (int a = 0; a < 3; ++a) inv[a] = dir[a] == 0 ? 1e300 : 1.0 / dir[a];
  return inv;
}

// Entry parameter of the ray into the box [lo - r, hi + r], clipped to [0, max_t]; +inf if
// it misses. Branch-free per axis (the hottest loop of a ray cast).
double rayBoxEntry(const float* lo, const float* hi, double r, const Vec3& o, const Vec3& inv,
                   double max_t) {
  double t0 = 0, t1 = max_t;
  for (int a = 0; a < 3; ++a) {
    const double ta = (double(lo[a]) - r - o[a]) * inv[a];
    const double tb = (double(hi[a]) + r - o[a]) * inv[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

}  // namespace

std::optional<PointBvh::Contact> PointBvh::firstContact(const Vec3& origin, const Vec3& dir,
                                                        double max_t, double radius) const {
  if (nodes_.empty() || !(max_t >= 0)) return std::nullopt;
  const Vec3 inv = slabFactors(dir);
  const double r2 = radius * radius;
  double best_t = std::numeric_limits<double>::infinity();
  std::uint32_t best = 0;
  struct Entry {
    std::uint32_t node;
    double t;
  };
  Entry stack[128];
  int top = 0;
  const double root_t = rayBoxEntry(nodes_[0].lo, nodes_[0].hi, radius, origin, inv, max_t);
  if (root_t <= max_t) stack[top++] = {0, root_t};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.t > best_t) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (std::uint32_t i = n.begin; i < n.begin + n.count; ++i) {
        // |o + t d - q|^2 = r^2 with w = q - o: t^2 - 2 t (w.d) + |w|^2 - r^2 = 0.
        const Vec3 w = points_[i].cast<double>() - origin;
        const double c = w.squaredNorm() - r2;
        double t;
        if (c <= 0) {
          t = 0;  // the origin is already within the radius
        } else {
          const double b = w.dot(dir);
          const double disc = b * b - c;
          if (b <= 0 || disc < 0) continue;  // moving away, or passing wide
          t = b - std::sqrt(disc);
        }
        if (t <= max_t && t < best_t) {
          best_t = t;
          best = i;
        }
      }
      continue;
    }
    const std::uint32_t a = e.node + 1, b = n.begin;
    const double ta = rayBoxEntry(nodes_[a].lo, nodes_[a].hi, radius, origin, inv, max_t);
    const double tb = rayBoxEntry(nodes_[b].lo, nodes_[b].hi, radius, origin, inv, max_t);
    // The child the ray enters first goes on top. A miss is +inf, beyond any limit.
    const double limit = std::min(best_t, max_t);
    if (ta <= tb) {
      if (tb <= limit) stack[top++] = {b, tb};
      if (ta <= limit) stack[top++] = {a, ta};
    } else {
      if (ta <= limit) stack[top++] = {a, ta};
      if (tb <= limit) stack[top++] = {b, tb};
    }
  }
  if (!std::isfinite(best_t)) return std::nullopt;
  return Contact{best_t, source_[best]};
}

}  // namespace skelgraph::detail
