#include "skeleton/subset_hull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skelgraph::detail {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
// An ear test closer than this (a neighbour this near the ear's plane, or an ear this near
// flat) is too close to call: four nearly co-circular points, which the hull built anew may
// split the other way. Far above rounding (~1e-15 on the unit sphere), far below the
// spacing of any mesh (100 directions: neighbours ~0.35 apart).
constexpr double kTooClose = 1e-9;

struct Face {
  std::array<std::uint32_t, 3> v;     ///< counter-clockwise seen from outside
  std::array<std::uint32_t, 3> next;  ///< the face across edge v[i] -> v[i + 1]
};

std::uint32_t after(std::uint32_t i) {
  return i == 2 ? 0 : i + 1;
}

std::uint32_t indexOf(const Face& f, std::uint32_t vertex) {
  for (std::uint32_t i = 0; i < 3; ++i)
    if (f.v[i] == vertex) return i;
  return kNone;
}

// A hole's boundary vertex and, for its edge to the next boundary vertex, the face outside
// and that edge's index there.
struct Boundary {
  std::uint32_t vertex, outside, edge;
};

struct Scratch {
  std::vector<Face> faces;
  std::vector<std::uint8_t> alive;
  std::vector<std::uint32_t> face_of;  ///< per vertex: an alive face holding it
  std::vector<Boundary> hole;
  std::vector<std::uint32_t> id;  ///< per direction: its index in `kept`
};

class Deletion {
 public:
  Deletion(const std::vector<Vec3>& points, Scratch& s) : p_(points), s_(s) {}

  // Removes vertex v and closes its hole by ears; false where that cannot be decided.
  bool remove(std::uint32_t v) {
    if (!collectStar(v)) return false;
    while (s_.hole.size() > 3) {
      const std::size_t k = s_.hole.size();
      std::size_t ear = k;
      for (std::size_t t = 0; t < k && ear == k; ++t) {
        const int verdict = earVerdict(t);
        if (verdict < 0) return false;
        if (verdict > 0) ear = t;
      }
      if (ear == k) return false;
      cut(ear);
    }
    if (earVerdict(1) <= 0) return false;  // the last face must face outward too
    const Boundary a = s_.hole[0], b = s_.hole[1], c = s_.hole[2];
    const std::uint32_t f =
        addFace({a.vertex, b.vertex, c.vertex}, {a.outside, b.outside, c.outside});
    glue(a, f, 0);
    glue(b, f, 1);
    glue(c, f, 2);
    return true;
  }

 private:
  // The faces around v (each dies) and the boundary of the hole they leave, in order.
  bool collectStar(std::uint32_t v) {
    s_.hole.clear();
    const std::uint32_t start = s_.face_of[v];
    if (start == kNone || !s_.alive[start]) return false;
    std::uint32_t f = start;
    for (std::size_t guard = 0; guard <= s_.faces.size(); ++guard) {
      const Face& face = s_.faces[f];
      const std::uint32_t i = indexOf(face, v);
      if (i == kNone) return false;
      const std::uint32_t a = face.v[after(i)], b = face.v[after(after(i))];
      const std::uint32_t outside = face.next[after(i)];
      const std::uint32_t edge = edgeIndex(outside, b, a);
      if (edge == kNone) return false;
      s_.hole.push_back({a, outside, edge});
      s_.alive[f] = 0;
      f = face.next[after(after(i))];  // across b -> v: the next face around v
      if (f == start) return s_.hole.size() >= 3;
    }
    return false;
  }

  std::uint32_t edgeIndex(std::uint32_t f, std::uint32_t from, std::uint32_t to) const {
    const Face& face = s_.faces[f];
    for (std::uint32_t j = 0; j < 3; ++j)
      if (face.v[j] == from && face.v[after(j)] == to) return j;
    return kNone;
  }

