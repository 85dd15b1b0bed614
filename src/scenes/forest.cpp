// The forest: flat ground, vertical trunks at least 2 m apart, and a crown of foliage on each
// (scattered returns in an ellipsoid around the trunk's top, 2.5 m above the ground or
// more). Open space under a canopy, with many small obstacles, for the outdoor preset.

#include "scenes/scene_builders.hpp"
#include "scenes/scene_rng.hpp"
#include "scenes/surface_sampling.hpp"

#include <cmath>
#include <vector>

namespace skelgraph::scenes_detail {

namespace {

constexpr double kDensity = 0.06;        // trunks per m^2 asked for; the 2 m gap caps it near 0.09
constexpr double kGap = 2.0;             // m, least distance between trunk surfaces
constexpr double kProbeClearance = 1.0;  // m, from a probe to the nearest trunk surface
constexpr std::size_t kProbes = 10;
constexpr double kProbeZ = 1.2;
constexpr double kBoundsTop = 3.0;
constexpr double kFoliagePerM3 = 20;  // returns per cubic metre of crown, about a lidar's

struct Trunk {
  double x, y, radius, height;
  double crown_radius, crown_half_height;  // the crown's ellipsoid, centred on the top
};

double clearance(const std::vector<Trunk>& trunks, double x, double y) {
  double best = 1e300;
  for (const Trunk& t : trunks) best = std::min(best, std::hypot(x - t.x, y - t.y) - t.radius);
  return best;
}

}  // namespace

Scene buildForest(const SceneOptions& options) {
  SceneRng rng(options.seed);
  const double half = options.size / 2;
  const auto wanted = std::size_t(std::lround(kDensity * options.size * options.size));

  // Dart throwing: keep a trunk if it clears every earlier one by kGap.
  std::vector<Trunk> trunks;
  for (std::size_t attempt = 0; trunks.size() < wanted && attempt < 50 * wanted + 100; ++attempt) {
    const double r = rng.uniform(0.15, 0.4);
    Trunk t{rng.uniform(-half + 0.5, half - 0.5),
            rng.uniform(-half + 0.5, half - 0.5),
            r,
            rng.uniform(4, 8),
            0,
            0};
    t.crown_radius = rng.uniform(1.5, 2.5);
    t.crown_half_height = rng.uniform(1.0, 1.5);
    if (clearance(trunks, t.x, t.y) >= kGap + r) trunks.push_back(t);
  }

  Scene scene;
  if (options.with_floor)
    sampleParallelogram(Vec3(-half, -half, 0), Vec3(options.size, 0, 0), Vec3(0, options.size, 0),
                        options.point_spacing, scene.cloud, [&](const Vec3& p) {
                          return clearance(trunks, p.x(), p.y()) > 0;  // not inside a trunk
                        });
  for (const Trunk& t : trunks)
    sampleCylinder(Vec3(t.x, t.y, 0), t.radius, t.height, options.point_spacing, scene.cloud);
  // Foliage: uniform in each crown's ellipsoid (rejection from its box).
  for (const Trunk& t : trunks) {
    const double volume = 4.0 / 3.0 * M_PI * t.crown_radius * t.crown_radius * t.crown_half_height;
    for (auto n = std::size_t(std::lround(kFoliagePerM3 * volume)); n > 0;) {
      const double u = rng.uniform(-1, 1), v = rng.uniform(-1, 1), w = rng.uniform(-1, 1);
      if (u * u + v * v + w * w > 1) continue;
      addPoint(scene.cloud, Vec3(t.x + u * t.crown_radius, t.y + v * t.crown_radius,
                                 t.height + w * t.crown_half_height));
      --n;
    }
  }

  // Probes (and the start, the first of them) at random places well away from the trunks.
  for (std::size_t attempt = 0; scene.probes.size() < kProbes && attempt < 10000; ++attempt) {
    const double x = rng.uniform(-half + 1, half - 1), y = rng.uniform(-half + 1, half - 1);
    if (clearance(trunks, x, y) >= kProbeClearance) scene.probes.emplace_back(x, y, kProbeZ);
  }
  scene.start = scene.probes.empty() ? Vec3(0, 0, kProbeZ) : scene.probes.front();
  scene.bounds = {Vec3(-half, -half, 0), Vec3(half, half, kBoundsTop)};
  scene.preset = "outdoor";
  // Every trunk could be circled, but these are not corridors a sparse skeleton must close:
  // loops counts designed loops only, and the forest has none.
  scene.loops = 0;
  scene.storey_floors = {0.0};
  return scene;
}

}  // namespace skelgraph::scenes_detail
