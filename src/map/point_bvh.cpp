#include "map/point_bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// LSD radix sort of (code, index) pairs (63-bit codes): linear time, and stable, so equal
// codes keep the input order (determinism). A pass costs its buckets plus its points: 16 bits
// a pass (4 passes) for many points; 11 (6 passes) below 2^17 points, where clearing and
// summing 65536 counters four times cost more than the points (an online update's levels of
// a few thousand). The order is the same for any width.
void radixSort(std::vector<std::uint64_t>& codes, std::vector<std::uint32_t>& index) {
  const std::size_t n = codes.size();
  const int bits = n < (std::size_t(1) << 17) ? 11 : 16;
  const std::uint64_t mask = (std::uint64_t(1) << bits) - 1;
  std::vector<std::uint64_t> codes_tmp(n);
  std::vector<std::uint32_t> index_tmp(n);
  std::vector<std::uint32_t> count(std::size_t(1) << bits);
  for (int shift = 0; shift < 63; shift += bits) {
    std::fill(count.begin(), count.end(), 0);
    for (std::uint64_t c : codes) ++count[(c >> shift) & mask];
    if (count[codes.empty() ? 0 : (codes[0] >> shift) & mask] == n) continue;  // one bucket
    std::uint32_t sum = 0;
    for (auto& c : count) {
      const std::uint32_t k = c;
      c = sum;
      sum += k;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t slot = count[(codes[i] >> shift) & mask]++;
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
  coordinate_bound_ = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  if (nodes_[0].count == 0) {
    std::vector<std::uint32_t> leaf_group(nodes_.size(), 0);
    std::size_t groups = 0;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (nodes_[i].count == 0) continue;
      leaf_group[i] = std::uint32_t(groups);
      groups += (nodes_[i].count + 3) / 4;
    }
    groups_.assign(groups, PointGroup{});
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& leaf = nodes_[i];
      if (leaf.count == 0) continue;
      for (std::uint32_t k = 0; k < (leaf.count + 3) / 4 * 4; ++k) {
        PointGroup& g = groups_[leaf_group[i] + k / 4];
        const bool real = k < leaf.count;
        g.x[k % 4] = real ? points_[leaf.begin + k].x() : 1e30f;
        g.y[k % 4] = real ? points_[leaf.begin + k].y() : 1e30f;
        g.z[k % 4] = real ? points_[leaf.begin + k].z() : 1e30f;
      }
    }
    wide_.reserve(nodes_.size() / 3 + 1);
    buildWide(0, leaf_group);
  }
}

std::uint32_t PointBvh::buildWide(std::uint32_t id, const std::vector<std::uint32_t>& leaf_group) {
  const auto index = std::uint32_t(wide_.size());
  wide_.emplace_back();
  // The children two levels down, in the binary tree's order; a leaf child stays a child.
  std::array<std::uint32_t, 4> kids{};
  int n = 0;
  for (const std::uint32_t c : {id + 1, nodes_[id].begin}) {
    if (nodes_[c].count > 0) {
      kids[std::size_t(n++)] = c;
    } else {
      kids[std::size_t(n++)] = c + 1;
      kids[std::size_t(n++)] = nodes_[c].begin;
    }
  }
  WideNode node{};
  for (int i = 0; i < 4; ++i) {
    const auto lane = std::size_t(i);
    if (i >= n) {
      // A box far beyond any map (no ray meets it), never followed.
      for (int a = 0; a < 3; ++a) node.lo[a][lane] = node.hi[a][lane] = 1e30f;
      continue;
    }
    const Node& kid = nodes_[kids[lane]];
    for (int a = 0; a < 3; ++a) {
      node.lo[a][lane] = kid.lo[a];
      node.hi[a][lane] = kid.hi[a];
    }
    node.count[lane] = kid.count;
    node.index[lane] = kid.count > 0 ? leaf_group[kids[lane]] : buildWide(kids[lane], leaf_group);
  }
  wide_[index] = node;  // after the recursion, which may move wide_
  return index;
}