  // 1: the ear at hole vertex t (with its two neighbours) is a hull face (no other hole
  // vertex on or above its plane); 0: it is not; -1: too close to call.
  int earVerdict(std::size_t t) const {
    const std::size_t k = s_.hole.size();
    const std::size_t prev = (t + k - 1) % k, next = (t + 1) % k;
    const Vec3& a = p_[s_.hole[prev].vertex];
    const Vec3& b = p_[s_.hole[t].vertex];
    const Vec3& c = p_[s_.hole[next].vertex];
    // The plane's normal left unit length: heights are compared with kTooClose times its
    // length (squared, so no root).
    const Vec3 normal = (b - a).cross(c - a);
    const double close2 = kTooClose * kTooClose * normal.squaredNorm();
    if (!(normal.squaredNorm() > kTooClose * kTooClose)) return -1;
    // Turning the hole's way at b (seen from outside): otherwise a reflex corner.
    const double turn = a.cross(b).dot(c);
    if (std::abs(turn) <= kTooClose) return -1;
    if (turn < 0) return 0;
    const double offset = normal.dot(a);
    int verdict = 1;
    for (std::size_t j = 0; j < k; ++j) {
      if (j == prev || j == t || j == next) continue;
      const double height = normal.dot(p_[s_.hole[j].vertex]) - offset;
      if (height * height <= close2) return -1;
      if (height > 0) verdict = 0;
    }
    return verdict;
  }

  // The ear at t becomes a face; the hole goes on from its neighbour before t, whose edge
  // to the vertex after t now borders that face.
  void cut(std::size_t t) {
    const std::size_t k = s_.hole.size();
    const std::size_t prev = (t + k - 1) % k, next = (t + 1) % k;
    const Boundary a = s_.hole[prev], b = s_.hole[t];
    const std::uint32_t f =
        addFace({a.vertex, b.vertex, s_.hole[next].vertex}, {a.outside, b.outside, kNone});
    glue(a, f, 0);
    glue(b, f, 1);
    s_.hole[prev] = {a.vertex, f, 2};
    s_.hole.erase(s_.hole.begin() + std::ptrdiff_t(t));
  }

  std::uint32_t addFace(const std::array<std::uint32_t, 3>& v,
                        const std::array<std::uint32_t, 3>& next) {
    const auto f = std::uint32_t(s_.faces.size());
    s_.faces.push_back({v, next});
    s_.alive.push_back(1);
    for (const std::uint32_t u : v) s_.face_of[u] = f;
    return f;
  }

  // Face f's edge `edge` borders the face outside boundary edge e: each now names the other.
  void glue(const Boundary& e, std::uint32_t f, std::uint32_t edge) {
    s_.faces[f].next[edge] = e.outside;
    s_.faces[e.outside].next[e.edge] = f;
  }

  const std::vector<Vec3>& p_;
  Scratch& s_;
};

}  // namespace

std::optional<HullTriangles> subsetHull(const DirectionMesh& mesh,
                                        const std::vector<std::uint32_t>& kept,
                                        const std::vector<Vec3>& points) {
  const std::size_t n = mesh.directions.size();
  if (kept.size() < 4 || points.size() != kept.size() ||
      mesh.across.size() != mesh.triangles.size()) {
    return std::nullopt;
  }
  thread_local Scratch s;
  const std::size_t mesh_faces = mesh.triangles.size();
  s.faces.resize(mesh_faces);
  s.alive.assign(mesh_faces, 1);
  s.face_of.assign(n, kNone);
  for (std::uint32_t f = 0; f < mesh_faces; ++f) {
    s.faces[f] = {mesh.triangles[f], mesh.across[f]};
    for (const std::uint32_t u : mesh.triangles[f]) s.face_of[u] = f;
  }
  s.id.assign(n, kNone);
  for (std::uint32_t i = 0; i < kept.size(); ++i) {
    if (kept[i] >= n || (i > 0 && kept[i] <= kept[i - 1])) return std::nullopt;
    s.id[kept[i]] = i;
  }
  Deletion deletion(mesh.directions, s);
  for (std::uint32_t v = 0; v < n; ++v) {
    if (s.id[v] == kNone && !deletion.remove(v)) return std::nullopt;
  }
  HullTriangles triangles;
  triangles.reserve(2 * kept.size() - 4);
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    if (!s.alive[f]) continue;
    const auto& v = s.faces[f].v;
    triangles.push_back({s.id[v[0]], s.id[v[1]], s.id[v[2]]});
  }
  canonicalOrder(triangles);
  if (!isClosedConvexHull(points, triangles, kHullTolerance)) return std::nullopt;
  return triangles;
}

}  // namespace skelgraph::detail
