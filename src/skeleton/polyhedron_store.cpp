#include "skeleton/polyhedron_store.hpp"

#include "skeleton/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace skelgraph::detail {

void Polyhedron::finalize() {
  normals.clear();
  normals.reserve(facets.size());
  inner_radius = std::numeric_limits<double>::infinity();
  outer_radius = 0;
  box_min = box_max = center;
  for (const Vec3& v : vertices) {
    outer_radius = std::max(outer_radius, (v - center).norm());
    box_min = box_min.cwiseMin(v);
    box_max = box_max.cwiseMax(v);
  }
  for (const auto& f : facets) {
    const Vec3& a = vertices[f[0]];
    Vec3 n = (vertices[f[1]] - a).cross(vertices[f[2]] - a);
    const double len = n.norm();
    n = len > 0 ? Vec3(n / len) : Vec3((a - center).normalized());
    // Inside test: the centre must be behind every facet.
    if (n.dot(a - center) < 0) n = -n;
    normals.push_back(n);
    inner_radius = std::min(inner_radius, n.dot(a - center));
  }
  inner_radius = std::max(0.0, inner_radius);
  int positive = 0, negative = 0;
  for (const auto& f : facets) {
    const double orient =
        (vertices[f[0]] - center).cross(vertices[f[1]] - center).dot(vertices[f[2]] - center);
    positive += orient > 0 ? 1 : 0;
    negative += orient < 0 ? 1 : 0;
  }
  cones_tile =
      !facets.empty() && (positive == int(facets.size()) || negative == int(facets.size()));
  // Cones that do not tile leave the centre outside the facets: no ball about it is inside.
  if (!cones_tile) inner_radius = 0;
  across = facetsAcrossEdges(facets);
  // A walk from facet 0 crosses about the square root of the facets; from a facet in the
  // direction's own cube-map cell, a few. Where the cones tile, the walk ends at the facet
  // whose cone holds the direction from any start (on an edge between two, either: the inside
  // test and crossing() answer alike for both, and fall back to every facet if a walk fails).
  start_facet.fill(0);
  std::array<bool, std::tuple_size_v<decltype(start_facet)>> taken{};
  for (std::uint32_t f = 0; f < facets.size(); ++f) {
    const Vec3 centroid =
        (vertices[facets[f][0]] + vertices[facets[f][1]] + vertices[facets[f][2]]) / 3.0;
    const Vec3 dir = centroid - center;
    if (dir.squaredNorm() == 0) continue;
    const std::size_t cell = startCell(dir);
    if (!taken[cell]) start_facet[cell] = f;
    taken[cell] = true;
  }
}

std::size_t Polyhedron::startCell(const Vec3& dir) {
  const Vec3 mag = dir.cwiseAbs();
  int axis = 0;
  if (mag[1] > mag[axis]) axis = 1;
  if (mag[2] > mag[axis]) axis = 2;
  if (!(mag[axis] > 0)) return 0;  // a zero or not-a-number direction: any cell will do
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const auto bin = [&](int k) {
    // dir[k] / mag[axis] in [-1, 1] -> 0 .. kStartCells - 1
    const int b = int((dir[k] / mag[axis] + 1.0) * 0.5 * kStartCells);
    return std::clamp(b, 0, kStartCells - 1);
  };
  const int face = 2 * axis + (dir[axis] < 0 ? 1 : 0);
  return std::size_t((face * kStartCells + bin(u)) * kStartCells + bin(v));
}