std::size_t PointBvh::memoryBytes() const {
  return points_.capacity() * sizeof(Vec3f) + source_.capacity() * sizeof(std::uint32_t) +
         nodes_.capacity() * sizeof(Node) + wide_.capacity() * sizeof(WideNode) +
         groups_.capacity() * sizeof(PointGroup);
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

namespace {

// Squared distances from p to the four boxes of a wide node, in floats, four at once, each
// no larger than the exact one: every gap is shrunk by `pad` (more than float rounding can
// add) and the sum scaled down a little (its own rounding). Writes them; returns the lanes
// below `bound2`.
int wideDistances(const float (&lo)[3][4], const float (&hi)[3][4], const float (&p)[3], float pad,
                  float bound2, float (&d2_out)[4]) {
#if defined(__SSE2__)
  const __m128 zero = _mm_setzero_ps(), shrink = _mm_set1_ps(pad);
  __m128 d2 = zero;
  for (int a = 0; a < 3; ++a) {
    const __m128 q = _mm_set1_ps(p[a]);
    __m128 g = _mm_max_ps(_mm_sub_ps(_mm_load_ps(lo[a]), q), _mm_sub_ps(q, _mm_load_ps(hi[a])));
    g = _mm_max_ps(_mm_sub_ps(g, shrink), zero);
    d2 = _mm_add_ps(d2, _mm_mul_ps(g, g));
  }
  d2 = _mm_mul_ps(d2, _mm_set1_ps(1 - 1e-6f));
  _mm_storeu_ps(d2_out, d2);
  return _mm_movemask_ps(_mm_cmplt_ps(d2, _mm_set1_ps(bound2)));
#else
  int mask = 0;
  for (int i = 0; i < 4; ++i) {
    float d2 = 0;
    for (int a = 0; a < 3; ++a) {
      float g = std::max(lo[a][i] - p[a], p[a] - hi[a][i]);
      g = std::max(g - pad, 0.0f);
      d2 += g * g;
    }
    d2 *= 1 - 1e-6f;
    d2_out[i] = d2;
    if (d2 < bound2) mask |= 1 << i;
  }
  return mask;
#endif
}

}  // namespace

// The wide tree with float box distances, the points in doubles: the same distance as
// nearestBelow (a distance has no ties to break, unlike nearest()'s index).
double PointBvh::nearestWithin(const Vec3& p, double cap) const {
  if (nodes_.empty()) return cap;
  if (wide_.empty()) {
    const Nearest n = nearestBelow(p, cap * cap);
    return n.index == kNoPoint ? cap : std::min(cap, n.distance);
  }
  double best2 = cap * cap;
  bool found = false;
  float q[3];
  for (int a = 0; a < 3; ++a) q[a] = float(p[a]);
  const auto pad = float(floatMargin(std::max(double(coordinate_bound_), p.cwiseAbs().maxCoeff())));
  struct Entry {
    std::uint32_t index;  ///< a leaf's first point group, or the wide node
    std::uint32_t count;  ///< > 0: a leaf's points; 0: the wide node `index`
    float d2;             ///< no more than the exact squared distance to its box
  };
  Entry stack[192];  // as in firstContact
  int top = 0;
  stack[top++] = {0, 0, 0.0f};
  while (top > 0) {
    const Entry e = stack[--top];
    if (double(e.d2) >= best2) continue;
    if (e.count > 0) {
      // The leaf's points from its groups (the same floats as points_, in the same order).
      const PointGroup* groups = groups_.data() + e.index;
      for (std::uint32_t i = 0; i < e.count; ++i) {
        const double d2 = (groupedPoint(groups, i).cast<double>() - p).squaredNorm();
        if (d2 < best2) {
          best2 = d2;
          found = true;
        }
      }
      continue;
    }
    const WideNode& n = wide_[e.index];
    float d2[4];
    int mask = wideDistances(n.lo, n.hi, q, pad, float(best2 * (1 + 1e-6)), d2);
    // Nearest on top, so it tightens best2 early.
    const int base = top;
    for (; mask != 0; mask &= mask - 1) {
      const int lane = __builtin_ctz(unsigned(mask));
      const Entry x{n.index[lane], n.count[lane], d2[lane]};
      int j = top++;
      for (; j > base && stack[j - 1].d2 < x.d2; --j) stack[j] = stack[j - 1];
      stack[j] = x;
    }
  }
  return found ? std::min(cap, std::sqrt(best2)) : cap;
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

namespace {

// The four boxes of a wide node against a ray, in floats, four at once. Conservative: the
// boxes are grown by `pad` beyond the radius, more than the rounding of floats can move a
// slab (see firstContact), so a box the exact test enters is always entered here, and at
// a t no later than the exact one. Writes the entry t of each lane; returns the lanes hit.
struct WideRay {
  float lo_shift[3];  ///< origin + grown radius, per axis: (lo - r - o) = lo - lo_shift
  float hi_shift[3];  ///< origin - grown radius
  float inv[3];       ///< 1 / dir, finite
};

int wideEntry(const float (&lo)[3][4], const float (&hi)[3][4], const WideRay& ray, float limit,
              float (&t_out)[4]) {
#if defined(__SSE2__)
  __m128 t0 = _mm_setzero_ps(), t1 = _mm_set1_ps(limit);
  for (int a = 0; a < 3; ++a) {
    const __m128 inv = _mm_set1_ps(ray.inv[a]);
    const __m128 ta = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(lo[a]), _mm_set1_ps(ray.lo_shift[a])), inv);
    const __m128 tb = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(hi[a]), _mm_set1_ps(ray.hi_shift[a])), inv);
    t0 = _mm_max_ps(t0, _mm_min_ps(ta, tb));
    t1 = _mm_min_ps(t1, _mm_max_ps(ta, tb));
  }
  _mm_storeu_ps(t_out, t0);
  return _mm_movemask_ps(_mm_cmple_ps(t0, t1));
