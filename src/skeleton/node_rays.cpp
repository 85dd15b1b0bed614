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

RayVertex finishRay(const ObstacleHit& hit, const ObstacleField& field,
                    const PolyhedronStore& polyhedra, const Vec3& origin, const Vec3& dir,
                    double max_length, PolyhedronStore::RayScratch* scratch) {
  RayVertex v;
  const bool hit_obstacle = hit.target != HitTarget::None;
  // Rounded up, so no crossing whose backed-off point lies before the hit is cut off.
  const double poly_reach =
      hit_obstacle ? std::min(max_length, (hit.length + field.margin()) * (1 + 1e-12) + 1e-12)
                   : max_length;
  const auto poly_hit = scratch ? polyhedra.castRay(origin, dir, poly_reach, *scratch)
                                : polyhedra.castRay(origin, dir, poly_reach);
  const double limit = poly_hit ? std::max(0.0, poly_hit->length - field.margin()) : max_length;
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

NodeRays castNodeRays(const ObstacleField& field, const PolyhedronStore& polyhedra,
                      const DirectionMesh& mesh, const Vec3& origin, double max_length,
                      double open_horizontal, const RayWorkers& workers) {
  NodeRays rays;
  rays.origin = origin;
  rays.vertices.resize(mesh.directions.size());
  const auto cast = [&](std::size_t begin, std::size_t end, int slot) {
    PolyhedronStore::RayScratch* scratch =
        workers.scratch ? &(*workers.scratch)[std::size_t(slot)] : nullptr;
    // The obstacle rays first, as one batch (the map casts several at a time), then each
    // polyhedron ray up to its obstacle hit.
    constexpr std::size_t kBatch = 128;
    std::array<ObstacleHit, kBatch> hits;
    for (std::size_t i = begin; i < end; ++i) {
      if ((i - begin) % kBatch == 0)
        field.castRays(origin, mesh.directions.data() + i, std::min(kBatch, end - i), max_length,
                       hits.data());
      const Vec3& dir = mesh.directions[i];
      RayVertex v =
          finishRay(hits[(i - begin) % kBatch], field, polyhedra, origin, dir, max_length, scratch);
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
