// The fast path of sphereHull: an incremental convex hull of points on the unit sphere, and the
// validation every result of it passes before use.
//
// Why our own hull: sphereHull runs once per skeleton node on its 50-100 black directions, and
// there Qhull spends nearly all of its ~120 us on per-call set-up (options, memory pools,
// precision estimates), not on the hull. Points on the unit sphere are all extreme and well
// spread, which keeps the plain incremental algorithm simple: start from a tetrahedron of
// well-spread points, add the others one by one, and replace the faces each new point sees by a
// fan from the point to their boundary (the horizon). The points go in along a path over the
// sphere, so the faces a point sees are found next to the previous point's fan rather than by
// testing every face. No randomness, ties go to the lower index: the result is deterministic.
// Anything doubtful (input off the sphere, a flat start, a horizon that is not one loop, a failed
// validation) gives std::nullopt and sphereHull falls back to Qhull.

#include "skeleton/sphere_hull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace skelgraph::detail {
namespace {

// A face is visible from a point more than this above its plane. Far above the rounding of a
// plane test on the unit sphere (~1e-15), so a face found visible really is; a point closer than
// this (four nearly co-circular points) leaves the face in place, which may split the nearly flat
// quad along the other diagonal than the exact hull: a dent of at most ~1e-12.
constexpr double kVisibleAbove = 1e-12;
constexpr double kUnitSlack = 1e-6;       // | |p|^2 - 1 | up to this counts as on the sphere
constexpr double kMinStartHeight = 1e-6;  // 4th start point at least this far off the first 3
constexpr double kMinDoubleArea = 1e-12;  // |(b - a) x (c - a)| of a usable triangle
// The validation tests every point against every face, so the cost grows as n^2: measured 6x
// faster than Qhull at 80 points, 2x at 1000, 1.15x at 2000 (the largest sampling_density).
constexpr std::size_t kMaxPoints = 2000;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

std::uint32_t after(std::uint32_t i) {
  return i == 2 ? 0 : i + 1;
}

Eigen::Map<const Eigen::ArrayXd> column(const std::vector<double>& values) {
  return {values.data(), Eigen::Index(values.size())};
}
Eigen::Map<Eigen::ArrayXd> column(std::vector<double>& values) {
  return {values.data(), Eigen::Index(values.size())};
}

// Height of q above each plane (unit normal, offset), as an Eigen expression: Eigen vectorises
// it, where GCC does not vectorise the plain loop with its comparison.
auto planeHeights(const std::vector<double>& nx, const std::vector<double>& ny,
                  const std::vector<double>& nz, const std::vector<double>& offset, const Vec3& q) {
  return column(nx) * q.x() + column(ny) * q.y() + column(nz) * q.z() - column(offset);
}

struct Face {
  std::array<std::uint32_t, 3> v;     ///< counter-clockwise seen from outside; v[0] == kNone: free
  std::array<std::uint32_t, 3> next;  ///< the face across edge v[i] -> v[after(i)]
};

struct HorizonEdge {
  std::uint32_t from, to;  ///< as in the visible face being replaced
  std::uint32_t outside;   ///< the face that stays, across the edge
  std::uint32_t fan;       ///< the new face (from, to, point)
};

// Reused between calls (per thread), so a hull allocates nothing once warm.
struct HullScratch {
  std::vector<Face> faces;
  // Unit normal and offset of each face, one array per coordinate so the scan over all faces
  // vectorises. A free slot has a zero normal and an infinite offset: never visible.
  std::vector<double> nx, ny, nz, offset;
  std::vector<double> height;          ///< of the point being added, above each face
  std::vector<std::uint32_t> seen_by;  ///< per face: the last point that found it visible
  std::vector<std::uint32_t> free_slots, visible;
  std::vector<HorizonEdge> horizon;
  std::vector<std::uint32_t> fan_of, fan_start;  ///< per vertex: which point's fan starts there
  std::vector<std::pair<double, std::uint32_t>> order;  ///< insertion order: (key, point)
};

// Monotone in atan2(y, x) over [0, 4), without the cost of atan2.
double pseudoAngle(double x, double y) {
  const double r = std::abs(x) + std::abs(y);
  if (r == 0) return 0;
  const double t = y / r;
  if (x < 0) return 2 - t;
  return y < 0 ? 4 + t : t;
}

// Orders the points along a path over the sphere (bands of z one point spacing wide, walked
// alternately east and west), so each point lands next to the one before: the faces it sees
// are then found from the previous point's fan instead of by testing every face.
void sortAlongPath(const std::vector<Vec3>& points,
                   std::vector<std::pair<double, std::uint32_t>>& order) {
  const double bands = std::ceil(std::sqrt(double(points.size()) / std::numbers::pi));
  order.clear();
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const double band = std::min(std::floor((p.z() + 1) * 0.5 * bands), bands - 1);
    const double angle = pseudoAngle(p.x(), p.y());
    order.emplace_back(4 * band + (int(band) % 2 == 0 ? angle : 4 - angle), i);
  }
  std::sort(order.begin(), order.end());
}

