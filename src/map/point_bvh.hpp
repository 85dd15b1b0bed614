#pragma once
// Our own spatial index over obstacle points. The distance structure is the product, so we
// write it rather than use nanoflann's k-d tree, for three reasons measured on the 60 m maze
// (1.09 M points; see BENCHMARK.md): it builds in a fraction of the time (a radix sort
// along a Morton curve instead of recursive median splits), its boxes are tight (a k-d
// tree's cells include the empty space around walls), and one traversal answers the
// questions the skeleton actually asks: where does a ray first come within r of a point
// (a sphere cast), and does a segment keep r from every point (a capsule test). Sphere
// tracing answers those with 5-30 nearest-point queries each.
//
// Layout: points sorted by Morton code, stored as float triples; leaves of up to kLeafSize
// consecutive points; inner nodes split where the Morton codes of their range first differ
// (a binary radix tree, so every node is a region of an octree-like subdivision). Ray casts
// walk a 4-wide copy of the same tree (two binary levels per node, the four child boxes
// side by side), testing four boxes at once with SIMD floats: half the node visits, a
// quarter of the box tests.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/types.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace skelgraph::detail {

class PointBvh {
 public:
  explicit PointBvh(const std::vector<Vec3f>& points);

  bool empty() const { return nodes_.empty(); }
  std::size_t memoryBytes() const;
  /// Calls f(lo, hi, first, count) for every leaf: its box and its points (in Morton order,
  /// so leaves come in a space-filling order).
  template <class F>
  void forEachLeaf(F&& f) const {
    for (const Node& n : nodes_) {
      if (n.count > 0) f(n.lo, n.hi, points_.data() + n.begin, n.count);
    }
  }

  /// The margin, in metres, by which the float pre-tests (box and point tests four at a time)
  /// grow what they keep, so that they never drop what the exact test in doubles would
  /// keep: float rounding moves a computed coordinate or gap by a few units in the last
  /// place (2^-23 of the largest magnitude each) and a computed ray parameter by a relative
  /// 2^-23; 0.1 mm plus 4e-7 of the largest coordinate or length involved covers both with
  /// a wide margin.
  static double floatMargin(double extent) { return 1e-4 + 4e-7 * extent; }

  /// The points of leaves in groups of four, coordinate by coordinate (lane i of x, y, z is
  /// one point); a leaf's last group is filled with points far away (1e30).
  struct alignas(16) PointGroup {
    float x[4];
    float y[4];
    float z[4];
  };
  /// Point i of a leaf whose groups start at `groups`.
  static Vec3f groupedPoint(const PointGroup* groups, std::uint32_t i) {
    const PointGroup& g = groups[i / 4];
    return {g.x[i % 4], g.y[i % 4], g.z[i % 4]};
  }
  /// Like forEachLeaf, also passing the leaf's ceil(count / 4) point groups (in the same
  /// order as its points), or null where the tree keeps none (a single-leaf tree).
  template <class F>
  void forEachLeafGrouped(F&& f) const {
    if (wide_.empty()) {
      forEachLeaf([&](const float* lo, const float* hi, const Vec3f* points, std::uint32_t count) {
        f(lo, hi, points, count, static_cast<const PointGroup*>(nullptr));
      });
      return;
    }
    std::size_t group = 0;
    for (const Node& n : nodes_) {
      if (n.count == 0) continue;
      f(n.lo, n.hi, points_.data() + n.begin, n.count, groups_.data() + group);
      group += (n.count + 3) / 4;
    }
  }

  struct Nearest {
    double distance;
    std::uint32_t index;  ///< into the points given to the constructor
  };
  /// Nearest point to p (ties: the first in Morton order). Precondition: !empty().
  Nearest nearest(const Vec3& p) const;

  /// min(distance to the nearest point, cap): the search starts with `cap` as its bound, so
  /// it prunes every box farther than that (cheap for points far from everything).
  double nearestWithin(const Vec3& p, double cap) const;

