#include "skeleton/node_rays.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace skelgraph::detail {

RayVertex castOneRay(const ObstacleField& field, const PolyhedronStore& polyhedra,
                     const Vec3& origin, const Vec3& dir, double max_length,
                     PolyhedronStore::RayScratch* scratch) {
  // The ray ends at the first obstacle hit, unless it crosses a polyhedron earlier than
  // a margin before that hit; it then ends a margin before the crossing. The obstacle ray
  // goes first: walls are usually nearer than polyhedra, and a polyhedron crossed more
  // than a margin beyond the obstacle hit cannot matter, so the polyhedron ray stops
  // there. The result is that of casting the polyhedron ray first, over the full length,
  // and the obstacle ray up to the crossing: the same first crossing and first hit, and
  // the same comparison decides.
  return finishRay(field.castRay(origin, dir, max_length), field, polyhedra, origin, dir,
                   max_length, scratch);
}

namespace {

// How far the polyhedron ray must go once the obstacle ray is known: a margin past its hit
// (rounded up, so no crossing whose backed-off point lies before the hit is cut off), or
// the whole length if it hit nothing.
double polyhedronReach(const ObstacleHit& hit, double margin, double max_length) {
  if (hit.target == HitTarget::None) return max_length;
  return std::min(max_length, (hit.length + margin) * (1 + 1e-12) + 1e-12);
}

// The vertex from the obstacle hit and the polyhedron crossing within polyhedronReach.
RayVertex rayVertex(const ObstacleHit& hit, const std::optional<PolyhedronRayHit>& poly_hit,
                    double margin, const Vec3& origin, const Vec3& dir, double max_length) {
  RayVertex v;
  const bool hit_obstacle = hit.target != HitTarget::None;
  const double limit = poly_hit ? std::max(0.0, poly_hit->length - margin) : max_length;
  if (hit_obstacle && hit.length <= limit) {
    v.black = true;
    v.target = hit.target;
    v.length = hit.length;
  } else if (poly_hit) {
    v.black = true;
    v.target = HitTarget::Polyhedron;
    v.polyhedron = poly_hit->polyhedron;
    v.length = limit;
  } else {
    v.length = max_length;
  }
  v.position = origin + v.length * dir;
  v.probe = v.position;
  return v;
}

}  // namespace

RayVertex finishRay(const ObstacleHit& hit, const ObstacleField& field,
                    const PolyhedronStore& polyhedra, const Vec3& origin, const Vec3& dir,
                    double max_length, PolyhedronStore::RayScratch* scratch) {
  const double poly_reach = polyhedronReach(hit, field.margin(), max_length);
  const auto poly_hit = scratch ? polyhedra.castRay(origin, dir, poly_reach, *scratch)
                                : polyhedra.castRay(origin, dir, poly_reach);
  return rayVertex(hit, poly_hit, field.margin(), origin, dir, max_length);
}

NodeRays castNodeRays(const ObstacleField& field, const PolyhedronStore& polyhedra,
                      const DirectionMesh& mesh, const Vec3& origin, double max_length,
                      double open_horizontal, const RayWorkers& workers) {
  NodeRays rays;
  rays.origin = origin;
  rays.vertices.resize(mesh.directions.size());
  const double margin = field.margin();
  const double near_reach = polyhedra.cellSize();
  const auto cast = [&](std::size_t begin, std::size_t end, int slot) {
    PolyhedronStore::RayScratch& scratch =
        workers.scratch ? (*workers.scratch)[std::size_t(slot)] : polyhedra.ownScratch();
    // Each ray's polyhedron walk starts with the cells within one cell size of the origin
    // (0.9 m in the maze preset; of first looks from 0 to 4.5 m on maze60, about 1 m was
    // best). A crossing found there for certain (no cell left could hold a nearer one) ends
    // the ray a margin before it unless an obstacle comes first, so the obstacle ray need
    // not go farther: a fifth of a maze's rays end at a polyhedron, on average 1.9 m before
    // the wall, and a cast spends its time near its hit (such a ray's cast takes 8 steps
    // where the full one took 18). Then the obstacle rays go as one batch (the map casts
    // several at a time), and each polyhedron walk goes on to a margin past its obstacle
    // hit. The answers are castOneRay's: a cast stopped short finds the same hit when the
    // full one's is no farther, and a walk in stages takes the same cells and triangles as
    // one walk.
    constexpr std::size_t kBatch = 128;
    std::array<PolyhedronStore::RayWalk, kBatch> walks;
    std::array<double, kBatch> reach;
    std::array<bool, kBatch> bounded;
    std::array<ObstacleHit, kBatch> hits;
    for (std::size_t first = begin; first < end; first += kBatch) {
      const std::size_t n = std::min(kBatch, end - first);
      for (std::size_t k = 0; k < n; ++k) {
        walks[k] = polyhedra.startRay(origin, mesh.directions[first + k], max_length, scratch);
        polyhedra.walkTo(walks[k], near_reach, scratch);
        const auto near = walks[k].settled();
        bounded[k] = near.has_value();
        // Rounded up: an obstacle hit at the crossing's backed-off point is still found.
        reach[k] = near ? std::max(0.0, near->length - margin) * (1 + 1e-9) + 1e-9 : max_length;
      }
      field.castRays(origin, mesh.directions.data() + first, n, reach.data(), hits.data());
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = first + k;
        const Vec3& dir = mesh.directions[i];
        RayVertex v;
        if (bounded[k] && hits[k].target == HitTarget::None) {
          // No obstacle before the crossing's backed-off point: the crossing ends the ray.
          v = rayVertex(ObstacleHit{HitTarget::None, max_length}, walks[k].settled(), margin,
                        origin, dir, max_length);
        } else {
          const double poly_reach = polyhedronReach(hits[k], margin, max_length);
          polyhedra.walkTo(walks[k], poly_reach, scratch);
          v = rayVertex(hits[k], walks[k].hitWithin(poly_reach), margin, origin, dir, max_length);
        }
        const bool on_plane = v.target == HitTarget::Floor || v.target == HitTarget::Ceiling;
        const double horizontal = v.length * std::sqrt(std::max(0.0, 1.0 - dir.z() * dir.z()));
        if (open_horizontal > 0 && on_plane && horizontal >= open_horizontal) {
          // Open passage: white, but its midpoint probe stays 3 margins off the plane (the
          // hit itself is only one margin off) so neighbouring open rays can join one region.
          v.black = false;
          v.target = HitTarget::None;
          const double back = 2 * field.margin() / std::max(std::abs(dir.z()), 1e-6);
          v.probe = origin + dir * std::max(0.0, v.length - back);
        }
        rays.vertices[i] = v;
      }
    }
  };
  if (workers.pool && workers.scratch) {
    workers.pool->run(rays.vertices.size(), cast, 8);
  } else {
    cast(0, rays.vertices.size(), 0);
  }
  for (const RayVertex& v : rays.vertices) rays.black_count += v.black ? 1 : 0;
  return rays;
}

}  // namespace skelgraph::detail
