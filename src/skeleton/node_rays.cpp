#include "skeleton/node_rays.hpp"

#include <algorithm>
#include <cmath>

namespace skelgraph::detail {

RayVertex castOneRay(const ObstacleField& field, const PolyhedronStore& polyhedra,
                     const Vec3& origin, const Vec3& dir, double max_length,
                     PolyhedronStore::RayScratch* scratch) {
  RayVertex v;
  const auto poly_hit = scratch ? polyhedra.castRay(origin, dir, max_length, *scratch)
                                : polyhedra.castRay(origin, dir, max_length);
  const double limit = poly_hit ? std::max(0.0, poly_hit->length - field.margin()) : max_length;
  const ObstacleHit hit = field.castRay(origin, dir, limit);
  if (hit.target != HitTarget::None) {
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
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3& dir = mesh.directions[i];
      RayVertex v = castOneRay(field, polyhedra, origin, dir, max_length, scratch);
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
