#pragma once
// Ray sampling of one node (paper Sec. IV-C, docs/algorithm.md "Expanding one node",
// step 2): every sampled direction is cast against the obstacles and the polyhedra built so
// far; a ray that hits nothing ends in a white vertex, one that hits gives a black vertex.

#include "skeleton/directions.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skeleton/polyhedron_store.hpp"
#include "skeleton/worker_pool.hpp"

#include <vector>

namespace skelgraph::detail {

struct RayVertex {
  Vec3 position = Vec3::Zero();
  double length = 0;  ///< distance from the node's origin
  bool black = false;
  HitTarget target = HitTarget::None;
  std::uint32_t polyhedron = 0;  ///< valid when target == Polyhedron
  /// Point used by the white-region midpoint test: the ray end, or for a white vertex made
  /// from an open floor/ceiling hit, the point of the ray 3 margins off that plane.
  Vec3 probe = Vec3::Zero();
};

struct NodeRays {
  Vec3 origin = Vec3::Zero();
  std::vector<RayVertex> vertices;  ///< one per direction of the mesh
  std::size_t black_count = 0;
};

/// One ray: the nearer of the first obstacle hit and the first polyhedron crossing (backed off
/// by the margin, so new polyhedra never touch old ones).
RayVertex castOneRay(const ObstacleField& field, const PolyhedronStore& polyhedra,
                     const Vec3& origin, const Vec3& dir, double max_length,
                     PolyhedronStore::RayScratch* scratch = nullptr);

/// castOneRay from the ray's obstacle hit (ObstacleField::castRay): the polyhedron ray and
/// the comparison.
RayVertex finishRay(const ObstacleHit& hit, const ObstacleField& field,
                    const PolyhedronStore& polyhedra, const Vec3& origin, const Vec3& dir,
                    double max_length, PolyhedronStore::RayScratch* scratch = nullptr);

/// Threads for casting the rays of a node: a pool and one scratch per pool slot.
struct RayWorkers {
  WorkerPool* pool = nullptr;
  std::vector<PolyhedronStore::RayScratch>* scratch = nullptr;
};

/// All rays of a node. A floor/ceiling hit after `open_horizontal` metres of horizontal
/// travel becomes a white vertex (SkeletonParams::open_plane_hit_fraction); 0 disables it.
/// With workers, the rays are cast in parallel; the result is the same.
NodeRays castNodeRays(const ObstacleField& field, const PolyhedronStore& polyhedra,
                      const DirectionMesh& mesh, const Vec3& origin, double max_length,
                      double open_horizontal = 0, const RayWorkers& workers = {});

}  // namespace skelgraph::detail