class HullBuilder {
 public:
  HullBuilder(const std::vector<Vec3>& points, HullScratch& scratch)
      : points_(points), s_(scratch) {}

  // False where the incremental hull gives up.
  bool build() {
    s_.faces.clear();
    s_.nx.clear();
    s_.ny.clear();
    s_.nz.clear();
    s_.offset.clear();
    s_.seen_by.clear();
    s_.free_slots.clear();
    s_.fan_of.assign(points_.size(), kNone);
    s_.fan_start.resize(points_.size());
    if (!start()) return false;
    s_.horizon.clear();
    sortAlongPath(points_, s_.order);
    for (const auto& [key, p] : s_.order) {
      if (std::find(start_.begin(), start_.end(), p) == start_.end() && !add(p)) return false;
    }
    return true;
  }

  HullTriangles triangles() const {
    HullTriangles out;
    out.reserve(s_.faces.size());
    for (const Face& f : s_.faces) {
      if (f.v[0] != kNone) out.push_back(f.v);
    }
    return out;
  }

 private:
  // The index with the largest score; the lowest such index on ties.
  template <typename Score>
  std::uint32_t best(Score score) const {
    std::uint32_t best_index = 0;
    double best_score = score(points_[0]);
    for (std::uint32_t i = 1; i < points_.size(); ++i) {
      const double value = score(points_[i]);
      if (value > best_score) {
        best_score = value;
        best_index = i;
      }
    }
    return best_index;
  }

  // A tetrahedron of well-spread points: the lowest x, the farthest from it, the farthest from
  // their line, the farthest from their plane.
  bool start() {
    const std::uint32_t a = best([](const Vec3& q) { return -q.x(); });
    const Vec3& pa = points_[a];
    std::uint32_t b = best([&](const Vec3& q) { return (q - pa).squaredNorm(); });
    const Vec3 ab = points_[b] - pa;
    std::uint32_t c = best([&](const Vec3& q) { return (q - pa).cross(ab).squaredNorm(); });
    const Vec3 normal = ab.cross(points_[c] - pa).normalized();
    const std::uint32_t d = best([&](const Vec3& q) { return std::abs(normal.dot(q - pa)); });
    const double height = normal.dot(points_[d] - pa);
    if (!(std::abs(height) >= kMinStartHeight)) return false;
    if (height > 0) std::swap(b, c);  // so that d lies behind (a, b, c)
    start_ = {a, b, c, d};
    for (const auto& t :
         {std::array{a, b, c}, std::array{a, d, b}, std::array{b, d, c}, std::array{c, d, a}}) {
      if (makeFace(t[0], t[1], t[2]) == kNone) return false;
    }
    linkStartFaces();
    return true;
  }

  void linkStartFaces() {
    for (Face& f : s_.faces) {
      for (std::uint32_t i = 0; i < 3; ++i) {
        for (std::uint32_t g = 0; g < s_.faces.size(); ++g) {
          const std::uint32_t j = edgeIndex(g, f.v[after(i)], f.v[i]);
          if (j != kNone) f.next[i] = g;
        }
      }
    }
  }

  // Index of directed edge from -> to in face g, or kNone.
  std::uint32_t edgeIndex(std::uint32_t g, std::uint32_t from, std::uint32_t to) const {
    const Face& face = s_.faces[g];
    for (std::uint32_t j = 0; j < 3; ++j) {
      if (face.v[j] == from && face.v[after(j)] == to) return j;
    }
    return kNone;
  }

  // Adds point p; false if the horizon is not one simple loop (or a new face is degenerate).
  bool add(std::uint32_t p) {
    const Vec3& q = points_[p];
    const auto seed = std::find_if(s_.horizon.begin(), s_.horizon.end(),
                                   [&](const HorizonEdge& e) { return sees(q, e.fan); });
    if (seed != s_.horizon.end()) {
      floodVisible(q, p, seed->fan);
    } else {
      scanVisible(q, p);
    }
    if (s_.visible.empty()) return true;  // inside, or within kVisibleAbove: not a vertex
    s_.horizon.clear();
    for (auto f : s_.visible) {
      const Face& face = s_.faces[f];
      for (std::uint32_t i = 0; i < 3; ++i) {
        if (s_.seen_by[face.next[i]] != p) {
          s_.horizon.push_back({face.v[i], face.v[after(i)], face.next[i], kNone});
        }
      }
    }
    for (auto f : s_.visible) freeFace(f);
    return makeFan(p) && closeFan(p);
  }

