// The campus: a square of lots, each an office building (rooms, corridor, doors), a
// three-storey block with ramps, a grove of trees, or open ground, on scanned ground
// between them. The buildings are the office and multistorey scenes and the groves the
// forest's, placed in their lots; the streets between the lots are at least 10 m wide.
// Ground robots (preset "outdoor"): the bounds reach the top storey, and the floor checks
// keep the graph on the ground, the floors and the ramps.

#include "scenes/scene_builders.hpp"
#include "scenes/scene_rng.hpp"
#include "scenes/surface_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace skelgraph::scenes_detail {

namespace {

constexpr double kLot = 60;  // m, side of a lot: the largest building (40 m) and a street
constexpr double kTop = 9;   // m, the multistorey block's roof
constexpr double kGroveSize = 30;

enum class LotKind { Office, Block, Grove, Open };

LotKind drawKind(SceneRng& rng) {
  const double r = rng.uniform();
  if (r < 0.35) return LotKind::Office;
  if (r < 0.45) return LotKind::Block;
  if (r < 0.70) return LotKind::Grove;
  return LotKind::Open;
}

// The scene placed with its centre at `at`; its probes come along, its start stays out.
void place(const Scene& part, const Vec3& at, Scene& into, std::vector<Aabb>& footprints,
           bool has_floor) {
  const Vec3f shift = at.cast<float>();
  into.cloud.points.reserve(into.cloud.points.size() + part.cloud.points.size());
  for (const Vec3f& p : part.cloud.points) into.cloud.points.push_back(p + shift);
  for (const Vec3& p : part.probes) into.probes.push_back(p + at);
  into.loops += part.loops;
  if (has_floor) {
    Aabb box = part.bounds;
    box.min += at;
    box.max += at;
    footprints.push_back(box);
  }
}

}  // namespace

Scene buildCampus(const SceneOptions& options) {
  SceneRng rng(options.seed);
  const double size = options.size;
  const double half = size / 2;
  const auto lots = std::max<std::size_t>(1, std::size_t(std::floor(size / kLot)));
  const double lot = size / double(lots);

  Scene scene;
  scene.preset = "outdoor";
  std::vector<Aabb> footprints;  // buildings bring their own floors
  for (std::size_t j = 0; j < lots; ++j) {
    for (std::size_t i = 0; i < lots; ++i) {
      const Vec3 centre(-half + (double(i) + 0.5) * lot, -half + (double(j) + 0.5) * lot, 0);
      SceneOptions part = options;
      part.seed = 1 + rng.index(1u << 30);
      switch (drawKind(rng)) {
        case LotKind::Office:
          part.size = std::min(40.0, lot - 12);
          if (part.size >= 12) place(buildOffice(part), centre, scene, footprints, true);
          break;
        case LotKind::Block:
          part.size = 30;
          if (lot >= 36) place(buildMultistorey(part), centre, scene, footprints, true);
          break;
        case LotKind::Grove:
          part.size = std::min(kGroveSize, lot - 10);
          part.with_floor = false;  // the campus's ground runs under the trees
          if (part.size >= 6) place(buildForest(part), centre, scene, footprints, false);
          break;
        case LotKind::Open:
          break;
      }
    }
  }
  if (options.with_floor) {
    // At the walls' spacing: the floor checks' rays slip through a coarser ground (at 0.2 m
    // the outdoor preset finds no floor), so a square kilometre holds 10^8 ground points.
    sampleParallelogram(Vec3(-half, -half, 0), Vec3(size, 0, 0), Vec3(0, size, 0),
                        options.point_spacing, scene.cloud, [&](const Vec3& p) {
                          for (const Aabb& box : footprints) {
                            if (p.x() >= box.min.x() && p.x() <= box.max.x() &&
                                p.y() >= box.min.y() && p.y() <= box.max.y())
                              return false;
                          }
                          return true;
                        });
  }
  scene.bounds.min = Vec3(-half, -half, 0);
  scene.bounds.max = Vec3(half, half, kTop);
  // A street corner: the lots' buildings keep at least 6 m from their lot's edge.
  scene.start = Vec3(-half + 1.5, -half + 1.5, 1.0);
  scene.storey_floors = {0.0};
  return scene;
}

}  // namespace skelgraph::scenes_detail
