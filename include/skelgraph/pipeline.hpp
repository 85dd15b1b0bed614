#pragma once
// One call for the common case (like small_gicp's registration helper): a point cloud in,
// a skeleton graph out, with bounds and start chosen automatically when not given.

#include "skelgraph/map_setup.hpp"
#include "skelgraph/skeleton.hpp"

#include <optional>
#include <string>

namespace skelgraph {

struct PipelineOptions {
  std::optional<Aabb> bounds;  ///< default: the cloud's bounding box
  std::optional<Vec3> start;   ///< default: findStart()
  std::string map_name;        ///< recorded in the graph's meta.map
  std::string backend;         ///< recorded in the graph's meta.backend (buildFromCloud: kdtree)
  BuildOptions build;
};

/// A ground robot's parameters (floor checks on, no artificial floor) on a map without
/// ground (groundCoverage below one fifth, under the canopy if there is one): the floor checks
/// would find no floor anywhere, or only on the canopy, so the artificial floor at the bottom of
/// the bounds is turned on. Returns the line that says so, nullopt when nothing changed.
/// `layers`: the cloud's detectFloorCeiling(), where the caller has it already (its canopy
/// is read; nullptr: computed here when needed).
std::optional<std::string> addFloorWhereNoGround(SkeletonParams& params, const PointCloud& cloud,
                                                 const FloorCeiling* layers = nullptr);

/// Indexes the cloud (k-d tree), picks bounds and start if needed, adds the artificial floor
/// a map without ground needs (addFloorWhereNoGround, its line in BuildResult::notes),
/// builds the skeleton.
/// meta.timings_s gets "index", "start_search", "expansion" and "total" (seconds).
/// Throws std::invalid_argument for an empty cloud, invalid params or bounds, or when no
/// free start point exists.
BuildResult buildFromCloud(const PointCloud& cloud, const SkeletonParams& params,
                           const PipelineOptions& options = {});

/// The same on any distance backend: `map_extent` is the map's bounding box (the default
/// bounds). meta.timings_s gets "start_search", "expansion" and "total". Throws
/// std::invalid_argument for invalid params or bounds, or when no free start point exists.
BuildResult buildFromMap(const DistanceMap& map, const Aabb& map_extent,
                         const SkeletonParams& params, const PipelineOptions& options = {});

}  // namespace skelgraph