std::vector<std::array<std::uint32_t, 3>> facetsAcrossEdges(
    const std::vector<std::array<std::uint32_t, 3>>& facets) {
  constexpr std::uint32_t kNoFacet = Polyhedron::kNoFacet;
  std::vector<std::array<std::uint32_t, 3>> across(facets.size(), {kNoFacet, kNoFacet, kNoFacet});
  // A closed, consistently oriented mesh (what the hull gives): the facet across a -> b
  // holds b -> a, found in a table of directed edges.
  std::uint32_t n = 0;
  for (const auto& t : facets) n = std::max({n, t[0] + 1, t[1] + 1, t[2] + 1});
  if (n <= 256) {
    constexpr std::uint32_t kMany = 0xfffffffeu;
    thread_local std::vector<std::uint32_t> owner;
    owner.assign(std::size_t(n) * n, kNoFacet);
    for (std::uint32_t f = 0; f < facets.size(); ++f) {
      for (std::size_t e = 0; e < 3; ++e) {
        std::uint32_t& o = owner[facets[f][e] * n + facets[f][(e + 1) % 3]];
        o = o == kNoFacet ? f : kMany;
      }
    }
    bool closed = true;
    for (std::uint32_t f = 0; f < facets.size() && closed; ++f) {
      for (std::size_t e = 0; e < 3; ++e) {
        const std::uint32_t g = owner[facets[f][(e + 1) % 3] * n + facets[f][e]];
        closed = closed && g != kNoFacet && g != kMany && g != f;
        across[f][e] = g;
      }
    }
    if (closed) return across;
    across.assign(facets.size(), {kNoFacet, kNoFacet, kNoFacet});
  }
  // Otherwise the undirected edges sorted, so the facets of an edge are adjacent; an edge of
  // exactly two facets joins them, any other stays without a neighbour.
  struct EdgeUse {
    std::uint32_t lo, hi, facet, edge;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * facets.size());
  for (std::uint32_t f = 0; f < facets.size(); ++f) {
    for (std::uint32_t e = 0; e < 3; ++e) {
      const std::uint32_t a = facets[f][e], b = facets[f][(e + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), f, e});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.lo, x.hi, x.facet) < std::tie(y.lo, y.hi, y.facet);
  });
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i == 2) {
      across[uses[i].facet][uses[i].edge] = uses[i + 1].facet;
      across[uses[i + 1].facet][uses[i + 1].edge] = uses[i].facet;
    }
    i = j;
  }
  return across;
}

std::uint32_t Polyhedron::facetToward(const Vec3& dir) const {
  if (facets.empty()) return kNoFacet;
  std::uint32_t f = start_facet[startCell(dir)];
  // A walk on a triangulated sphere crosses each facet at most once when it converges;
  // more steps than facets means it does not.
  for (std::size_t step = 0; step <= facets.size(); ++step) {
    const auto& t = facets[f];
    const Vec3 a = vertices[t[0]] - center, b = vertices[t[1]] - center,
               c = vertices[t[2]] - center;
    // Orientation of the facet's cone: dir is inside when it is on the same side of each of
    // the three planes (center, corner, next corner) as the opposite corner.
    const double orient = a.cross(b).dot(c);
    if (orient == 0) return kNoFacet;
    const Vec3* corner[3] = {&a, &b, &c};
    int leave = -1;
    for (int e = 0; e < 3 && leave < 0; ++e) {
      const double side = corner[e]->cross(*corner[(e + 1) % 3]).dot(dir);
      if (orient > 0 ? side < 0 : side > 0) leave = e;
    }
    if (leave < 0) return f;
    f = across[f][std::size_t(leave)];
    if (f == kNoFacet) return kNoFacet;
  }
  return kNoFacet;
}

std::optional<double> Polyhedron::crossing(const Vec3& dir) const {
  std::optional<double> best;
  const auto consider = [&](std::uint32_t f) {
    const auto& t = facets[f];
    if (const auto s = rayTriangle(center, dir, vertices[t[0]], vertices[t[1]], vertices[t[2]],
                                   outer_radius + 1)) {
      best = best ? std::min(*best, *s) : *s;
    }
  };
  if (const std::uint32_t found = cones_tile ? facetToward(dir) : kNoFacet; found != kNoFacet) {
    // The facets around each corner of `found`: across the edge into the corner, again and
    // again, until the walk is back at `found` (a closed mesh).
    std::array<std::uint32_t, 48> ring;
    std::size_t size = 0;
    bool closed = true;
    for (std::size_t c = 0; c < 3 && closed; ++c) {
      const std::uint32_t corner = facets[found][c];
      std::uint32_t f = found, at = std::uint32_t(c);
      do {
        if (size == ring.size()) {
          closed = false;
          break;
        }
        ring[size++] = f;
        f = across[f][(at + 2) % 3];  // across the edge from the corner before into it
        if (f == kNoFacet) {
          closed = false;
          break;
        }
        at = 0;
        while (at < 3 && facets[f][at] != corner) ++at;
        if (at == 3) closed = false;
      } while (closed && f != found);
    }
    if (closed) {
      std::sort(ring.begin(), ring.begin() + std::ptrdiff_t(size));
      for (std::size_t k = 0; k < size; ++k)
        if (k == 0 || ring[k] != ring[k - 1]) consider(ring[k]);
      return best;
    }
  }
  for (std::uint32_t f = 0; f < facets.size(); ++f) consider(f);
  return best;
}