  struct Contact {
    double t;
    Vec3f point;  ///< the point touched (from the index's own copy, which the cast just read)
  };
  /// Smallest t in [0, max_t] at which origin + t * dir (dir of unit length) is within
  /// `radius` of a point, or nullopt. t = 0 when the origin already is.
  std::optional<Contact> firstContact(const Vec3& origin, const Vec3& dir, double max_t,
                                      double radius) const;

  /// A ray for firstContacts: origin + t * dir (dir of unit length), t in [0, max_t]; the
  /// map interface's batch ray, so a backend hands its batch on as it is.
  using Ray = SphereCast;
  /// out[i] = firstContact(rays[i], radius) for each of `count` rays, the same answers
  /// bit for bit, faster: a few casts take turns one tree node at a time, so that while one
  /// waits for memory the others work (a cast alone mostly waits).
  void firstContacts(const Ray* rays, std::size_t count, double radius,
                     std::optional<Contact>* out) const;

  /// Calls f(index, point) for every point whose distance to p is below `radius`; stops early
  /// when f returns false.
  template <class F>
  void forEachWithin(const Vec3& p, double radius, F&& f) const;

 private:
  class Cast;  ///< one ray's cast, step by step (point_bvh.cpp)
  /// 32: a ray's cost is mostly the leaves and nodes near its hit, where the boxes of a
  /// wall's leaves overlap the sphere's path (a cast's last 0.5 m costs 90 % of the whole).
  /// Against 16 on the 60 m maze: single casts 6 % (64: 12 %) faster, a node's rays 4 %,
  /// the expansion 1-3 %; 64 builds the index 15 % slower.
  static constexpr std::uint32_t kLeafSize = 32;
  struct Node {
    float lo[3];
    float hi[3];
    std::uint32_t begin;  ///< leaf: first point; inner: index of the right child (left: next)
    std::uint32_t count;  ///< leaf: number of points; inner: 0
  };

  /// Four child boxes per node, axis by axis (lane i = child i); an unused lane holds a box
  /// no ray meets. Child i is a leaf of `count` points, kept as the point groups from
  /// `index` on, when count > 0, else the wide node `index`. Two cache lines exactly (a
  /// ray cast mostly waits for these).
  struct alignas(64) WideNode {
    float lo[3][4];
    float hi[3][4];
    std::uint32_t index[4];
    std::uint32_t count[4];
  };
  static_assert(sizeof(WideNode) == 128);

  std::uint32_t buildNode(const std::vector<std::uint64_t>& codes, std::uint32_t lo,
                          std::uint32_t hi);
  /// The wide node whose children are those of binary node `id` (two levels down where
  /// there are inner nodes); returns its index.
  std::uint32_t buildWide(std::uint32_t id, const std::vector<std::uint32_t>& leaf_group);
  double boxDistanceSquared(const Node& n, const Vec3& p) const;
  /// The nearest point closer than sqrt(bound2); index kNoPoint if none is.
  Nearest nearestBelow(const Vec3& p, double bound2) const;
  static constexpr std::uint32_t kNoPoint = 0xffffffffu;

  std::vector<Vec3f> points_;          ///< in Morton order
  std::vector<std::uint32_t> source_;  ///< original index of each stored point
  std::vector<Node> nodes_;            ///< depth-first; root at 0
  std::vector<WideNode> wide_;         ///< the same tree 4-wide, root at 0 (if nodes_[0] is inner)
  std::vector<PointGroup> groups_;     ///< the leaves' points in groups of four (wide tree only)
  float coordinate_bound_ = 0;         ///< largest |coordinate| of any point
};

template <class F>
void PointBvh::forEachWithin(const Vec3& p, double radius, F&& f) const {
  if (nodes_.empty()) return;
  const double r2 = radius * radius;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (boxDistanceSquared(n, p) >= r2) continue;
    if (n.count > 0) {
      for (std::uint32_t i = n.begin; i < n.begin + n.count; ++i) {
        if ((points_[i].cast<double>() - p).squaredNorm() < r2 && !f(source_[i], points_[i]))
          return;
      }
    } else {
      stack[top++] = n.begin;
      stack[top++] = std::uint32_t(&n - nodes_.data()) + 1;
    }
  }
}

}  // namespace skelgraph::detail
