#pragma once
// The library side of the node: one complete build and its planner, behind an interface whose
// headers compile as C++17. Debian's ROS message headers (from an older gencpp) use
// std::allocator<void>::rebind, which C++20 removed, so the ROS side of the node is C++17; the
// build pipeline's and the planner's headers need C++20, so the calls into them live in
// built_graph.cpp, compiled apart (ros/CMakeLists.txt).

#include "skelgraph/graph.hpp"
#include "skelgraph/memory_limit.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/types.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph::ros_node {

/// What the CLI's `build` and `plan` options set, for the node's builds and plans.
struct BuildSettings {
  SkeletonParams params;
  std::optional<Aabb> bounds;  ///< default: the map's suggested bounds
  std::optional<Vec3> start;   ///< default: findStart()
  int threads = 1;
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;  ///< build and planner tables
  double clearance_weight = 0;   ///< GraphPlannerOptions::clearance_weight
  bool shortcut = true;          ///< string pulling
  std::optional<double> margin;  ///< default: the graph's search_margin
};

/// A plan's answer: the waypoints, or why there are none.
struct PlanAnswer {
  bool found = false;
  std::vector<Vec3> waypoints;  ///< start, ..., goal
  double length_m = 0;
  double time_us = 0;
  std::string reason;   ///< toString(PlanStatus): "start_in_obstacle", ...
  std::string message;  ///< what went wrong, for people
};

/// A finished build (graph, map, distance backend) with its planner, set up once.
class BuiltGraph {
 public:
  struct Impl;
  explicit BuiltGraph(std::unique_ptr<Impl> impl);
  ~BuiltGraph();
  BuiltGraph(const BuiltGraph&) = delete;
  BuiltGraph& operator=(const BuiltGraph&) = delete;

  /// meta: map, backend, bounds, start, params, timings ("load", "total", ...).
  const SkeletonGraph& graph() const;
  std::size_t mapPoints() const;  ///< obstacle points the graph was built on
  /// What the set-up decided on its own (an artificial floor), a line each.
  const std::vector<std::string>& notes() const;
  /// GraphPlanner::plan; queries from several threads take turns.
  PlanAnswer plan(const Vec3& start, const Vec3& goal);
  /// Writes the graph in the format of the path's extension (.json, .graphml, .ply, .obj).
  void save(const std::string& path) const;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The online skeleton's settings (~online_engine, ~online_tile_size, ~online_voxel_size).
struct OnlineSettings {
  /// As replay's --engine: "local" (one skeleton changed where the points change it) or
  /// "tiles" (the tiles the points reach rebuilt).
  std::string engine = "local";
  double tile_size = 0;      ///< m; 0: chosen from the ray length
  double voxel_size = 0.05;  ///< m
};

/// Throws std::invalid_argument (saying which names there are) unless `name` is an online
/// engine's.
void checkOnlineEngine(const std::string& name);

/// The online skeleton (OnlineSkeleton) of maps that arrive as increments: each add() takes
/// the points into the map and returns the graph so far with a planner over the map so far.
class OnlineGraphBuilder {
 public:
  /// Throws std::invalid_argument without settings.bounds, or for invalid values;
  /// MemoryLimitError for a local engine's grid beyond the memory limit.
  OnlineGraphBuilder(const BuildSettings& settings, const OnlineSettings& online);
  ~OnlineGraphBuilder();
  OnlineGraphBuilder(const OnlineGraphBuilder&) = delete;
  OnlineGraphBuilder& operator=(const OnlineGraphBuilder&) = delete;

  /// Not thread-safe: one caller (the build queue's thread). Throws MemoryLimitError from a
  /// tile's build (the points are kept; the failed tiles are tried again by the next add);
  /// the local engine's grid was checked by the constructor.
  std::shared_ptr<BuiltGraph> add(const PointCloud& increment, const std::string& name);
  /// A map file's points (read as buildGraphFromFile reads them) as an increment.
  std::shared_ptr<BuiltGraph> addFile(const std::string& path);
  /// Whether the local engine keeps the skeleton: its graph depends on how the increments
  /// are grouped into updates, the tile engine's does not.
  bool local() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// buildFromFile, what `skelgraph build MAP` does, and the planner over the result. Throws
/// as buildFromFile does (std::runtime_error, std::invalid_argument, MemoryLimitError).
std::shared_ptr<BuiltGraph> buildGraphFromFile(const std::string& path,
                                               const BuildSettings& settings);

/// buildFromPoints (the same set-up as for a file of these points) and the planner.
std::shared_ptr<BuiltGraph> buildGraphFromPoints(PointCloud cloud, const BuildSettings& settings,
                                                 const std::string& name);

}  // namespace skelgraph::ros_node