#else
  int mask = 0;
  for (int i = 0; i < 4; ++i) {
    float t0 = 0, t1 = limit;
    for (int a = 0; a < 3; ++a) {
      const float ta = (lo[a][i] - ray.lo_shift[a]) * ray.inv[a];
      const float tb = (hi[a][i] - ray.hi_shift[a]) * ray.inv[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
    t_out[i] = t0;
    if (t0 <= t1) mask |= 1 << i;
  }
  return mask;
#endif
}

}  // namespace

// One ray's cast through the wide tree, advanced one tree node or leaf at a time, so that
// firstContacts can let several casts take turns: each step ends where the next one will
// read memory that is not in cache yet (a child's node or points, fetched as it was
// pushed), and the other casts' steps run while it arrives. A cast alone (firstContact)
// runs its steps in a row; the steps are the same either way, and so is the answer.
class PointBvh::Cast {
 public:
  /// Precondition: max_t >= 0; step() also needs a wide tree (the root is an inner node).
  void start(const PointBvh& tree, const Vec3& origin, const Vec3& dir, double max_t,
             double radius) {
    tree_ = &tree;
    origin_ = origin;
    dir_ = dir;
    max_t_ = max_t;
    r2_ = radius * radius;
    best_t_ = std::numeric_limits<double>::infinity();
    best_ = Vec3f::Zero();
    const Vec3 inv = slabFactors(dir);
    // Boxes and points grown by the float margin of the largest coordinate and ray length.
    const double extent = std::max({double(tree.coordinate_bound_), origin.cwiseAbs().maxCoeff(),
                                    std::isfinite(max_t) ? max_t : 0.0});
    grown_ = radius + floatMargin(extent);
    for (int a = 0; a < 3; ++a) {
      ray_.lo_shift[a] = float(origin[a] + grown_);
      ray_.hi_shift[a] = float(origin[a] - grown_);
      ray_.inv[a] = float(std::clamp(inv[a], -1e30, 1e30));
    }
    top_ = 0;
    stack_[top_++] = {0, 0, 0.0f};
  }

  /// One node expanded or one leaf tested (after dropping any entries beyond the best hit);
  /// false when nothing is left.
  bool step() {
    while (top_ > 0) {
      const Entry e = stack_[--top_];
      if (double(e.t) > best_t_) continue;
      if (e.count > 0) {
        testLeaf(e);
      } else {
        expand(tree_->wide_[e.index]);
      }
      return true;
    }
    return false;
  }

