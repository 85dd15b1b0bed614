#include "skelgraph/pipeline.hpp"

#include "map/occupancy_grid.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/map_setup.hpp"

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
  // The grid of one-margin cells (the inside restriction's, the re-seeding's) is refused now
  // rather than after the growth has run.
  if (params.reseed_spacing > 0 || params.loop_stretch > 0 || params.inside_fraction > 0) {
    map_detail::OccupancyGrid::checkMemory("re-seeding grid", bounds, params.search_margin,
                                           BuildOptions::kReseedBytesPerCell,
                                           options.build.memory_limit_bytes);
  }
  BuildOptions build = options.build;
  if (!build.map_extent) build.map_extent = map_extent;
  BuildResult result = buildSkeleton(map, bounds, options.start, params, build);
  result.graph.meta.timings_s.emplace_back("total", since(t0));
  result.graph.meta.map = options.map_name;
  result.graph.meta.backend = options.backend;
  return result;
}

std::optional<std::string> addFloorWhereNoGround(SkeletonParams& params, const PointCloud& cloud,
                                                 const FloorCeiling* layers) {
  if (!params.floor_check || params.artificial_floor) return std::nullopt;
  constexpr double kLeastGround = 0.2;
  double ground = groundCoverage(cloud);
  if (ground >= kLeastGround) {
    // A canopy's underside can pass for ground: then only what lies under it counts.
    const std::optional<double> canopy = layers ? layers->canopy : detectFloorCeiling(cloud).canopy;
    if (!canopy) return std::nullopt;
    ground = groundCoverage(cloud, *canopy);
    if (ground >= kLeastGround) return std::nullopt;
  }
  params.artificial_floor = true;
  std::ostringstream s;
  s << "no ground under " << std::lround(100 * (1 - ground))
    << " % of the map: the artificial floor at the bottom of the bounds stands in for it "
       "(artificial_floor=true); set floor_check=false for free flight";
  return s.str();
}

BuildResult buildFromCloud(const PointCloud& cloud, const SkeletonParams& given_params,
                           const PipelineOptions& options) {
  given_params.validate();
  SkeletonParams params = given_params;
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
  const std::optional<std::string> floor_note = addFloorWhereNoGround(params, cloud);
  BuildResult result = buildFromMap(map, extent, params, with_backend);
  if (floor_note) result.notes.push_back(*floor_note);
  auto& timings = result.graph.meta.timings_s;
  timings.insert(timings.begin(), {"index", index_s});
  timings.back().second += index_s;  // "total" includes the index
  return result;
}

}  // namespace skelgraph
