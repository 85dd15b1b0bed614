#include "skelgraph/pipeline.hpp"

#include "map/occupancy_grid.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <chrono>
#include <sstream>
#include <stdexcept>

namespace skelgraph {

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

BuildResult buildFromMap(const DistanceMap& map, const Aabb& map_extent,
                         const SkeletonParams& params, const PipelineOptions& options) {
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const Aabb bounds = options.bounds ? *options.bounds : map_extent;
  if (!bounds.isValid()) {
    throw std::invalid_argument(
        "bounds are empty or inverted (a flat map needs explicit bounds with some height)");
  }
  // The re-seeding grid is allocated at the end of the build: refuse it now rather than
  // after the growth has run.
  if (params.reseed_spacing > 0) {
    plan::OccupancyGrid::checkMemory("re-seeding grid", bounds, params.search_margin,
                                     BuildOptions::kReseedBytesPerCell,
                                     options.build.memory_limit_bytes);
  }
  std::optional<Vec3> start = options.start;
  if (!start) start = findStart(map, bounds, params);
  if (!start) {
    std::ostringstream s;
    s << "no free start point found: no point of the bounds has clearance above search_margin "
      << params.search_margin << " m" << (params.floor_check ? " with a floor below it" : "")
      << "; give one with a start position";
    throw std::invalid_argument(s.str());
  }
  const double start_s = since(t0);

  BuildResult result = buildSkeleton(map, bounds, *start, params, options.build);
  auto& timings = result.graph.meta.timings_s;
  timings.insert(timings.begin(), {"start_search", start_s});
  timings.emplace_back("total", since(t0));
  result.graph.meta.map = options.map_name;
  result.graph.meta.backend = options.backend;
  return result;
}

BuildResult buildFromCloud(const PointCloud& cloud, const SkeletonParams& params,
                           const PipelineOptions& options) {
  params.validate();
  if (cloud.empty()) throw std::invalid_argument("the map has no points");
  const auto t0 = std::chrono::steady_clock::now();
  const Aabb extent = boundingBox(cloud);
  if (!options.bounds && !extent.isValid()) {
    throw std::invalid_argument(
        "bounds are empty or inverted (a flat map needs explicit bounds with some height)");
  }
  const KdTreeMap map(cloud);
  const double index_s = since(t0);
  PipelineOptions with_backend = options;
  if (with_backend.backend.empty()) with_backend.backend = "kdtree";
  BuildResult result = buildFromMap(map, extent, params, with_backend);
  auto& timings = result.graph.meta.timings_s;
  timings.insert(timings.begin(), {"index", index_s});
  timings.back().second += index_s;  // "total" includes the index
  return result;
}

}  // namespace skelgraph
