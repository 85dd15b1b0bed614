// Reading a map and setting it up for building: what prepareMap does, for files and points.

#include "skelgraph/map_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace skelgraph {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Outliers, height layers and bounds; `map.cloud` holds the points, not empty.
void setUp(PreparedMap& map, const SkeletonParams& params, const MapSetupOptions& setup) {
  if (setup.remove_outliers) {
    const std::size_t before = map.cloud.size();
    map.cloud = removeOutliers(map.cloud);
    map.outliers_removed = before - map.cloud.size();
  }
  map.layers = detectFloorCeiling(map.cloud);
  map.suggested_bounds = suggestBounds(map.cloud, map.layers, params.resolution);
}

}  // namespace

LoadOptions loadOptionsFor(const SkeletonParams& params, const MapSetupOptions& setup) {
  LoadOptions load;
  load.resolution = std::min(params.resolution, 0.5 * params.search_margin);
  load.unknown = setup.unknown;
  load.unknown_gap_volume = setup.unknown_gap_volume;
  load.memory_limit_bytes = setup.memory_limit_bytes;
  return load;
}

PreparedMap prepareMap(const std::string& path, const SkeletonParams& params,
                       const MapSetupOptions& setup) {
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  PreparedMap map;
  map.name = path;
  map.cloud = loadMap(path, loadOptionsFor(params, setup), &map.report);
  setUp(map, params, setup);
  map.load_s = secondsSince(t0);
  return map;
}

PreparedMap prepareMap(PointCloud cloud, const SkeletonParams& params, const MapSetupOptions& setup,
                       const std::string& name) {
  params.validate();
  if (cloud.empty())
    throw std::invalid_argument((name.empty() ? "" : name + ": ") + "the map has no points");
  const auto t0 = std::chrono::steady_clock::now();
  PreparedMap map;
  map.name = name;
  map.report.points_read = cloud.size();
  map.cloud = std::move(cloud);
  setUp(map, params, setup);
  map.load_s = secondsSince(t0);
  return map;
}

}  // namespace skelgraph