  bool sees(const Vec3& q, std::uint32_t f) const {
    return s_.nx[f] * q.x() + s_.ny[f] * q.y() + s_.nz[f] * q.z() - s_.offset[f] > kVisibleAbove;
  }

  // The visible faces connected to `seed` (all of them, as visibility from a point outside a
  // convex hull is connected; a nearly flat miss would show in the validation).
  void floodVisible(const Vec3& q, std::uint32_t p, std::uint32_t seed) {
    s_.visible.assign(1, seed);
    s_.seen_by[seed] = p;
    for (std::size_t k = 0; k < s_.visible.size(); ++k) {
      for (auto g : s_.faces[s_.visible[k]].next) {
        if (s_.seen_by[g] != p && sees(q, g)) {
          s_.seen_by[g] = p;
          s_.visible.push_back(g);
        }
      }
    }
  }

  // Tests every face: for a point not next to the previous one (or inside the hull).
  void scanVisible(const Vec3& q, std::uint32_t p) {
    const std::size_t count = s_.faces.size();
    s_.height.resize(count);
    column(s_.height) = planeHeights(s_.nx, s_.ny, s_.nz, s_.offset, q);
    // Few faces are visible: write every index, keep it only where visible (no branch).
    s_.visible.resize(count + 1);
    const double* height = s_.height.data();
    std::uint32_t* visible = s_.visible.data();
    std::size_t found = 0;
    for (std::uint32_t f = 0; f < count; ++f) {
      visible[found] = f;
      found += height[f] > kVisibleAbove;
    }
    s_.visible.resize(found);
    for (auto f : s_.visible) s_.seen_by[f] = p;
  }

  // One new face per horizon edge, glued to the face outside it.
  bool makeFan(std::uint32_t p) {
    for (HorizonEdge& e : s_.horizon) {
      if (s_.fan_of[e.from] == p) return false;  // the horizon passes this vertex twice
      e.fan = makeFace(e.from, e.to, p);
      if (e.fan == kNone) return false;
      const std::uint32_t j = edgeIndex(e.outside, e.to, e.from);
      if (j == kNone) return false;
      s_.faces[e.fan].next[0] = e.outside;
      s_.faces[e.outside].next[j] = e.fan;
      s_.fan_of[e.from] = p;
      s_.fan_start[e.from] = e.fan;
    }
    return true;
  }

  // Glues each new face to the next one around p: (from, to, p) meets (to, x, p) along to - p.
  bool closeFan(std::uint32_t p) {
    for (const HorizonEdge& e : s_.horizon) {
      if (s_.fan_of[e.to] != p) return false;  // the horizon is not a closed loop
      const std::uint32_t next = s_.fan_start[e.to];
      s_.faces[e.fan].next[1] = next;
      s_.faces[next].next[2] = e.fan;
    }
    return true;
  }

  std::uint32_t makeFace(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    Vec3 normal = (points_[b] - points_[a]).cross(points_[c] - points_[a]);
    const double length = normal.norm();
    if (!(length > kMinDoubleArea)) return kNone;
    normal /= length;
    std::uint32_t slot;
    if (s_.free_slots.empty()) {
      slot = std::uint32_t(s_.faces.size());
      s_.faces.emplace_back();
      s_.nx.push_back(0), s_.ny.push_back(0), s_.nz.push_back(0), s_.offset.push_back(0);
      s_.seen_by.push_back(kNone);
    } else {
      slot = s_.free_slots.back();
      s_.free_slots.pop_back();
    }
    s_.faces[slot] = {{a, b, c}, {kNone, kNone, kNone}};
    s_.nx[slot] = normal.x(), s_.ny[slot] = normal.y(), s_.nz[slot] = normal.z();
    s_.offset[slot] = normal.dot(points_[a]);
    s_.seen_by[slot] = kNone;
    return slot;
  }

  void freeFace(std::uint32_t f) {
    s_.faces[f].v[0] = kNone;
    s_.nx[f] = s_.ny[f] = s_.nz[f] = 0;
    s_.offset[f] = std::numeric_limits<double>::infinity();
    s_.free_slots.push_back(f);
  }

  const std::vector<Vec3>& points_;
  HullScratch& s_;
  std::array<std::uint32_t, 4> start_{};
};

