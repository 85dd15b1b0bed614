#pragma once
// Convex free-space corridors around the skeleton's nodes, for trajectory optimizers: for
// each node a convex polytope {x : A x <= b} that holds the node's centre and no obstacle
// point, built as safe-flight-corridor tools do (one separating half-space per nearby
// obstacle point). The star-shaped polyhedra of the skeleton are not convex; these are.

#include "skelgraph/graph.hpp"
#include "skelgraph/memory_limit.hpp"
#include "skelgraph/types.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph {

/// A convex polytope {x : A x <= b}; each row of A is a unit outward normal.
struct ConvexCorridor {
  std::uint32_t vertex_id = 0;  ///< the node's id in the graph
  Vec3 center = Vec3::Zero();
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> A;
  Eigen::VectorXd b;
  /// The first rows separate obstacle points (each plane passes through its point); the
  /// last 6 are the box (bounds and radius cap): +x, -x, +y, -y, +z, -z.
  std::size_t obstacle_planes = 0;
};

struct CorridorOptions {
  /// m: the polytope lies within this distance of its centre. Every cloud point closer than
  /// this is considered; the cap is the cube of half-width radius_m / sqrt(3) about the
  /// centre (widened to the node's clearance where that is larger, so the clearance ball
  /// always fits). 0: the graph's max_ray_length parameter (4.5 m without one).
  double radius_m = 0;
  /// Clip to these bounds; default: the graph's meta.bounds when valid.
  std::optional<Aabb> bounds;
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;
};

/// Builds corridors around any centre in one cloud (the k-d tree is built once).
class CorridorBuilder {
 public:
  /// Indexes `cloud` (k-d tree, nanoflann); throws MemoryLimitError if the index would
  /// exceed memory_limit_bytes. The cloud must outlive the builder.
  explicit CorridorBuilder(const PointCloud& cloud,
                           std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes);
  ~CorridorBuilder();
  CorridorBuilder(CorridorBuilder&&) noexcept;
  CorridorBuilder& operator=(CorridorBuilder&&) noexcept;

  /// The polytope about `center`: start from the box (cap of half-width max(radius /
  /// sqrt(3), min_half_width), clipped to `bounds` if given); then repeatedly take the
  /// nearest cloud point still inside, add the plane through it whose normal points from
  /// the centre to the point, and so drop every point beyond that plane. Throws
  /// std::invalid_argument when the centre is an obstacle point or radius is not positive.
  ConvexCorridor build(const Vec3& center, double radius_m, const std::optional<Aabb>& bounds,
                       double min_half_width = 0) const;

 private:
  struct Index;
  std::unique_ptr<Index> index_;
};

/// One corridor per node (kind Node) of `graph`, in id order.
std::vector<ConvexCorridor> convexCorridors(const PointCloud& cloud, const SkeletonGraph& graph,
                                            const CorridorOptions& options = {});

/// The radius convexCorridors() uses for `graph` with options.radius_m = 0.
double defaultCorridorRadius(const SkeletonGraph& graph);

/// {"corridors": [{"id": .., "center": [x, y, z], "A": [[a, b, c], ..], "b": [..]}, ..]},
/// one corridor per line, numbers in shortest round-trip form.
std::string corridorsToJson(const std::vector<ConvexCorridor>& corridors);

/// corridorsToJson() written atomically.
void saveCorridors(const std::vector<ConvexCorridor>& corridors, const std::string& path);

}  // namespace skelgraph