bool Polyhedron::contains(const Vec3& p) const {
  const Vec3 u = p - center;
  const double dist = u.norm();
  if (dist < inner_radius) return true;
  if (dist > outer_radius || (p.array() < box_min.array()).any() ||
      (p.array() > box_max.array()).any())
    return false;
  const Vec3 dir = u / dist;
  // Where the cones tile, the facet the walk finds is the one facet the ray from center
  // crosses; when the walk fails or the ray slips past that facet's edge (rounding), or
  // the cones overlap, every facet is tried in order.
  if (const std::uint32_t f = cones_tile ? facetToward(dir) : kNoFacet; f != kNoFacet) {
    const auto& t = facets[f];
    if (auto hit = rayTriangle(center, dir, vertices[t[0]], vertices[t[1]], vertices[t[2]],
                               outer_radius + 1.0)) {
      return dist < *hit;
    }
  }
  for (const auto& f : facets) {
    if (auto t = rayTriangle(center, dir, vertices[f[0]], vertices[f[1]], vertices[f[2]],
                             outer_radius + 1.0)) {
      return dist < *t;
    }
  }
  return false;  // direction slipped between facets (numerically): treat as outside
}

PolyhedronStore::PolyhedronStore(double cell_size, const std::optional<Aabb>& region)
    : cell_size_(cell_size),
      triangle_cells_(cell_size, region),
      polyhedron_cells_(cell_size, region) {
  // Room for the triangles of a mid-sized build (the 60 m maze has 38 k): growing from
  // empty copied them five times over, a quarter of adding polyhedra. Only the pages a
  // build writes are ever touched, so a small build costs no more memory.
  triangles_.reserve(std::size_t(1) << 16);
  triangle_cells_.reserve(std::size_t(1) << 18);  // those triangles in ~4 cells each
}

std::array<int, 3> PolyhedronStore::cellOf(const Vec3& p) const {
  return {int(std::floor(p.x() / cell_size_)), int(std::floor(p.y() / cell_size_)),
          int(std::floor(p.z() / cell_size_))};
}

std::uint32_t PolyhedronStore::add(Polyhedron polyhedron) {
  const auto id = std::uint32_t(polyhedra_.size());
  Vec3 lo = polyhedron.vertices.front(), hi = lo;
  for (const auto& f : polyhedron.facets) {
    const Vec3& a = polyhedron.vertices[f[0]];
    const Vec3& b = polyhedron.vertices[f[1]];
    const Vec3& c = polyhedron.vertices[f[2]];
    const Vec3 tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
    lo = lo.cwiseMin(tlo);
    hi = hi.cwiseMax(thi);
    const auto tri = std::uint32_t(triangles_.size());
    triangles_.push_back({a, b, c, id});
    const auto c0 = cellOf(tlo), c1 = cellOf(thi);
    for (int x = c0[0]; x <= c1[0]; ++x)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int z = c0[2]; z <= c1[2]; ++z) triangle_cells_.append(x, y, z, tri);
  }
  // Registered for near() wherever contains() can say inside: the hull of the vertices and
  // the centre (a point inside lies between the centre and a facet). When the facets' cones
  // do not tile (all vertices to one side of the centre) the centre lies outside the
  // vertices' box, and near() missed points there.
  lo = lo.cwiseMin(polyhedron.center);
  hi = hi.cwiseMax(polyhedron.center);
  const auto c0 = cellOf(lo), c1 = cellOf(hi);
  for (int x = c0[0]; x <= c1[0]; ++x)
    for (int y = c0[1]; y <= c1[1]; ++y)
      for (int z = c0[2]; z <= c1[2]; ++z) polyhedron_cells_.append(x, y, z, id);
  polyhedra_.push_back(std::move(polyhedron));
  if (any_removed_) removed_.push_back(0);
  return id;
}

std::optional<PolyhedronRayHit> PolyhedronStore::castRay(const Vec3& origin, const Vec3& dir,
                                                         double max_length,
                                                         RayScratch& scratch) const {
  if (triangles_.empty()) return std::nullopt;
  RayWalk walk = startRay(origin, dir, max_length, scratch);
  walkTo(walk, max_length, scratch);
  return walk.hitWithin(max_length);
}

