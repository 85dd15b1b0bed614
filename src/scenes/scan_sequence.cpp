#include "skelgraph/scan_sequence.hpp"

#include "skelgraph/kdtree_map.hpp"

#include "map/cloud_kdtree.hpp"
#include "scenes/scene_rng.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace skelgraph {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kHeadings = 16;
// Elevations of the candidate directions: level first, then up and down a storey's stairs.
constexpr double kElevations[] = {0.0, 35.0, -35.0};

bool clearSegment(const KdTreeMap& map, const Aabb& inner, const Vec3& from, const Vec3& dir,
                  double length, double clearance) {
  const Vec3 to = from + length * dir;
  if (!inner.contains(to)) return false;
  return !map.castSphere(from, dir, length, clearance, 0.01 * clearance).has_value();
}

PointCloud visiblePoints(const PointCloud& cloud, const detail::CloudKdTree& tree,
                         const KdTreeMap& map, const Vec3& sensor, double range, double spacing) {
  const float query[3] = {float(sensor.x()), float(sensor.y()), float(sensor.z())};
  std::vector<std::pair<std::uint32_t, float>> found;
  tree.radiusSearch(query, float(range * range), found, nanoflann::SearchParams(32, 0, false));
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  const double radius = 0.5 * spacing;
  PointCloud seen;
  for (const auto& item : found) {
    const Vec3 p = cloud.points[item.first].cast<double>();
    const double d = (p - sensor).norm();
    if (d < 1e-6) continue;
    const Vec3 dir = (p - sensor) / d;
    // The point's own neighbours on the surface touch the line near its end.
    const auto contact = map.castSphere(sensor, dir, d, radius, 0.1 * radius);
    if (!contact || contact->t >= d - 4 * radius) seen.points.push_back(cloud.points[item.first]);
  }
  return seen;
}

}  // namespace

std::vector<Scan> simulateScans(const Scene& scene, const ScanOptions& options,
                                double point_spacing) {
  if (scene.cloud.empty()) throw std::invalid_argument("the scene has no points to scan");
  if (!(options.sensor_range > 0) || !std::isfinite(options.sensor_range))
    throw std::invalid_argument("sensor_range must be a positive number of metres");
  if (options.step < 0 || !std::isfinite(options.step))
    throw std::invalid_argument("step must be a number of metres, at least 0");
  if (!(options.clearance > 0) || !std::isfinite(options.clearance))
    throw std::invalid_argument("clearance must be a positive number of metres");
  if (!(point_spacing > 0)) throw std::invalid_argument("point_spacing must be positive");

  const KdTreeMap map(scene.cloud);
  detail::CloudAdaptor adaptor{&scene.cloud};
  detail::CloudKdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const double step = options.step > 0 ? options.step : options.sensor_range / 5;
  Aabb inner = scene.bounds;
  inner.min.array() += options.clearance;
  inner.max.array() -= options.clearance;

  scenes_detail::SceneRng rng(options.seed);
  std::vector<Vec3> visited{scene.start};
  std::vector<std::size_t> path{0};  // indices into visited: the way back
  Vec3 heading = Vec3::UnitX();
  std::vector<Scan> scans;
  scans.reserve(options.scans);
  for (std::size_t k = 0; k < options.scans; ++k) {
    const Vec3 at = visited[path.back()];
    scans.push_back(
        {at, visiblePoints(scene.cloud, tree, map, at, options.sensor_range, point_spacing)});
    if (k + 1 == options.scans) break;
    const double offset = rng.uniform(0, 2 * kPi / kHeadings);
    double best_score = -std::numeric_limits<double>::infinity();
    Vec3 best_dir = Vec3::Zero();
    for (double elevation : kElevations) {
      const double e = elevation * kPi / 180;
      for (int h = 0; h < kHeadings; ++h) {
        const double a = offset + 2 * kPi * h / kHeadings;
        const Vec3 dir(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
        if (!clearSegment(map, inner, at, dir, step, options.clearance)) continue;
        const Vec3 to = at + step * dir;
        double novelty = std::numeric_limits<double>::infinity();
        for (const Vec3& v : visited) novelty = std::min(novelty, (to - v).norm());
        const double score = std::min(novelty, 2 * step) + 0.25 * step * dir.dot(heading);
        if (score > best_score) {
          best_score = score;
          best_dir = dir;
        }
      }
    }
    // Nothing new within reach (or nothing clear): back one position along the way.
    if (best_score < 0.5 * step && path.size() > 1) {
      path.pop_back();
      continue;
    }
    if (best_dir.isZero()) continue;
    heading = best_dir;
    visited.push_back(at + step * best_dir);
    path.push_back(visited.size() - 1);
  }
  return scans;
}

}  // namespace skelgraph
