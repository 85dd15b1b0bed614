#pragma once
// A simulated exploration of a generated scene: a range sensor driven through the free space,
// each scan keeping the scene's points it sees. The sequences feed the online skeleton's
// tests, benchmarks and `skelgraph replay` as a robot's scans would.

#include "skelgraph/scenes.hpp"
#include "skelgraph/types.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace skelgraph {

struct ScanOptions {
  std::size_t scans = 20;
  double sensor_range = 8;  ///< m, farthest point a scan keeps
  /// m, how far the sensor moves between scans; 0: a fifth of the range.
  double step = 0;
  /// m, the sensor's path keeps this far from every point of the scene.
  double clearance = 0.5;
  std::uint64_t seed = 1;
};

struct Scan {
  Vec3 sensor = Vec3::Zero();
  PointCloud cloud;  ///< the scene's points within range that the sensor sees, map frame
};

/// Drives the sensor from scene.start: each step goes `step` in the direction (of a few
/// dozen, horizontal and 35 degrees up or down, seeded) whose end is clear of the scene and
/// farthest from every earlier position, preferring straight on; where nothing new is within
/// reach it goes back one position, and where it cannot it scans from where it is again. A
/// point is seen when a sphere of half the point spacing travels the straight line to it
/// without touching the scene more than two spacings before the point (its neighbours on
/// the surface touch the line near its end). Deterministic for a seed. Throws
/// std::invalid_argument for a scene without points, or options out of range.
std::vector<Scan> simulateScans(const Scene& scene, const ScanOptions& options,
                                double point_spacing = 0.1);

}  // namespace skelgraph
