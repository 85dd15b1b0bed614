#include "built_graph.hpp"

#include "skelgraph/graph_formats.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/online_skeleton.hpp"
#include "skelgraph/planner.hpp"

#include <chrono>
#include <stdexcept>

#include <mutex>
#include <utility>

namespace skelgraph::ros_node {

struct BuiltGraph::Impl {
  MapBuildResult build;
  std::unique_ptr<GraphPlanner> planner;  ///< over build.graph and build.backend's map
  /// GraphPlanner reuses its buffers across queries, so queries take turns.
  std::mutex planner_mutex;
};

namespace {

MapBuildOptions buildOptions(const BuildSettings& settings) {
  MapBuildOptions options;
  options.setup.memory_limit_bytes = settings.memory_limit_bytes;
  options.bounds = settings.bounds;
  options.start = settings.start;
  options.build.threads = settings.threads;
  return options;
}

// The planner is set up here (clearance field, distance table), on the building thread, so
// that the first query after a swap does not pay for it.
std::shared_ptr<BuiltGraph> withPlanner(MapBuildResult build, const BuildSettings& settings) {
  auto impl = std::make_unique<BuiltGraph::Impl>();
  impl->build = std::move(build);
  GraphPlannerOptions options;
  options.margin = settings.margin;
  options.clearance_weight = settings.clearance_weight;
  options.shortcut = settings.shortcut;
  options.memory_limit_bytes = settings.memory_limit_bytes;
  // After the move: the planner keeps references to the graph and the map where they now
  // live (the map behind its unique_ptr never moves).
  impl->planner =
      std::make_unique<GraphPlanner>(impl->build.graph, *impl->build.backend.map, options);
  return std::make_shared<BuiltGraph>(std::move(impl));
}

}  // namespace

BuiltGraph::BuiltGraph(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BuiltGraph::~BuiltGraph() = default;

const SkeletonGraph& BuiltGraph::graph() const {
  return impl_->build.graph;
}
std::size_t BuiltGraph::mapPoints() const {
  return impl_->build.map.cloud.size();
}
const std::vector<std::string>& BuiltGraph::notes() const {
  return impl_->build.notes;
}

PlanAnswer BuiltGraph::plan(const Vec3& start, const Vec3& goal) {
  PlanResult result;
  {
    const std::lock_guard<std::mutex> turn(impl_->planner_mutex);
    result = impl_->planner->plan(start, goal);
  }
  PlanAnswer answer;
  answer.found = result.found;
  answer.waypoints = std::move(result.waypoints);
  answer.length_m = result.length_m;
  answer.time_us = result.time_us;
  if (!result.found) answer.reason = toString(result.reason);
  answer.message = std::move(result.message);
  return answer;
}

void BuiltGraph::save(const std::string& path) const {
  saveGraphAs(impl_->build.graph, path, chooseGraphFormat(path));
}

std::shared_ptr<BuiltGraph> buildGraphFromFile(const std::string& path,
                                               const BuildSettings& settings) {
  return withPlanner(buildFromFile(path, settings.params, buildOptions(settings)), settings);
}

std::shared_ptr<BuiltGraph> buildGraphFromPoints(PointCloud cloud, const BuildSettings& settings,
                                                 const std::string& name) {
  return withPlanner(
      buildFromPoints(std::move(cloud), settings.params, buildOptions(settings), name), settings);
}

struct OnlineGraphBuilder::Impl {
  BuildSettings settings;
  OnlineSkeleton online;
  bool local;
};

void checkOnlineEngine(const std::string& name) {
  parseOnlineEngine(name);
}

OnlineGraphBuilder::OnlineGraphBuilder(const BuildSettings& settings,
                                       const OnlineSettings& online) {
  if (!settings.bounds) {
    throw std::invalid_argument("the online skeleton needs the area the map will cover (~bounds)");
  }
  OnlineOptions options;
  options.engine = parseOnlineEngine(online.engine);
  options.tile_size = online.tile_size;
  options.voxel_size = online.voxel_size;
  options.setThreads(settings.threads);
  options.build.memory_limit_bytes = settings.memory_limit_bytes;
  impl_ = std::make_unique<Impl>(Impl{settings,
                                      OnlineSkeleton(settings.params, *settings.bounds, options),
                                      options.engine == OnlineEngine::Local});
}

OnlineGraphBuilder::~OnlineGraphBuilder() = default;

bool OnlineGraphBuilder::local() const {
  return impl_->local;
}

std::shared_ptr<BuiltGraph> OnlineGraphBuilder::addFile(const std::string& path) {
  MapSetupOptions setup;
  setup.memory_limit_bytes = impl_->settings.memory_limit_bytes;
  return add(loadMap(path, loadOptionsFor(impl_->settings.params, setup)), path);
}

std::shared_ptr<BuiltGraph> OnlineGraphBuilder::add(const PointCloud& increment,
                                                    const std::string& name) {
  const OnlineUpdate update = impl_->online.addPoints(increment);
  MapBuildResult build;
  build.graph = impl_->online.graph();
  build.graph.meta.map = name;
  build.map.cloud = impl_->online.cloud();
  // The plans' map: a snapshot of the map as it is now, which the next update does not touch.
  build.backend.name = "kdtree";
  build.backend.map = std::make_unique<KdTreeMap>(build.map.cloud);
  build.notes.push_back("online update: +" + std::to_string(update.points_added) + " points, " +
                        (impl_->local ? std::string("local engine")
                                      : std::to_string(update.tiles_rebuilt) + " of " +
                                            std::to_string(update.tiles) + " tiles rebuilt"));
  return withPlanner(std::move(build), impl_->settings);
}

}  // namespace skelgraph::ros_node