  std::optional<Contact> result() const {
    if (!std::isfinite(best_t_)) return std::nullopt;
    return Contact{best_t_, best_};
  }

  /// The exact test of a point, in doubles: the answer depends on these alone.
  void testPoint(const Vec3f& q) {
    // |o + t d - q|^2 = r^2 with w = q - o: t^2 - 2 t (w.d) + |w|^2 - r^2 = 0.
    const Vec3 w = q.cast<double>() - origin_;
    const double c = w.squaredNorm() - r2_;
    double t;
    if (c <= 0) {
      t = 0;  // the origin is already within the radius
    } else {
      const double b = w.dot(dir_);
      const double disc = b * b - c;
      if (b <= 0 || disc < 0) return;  // moving away, or passing wide
      t = b - std::sqrt(disc);
    }
    if (t <= max_t_ && t < best_t_) {
      best_t_ = t;
      best_ = q;
    }
  }

 private:
  struct Entry {
    std::uint32_t index;  ///< a leaf's first point group, or the wide node
    std::uint32_t count;  ///< > 0: a leaf's points; 0: the wide node `index`
    float t;              ///< no later than the exact entry into its box
  };

  // The points of a leaf, four at a time: the distance from each to the ray's segment up to
  // the current best, in floats, against the radius grown by the same margin; only the
  // points within it (a few per ray) take the exact test.
  void testLeaf(const Entry& e) {
    const PointGroup* groups = tree_->groups_.data() + e.index;
#if defined(__SSE2__)
    const __m128 ox = _mm_set1_ps(float(origin_.x())), oy = _mm_set1_ps(float(origin_.y())),
                 oz = _mm_set1_ps(float(origin_.z()));
    const __m128 dx = _mm_set1_ps(float(dir_.x())), dy = _mm_set1_ps(float(dir_.y())),
                 dz = _mm_set1_ps(float(dir_.z()));
    const __m128 reach = _mm_set1_ps(float(std::min(best_t_, max_t_) * (1 + 1e-6)));
    const __m128 grown2 = _mm_set1_ps(float(grown_ * grown_ * (1 + 1e-6)));
    const __m128 zero = _mm_setzero_ps();
    for (std::uint32_t k = 0; k < e.count; k += 4) {
      const PointGroup& g = groups[k / 4];
      const __m128 wx = _mm_sub_ps(_mm_load_ps(g.x), ox), wy = _mm_sub_ps(_mm_load_ps(g.y), oy),
                   wz = _mm_sub_ps(_mm_load_ps(g.z), oz);
      const __m128 b =
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(wx, dx), _mm_mul_ps(wy, dy)), _mm_mul_ps(wz, dz));
      const __m128 tc = _mm_min_ps(_mm_max_ps(b, zero), reach);
      const __m128 ex = _mm_sub_ps(wx, _mm_mul_ps(tc, dx)), ey = _mm_sub_ps(wy, _mm_mul_ps(tc, dy)),
                   ez = _mm_sub_ps(wz, _mm_mul_ps(tc, dz));
      const __m128 d2 =
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(ex, ex), _mm_mul_ps(ey, ey)), _mm_mul_ps(ez, ez));
      for (int mask = _mm_movemask_ps(_mm_cmple_ps(d2, grown2)); mask != 0; mask &= mask - 1) {
        const auto lane = std::uint32_t(__builtin_ctz(unsigned(mask)));
        // The group holds the same floats as points_, and is in cache already.
        if (k + lane < e.count) testPoint(Vec3f(g.x[lane], g.y[lane], g.z[lane]));
      }
    }
#else
    for (std::uint32_t i = 0; i < e.count; ++i) testPoint(groupedPoint(groups, i));