PolyhedronStore::RayWalk PolyhedronStore::startRay(const Vec3& origin, const Vec3& dir,
                                                   double max_length, RayScratch& scratch) const {
  RayWalk w;
  w.origin_ = origin;
  w.dir_ = dir;
  w.max_length_ = max_length;
  w.t_enter_ = 0;
  w.best_.reset();
  w.stamp_ = 0;
  w.cell_ = w.step_ = {0, 0, 0};
  w.t_max_ = w.t_delta_ = Vec3::Zero();
  w.walked_out_ = triangles_.empty();
  if (w.walked_out_) return w;
  if (scratch.visit_stamp.size() < triangles_.size())
    scratch.visit_stamp.resize(triangles_.size(), 0);
  w.stamp_ = ++scratch.stamp;
  // 3D DDA (Amanatides & Woo) over the cells the ray passes.
  w.cell_ = cellOf(origin);
  for (int k = 0; k < 3; ++k) {
    const auto a = std::size_t(k);
    if (dir[k] > 0) {
      w.step_[a] = 1;
      w.t_max_[k] = ((w.cell_[a] + 1) * cell_size_ - origin[k]) / dir[k];
      w.t_delta_[k] = cell_size_ / dir[k];
    } else if (dir[k] < 0) {
      w.step_[a] = -1;
      w.t_max_[k] = (w.cell_[a] * cell_size_ - origin[k]) / dir[k];
      w.t_delta_[k] = -cell_size_ / dir[k];
    } else {
      w.step_[a] = 0;
      w.t_max_[k] = w.t_delta_[k] = std::numeric_limits<double>::infinity();
    }
  }
  return w;
}

void PolyhedronStore::walkTo(RayWalk& w, double reach, RayScratch& scratch) const {
  // Triangles are tested against the best crossing so far (at first the walk's whole
  // length), not against `reach`: a crossing found beyond this stage's reach stays the
  // least of the triangles tested, for a later stage to use.
  double best_t = w.best_ ? w.best_->length : w.max_length_;
  while (!w.walked_out_ && w.t_enter_ <= std::min(best_t, reach)) {
    if (const auto ids = triangle_cells_.find(w.cell_[0], w.cell_[1], w.cell_[2])) {
      ids->forEach([&](std::uint32_t tri) {
        if (scratch.visit_stamp[tri] == w.stamp_) return;
        scratch.visit_stamp[tri] = w.stamp_;
        const Triangle& t = triangles_[tri];
        if (removed(t.polyhedron)) return;
        if (auto hit = rayTriangle(w.origin_, w.dir_, t.a, t.b, t.c, best_t)) {
          // Ties go to the older polyhedron, so results never depend on cell order.
          if (!w.best_ || *hit < best_t || (*hit == best_t && t.polyhedron < w.best_->polyhedron)) {
            best_t = *hit;
            w.best_ = PolyhedronRayHit{*hit, t.polyhedron};
          }
        }
      });
    }
    int axis = 0;
    if (w.t_max_[1] < w.t_max_[axis]) axis = 1;
    if (w.t_max_[2] < w.t_max_[axis]) axis = 2;
    w.t_enter_ = w.t_max_[axis];
    if (w.t_enter_ > w.max_length_) {
      w.walked_out_ = true;
      break;
    }
    w.cell_[std::size_t(axis)] += w.step_[std::size_t(axis)];
    w.t_max_[axis] += w.t_delta_[axis];
  }
}

bool PolyhedronStore::near(const Vec3& p, double margin, std::uint32_t* which) const {
  const auto home = cellOf(p);
  if (const auto ids = polyhedron_cells_.find(home[0], home[1], home[2])) {
    if (ids->any([&](std::uint32_t id) {
          if (removed(id) || !polyhedra_[id].contains(p)) return false;
          if (which) *which = id;
          return true;
        }))
      return true;
  }
  // No triangle is closer than 0: near(p, 0) is the inside test alone.
  if (margin <= 0) return false;
  const auto c0 = cellOf(p - Vec3::Constant(margin)), c1 = cellOf(p + Vec3::Constant(margin));
  const double margin_sq = margin * margin;
  for (int x = c0[0]; x <= c1[0]; ++x)
    for (int y = c0[1]; y <= c1[1]; ++y)
      for (int z = c0[2]; z <= c1[2]; ++z) {
        const auto ids = triangle_cells_.find(x, y, z);
        if (ids && ids->any([&](std::uint32_t tri) {
              const Triangle& t = triangles_[tri];
              if (removed(t.polyhedron) ||
                  (closestPointOnTriangle(p, t.a, t.b, t.c) - p).squaredNorm() >= margin_sq)
                return false;
              if (which) *which = t.polyhedron;
              return true;
            })) {
          return true;
        }
      }
  return false;
}

void PolyhedronStore::remove(std::uint32_t id) {
  if (removed_.size() < polyhedra_.size()) removed_.resize(polyhedra_.size(), 0);
  removed_[id] = 1;
  any_removed_ = true;
}

std::vector<std::uint32_t> PolyhedronStore::containing(const Vec3& p) const {
  std::vector<std::uint32_t> out;
  const auto home = cellOf(p);
  if (const auto ids = polyhedron_cells_.find(home[0], home[1], home[2])) {
    ids->forEach([&](std::uint32_t id) {
      if (!removed(id) && polyhedra_[id].contains(p)) out.push_back(id);
    });
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace skelgraph::detail