bool onUnitSphere(const std::vector<Vec3>& points) {
  return std::all_of(points.begin(), points.end(), [](const Vec3& p) {
    return std::abs(p.squaredNorm() - 1.0) <= kUnitSlack;  // false for NaN too
  });
}

struct ValidationScratch {
  std::vector<std::uint32_t> first_edge, targets;  ///< directed edges bucketed by start vertex
  std::vector<std::uint32_t> mark;  ///< per vertex: the last start vertex to reach it
  std::vector<double> nx, ny, nz, offset;
};

// Buckets the directed edges by start vertex (edges of v: targets[first_edge[v], first_edge[v +
// 1])); returns how many vertices are used, or 0 for an index out of range.
std::size_t bucketEdges(std::size_t point_count, const HullTriangles& triangles,
                        ValidationScratch& s) {
  s.first_edge.assign(point_count + 1, 0);
  for (const auto& t : triangles) {
    for (auto v : t) {
      if (v >= point_count) return 0;
      ++s.first_edge[v + 1];
    }
  }
  std::size_t used = 0;
  for (std::size_t v = 0; v < point_count; ++v) {
    used += s.first_edge[v + 1] > 0;
    s.first_edge[v + 1] += s.first_edge[v];
  }
  s.targets.resize(3 * triangles.size());
  std::vector<std::uint32_t>& fill = s.first_edge;  // advanced to each bucket's end, then undone
  for (const auto& t : triangles) {
    for (std::uint32_t i = 0; i < 3; ++i) s.targets[fill[t[i]]++] = t[after(i)];
  }
  for (std::size_t v = point_count; v > 0; --v) fill[v] = fill[v - 1];
  fill[0] = 0;
  return used;
}

// Each directed edge once and its reverse once; F = 2V - 4 for the V vertices used.
bool isClosedSphere(std::size_t point_count, const HullTriangles& triangles, ValidationScratch& s) {
  const std::size_t used = bucketEdges(point_count, triangles, s);
  if (used < 4 || triangles.size() != 2 * used - 4) return false;
  s.mark.assign(point_count, kNone);
  const auto edges = [&](std::uint32_t v) {
    return std::pair(s.targets.begin() + s.first_edge[v], s.targets.begin() + s.first_edge[v + 1]);
  };
  for (std::uint32_t a = 0; a < point_count; ++a) {
    const auto [first, last] = edges(a);
    for (auto b = first; b != last; ++b) {
      if (s.mark[*b] == a) return false;  // a -> b twice
      s.mark[*b] = a;
      const auto [back_first, back_last] = edges(*b);
      if (std::find(back_first, back_last, a) == back_last) return false;  // no b -> a
    }
  }
  return true;
}

// Every point at most `tolerance` above every (non-degenerate) triangle's plane.
bool allBelowPlanes(const std::vector<Vec3>& points, const HullTriangles& triangles,
                    double tolerance, ValidationScratch& s) {
  const std::size_t count = triangles.size();
  s.nx.resize(count), s.ny.resize(count), s.nz.resize(count), s.offset.resize(count);
  for (std::size_t f = 0; f < count; ++f) {
    const Vec3& a = points[triangles[f][0]];
    Vec3 normal = (points[triangles[f][1]] - a).cross(points[triangles[f][2]] - a);
    const double length = normal.norm();
    if (!(length > kMinDoubleArea)) return false;
    normal *= 1 / length;
    s.nx[f] = normal.x(), s.ny[f] = normal.y(), s.nz[f] = normal.z(), s.offset[f] = normal.dot(a);
  }
  return std::all_of(points.begin(), points.end(), [&](const Vec3& q) {
    return planeHeights(s.nx, s.ny, s.nz, s.offset, q).maxCoeff() <= tolerance;
  });
}

}  // namespace

bool isClosedConvexHull(const std::vector<Vec3>& points, const HullTriangles& triangles,
                        double tolerance) {
  thread_local ValidationScratch scratch;
  return isClosedSphere(points.size(), triangles, scratch) &&
         allBelowPlanes(points, triangles, tolerance, scratch);
}

std::optional<HullTriangles> incrementalSphereHull(const std::vector<Vec3>& points) {
  if (points.size() < 4 || points.size() > kMaxPoints || !onUnitSphere(points)) {
    return std::nullopt;
  }
  thread_local HullScratch scratch;
  HullBuilder builder(points, scratch);
  if (!builder.build()) return std::nullopt;
  HullTriangles triangles = builder.triangles();
  if (!isClosedConvexHull(points, triangles, kHullTolerance)) return std::nullopt;
  return triangles;
}

}  // namespace skelgraph::detail