#endif
  }

  void expand(const WideNode& n) {
    // Rounded up (the float conversion moves it by a relative 2^-24 at most).
    const auto limit_f = float(std::min(best_t_, max_t_) * (1 + 1e-6));
    float t[4];
    int mask = wideEntry(n.lo, n.hi, ray_, limit_f, t);
    // The hit children onto the stack sorted in place, farthest lowest, so the nearest is
    // taken next (an insertion into at most four entries).
    const int base = top_;
    for (; mask != 0; mask &= mask - 1) {
      const int lane = __builtin_ctz(unsigned(mask));
      const Entry x{n.index[lane], n.count[lane], t[lane]};
      // Fetch what the child will read when it is taken (most of a cast's time was
      // waiting for these): a leaf's point groups (up to 384 bytes), or the wide node (two
      // cache lines).
      if (x.count > 0) {
        const auto* memory = reinterpret_cast<const char*>(&tree_->groups_[x.index]);
        const std::size_t bytes = std::size_t((x.count + 3) / 4) * sizeof(PointGroup);
        for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(memory + b);
      } else {
        const auto* memory = reinterpret_cast<const char*>(&tree_->wide_[x.index]);
        __builtin_prefetch(memory);
        __builtin_prefetch(memory + 64);
      }
      int j = top_++;
      for (; j > base && stack_[j - 1].t < x.t; --j) stack_[j] = stack_[j - 1];
      stack_[j] = x;
    }
  }

  const PointBvh* tree_ = nullptr;
  Vec3 origin_, dir_;
  double max_t_ = 0, r2_ = 0, grown_ = 0, best_t_ = 0;
  Vec3f best_;
  WideRay ray_{};
  int top_ = 0;
  // Each level pushes at most four entries and pops one; the tree is at most ~45 wide
  // levels deep (63 Morton bits plus halving of coincident points, two levels at once).
  Entry stack_[192];
};

std::optional<PointBvh::Contact> PointBvh::firstContact(const Vec3& origin, const Vec3& dir,
                                                        double max_t, double radius) const {
  if (nodes_.empty() || !(max_t >= 0)) return std::nullopt;
  Cast cast;
  cast.start(*this, origin, dir, max_t, radius);
  const Node& root = nodes_[0];
  if (root.count > 0) {  // one leaf, no wide tree to step through: its points alone
    if (rayBoxEntry(root.lo, root.hi, radius, origin, slabFactors(dir), max_t) <= max_t) {
      for (std::uint32_t i = root.begin; i < root.begin + root.count; ++i)
        cast.testPoint(points_[i]);
    }
  } else {
    while (cast.step()) {
    }
  }
  return cast.result();
}

void PointBvh::firstContacts(const Ray* rays, std::size_t count, double radius,
                             std::optional<Contact>* out) const {
  if (nodes_.empty() || nodes_[0].count > 0) {
    for (std::size_t i = 0; i < count; ++i)
      out[i] = firstContact(rays[i].origin, rays[i].dir, rays[i].max_t, radius);
    return;
  }
  // Casts in flight, each taking one step in turn; a finished one hands its slot to the
  // next ray. Eight keep several fetches from memory under way at once (of 1, 2, 4, 8, 12
  // and 16 measured on the 60 m maze, 8 was fastest).
  constexpr std::size_t kInFlight = 8;
  std::array<Cast, kInFlight> casts;
  std::array<std::size_t, kInFlight> ray_of{};
  std::size_t flying = 0, next = 0;
  const auto launch = [&](std::size_t slot) {
    for (; next < count; ++next) {
      const Ray& r = rays[next];
      if (!(r.max_t >= 0)) {
        out[next] = std::nullopt;
        continue;
      }
      casts[slot].start(*this, r.origin, r.dir, r.max_t, radius);
      ray_of[slot] = next++;
      return true;
    }
    return false;
  };
  for (; flying < kInFlight && launch(flying); ++flying) {
  }
  while (flying > 0) {
    for (std::size_t slot = 0; slot < flying;) {
      if (casts[slot].step()) {
        ++slot;
        continue;
      }
      out[ray_of[slot]] = casts[slot].result();
      if (launch(slot)) {
        ++slot;
        continue;
      }
      // No ray left: the last cast in flight takes this slot.
      --flying;
      if (slot < flying) {
        casts[slot] = casts[flying];
        ray_of[slot] = ray_of[flying];
      }
    }
  }
}

}  // namespace skelgraph::detail
