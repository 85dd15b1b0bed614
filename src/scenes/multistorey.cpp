// The multi-storey building: three storeys of 3 m on 0.2 m slabs, outer walls, a few interior
// walls with openings per storey, and a straight ramp from each storey to the next through a
// hole in the slab above (the paper's faults include never reaching the top storey).

#include "scenes/box_solids.hpp"
#include "scenes/scene_builders.hpp"
#include "scenes/scene_rng.hpp"
#include "scenes/surface_sampling.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace skelgraph::scenes_detail {

namespace {

constexpr int kStoreys = 3;
constexpr double kStorey = 3.0;  // m, floor to floor
constexpr double kSlab = 0.2;    // m, slab thickness (the top of a slab is the storey's floor)
constexpr double kWall = 0.2;
constexpr double kRampWidth = 2.5;
constexpr double kRampSlopeDeg = 22;  // a ramp a wheeled robot can climb
constexpr double kRailing = 1.0;      // m, height of the ramp's side wall above its surface
constexpr double kOpening = 2.0;      // m, width of the openings in interior walls
constexpr double kProbeZ = 1.2;       // above the storey's floor

struct Ramp {
  double x_low, x_high;  ///< horizontal extent
  double y0, y1;         ///< the band it occupies
  bool rises_with_x;
  double floor_z;  ///< storey it starts on
  double heightAt(double x) const {
    const double t = (x - x_low) / (x_high - x_low);
    return floor_z + kStorey * (rises_with_x ? t : 1 - t);
  }
};

// The slab at height z_top minus the rectangle of the hole [x0,x1] x [y0,y1].
void addSlabWithHole(double half, double z_top, std::uint8_t faces, const Ramp* hole,
                     std::vector<SolidBox>& boxes) {
  const double z0 = z_top - kSlab;
  if (!hole) {
    boxes.push_back({Vec3(-half, -half, z0), Vec3(half, half, z_top), faces});
    return;
  }
  boxes.push_back({Vec3(-half, -half, z0), Vec3(half, hole->y0, z_top), faces});
  boxes.push_back({Vec3(-half, hole->y1, z0), Vec3(half, half, z_top), faces});
  const std::uint8_t around = faces | kFaceXMin | kFaceXMax;  // the hole's edges
  boxes.push_back({Vec3(-half, hole->y0, z0), Vec3(hole->x_low, hole->y1, z_top), around});
  boxes.push_back({Vec3(hole->x_high, hole->y0, z0), Vec3(half, hole->y1, z_top), around});
  boxes[boxes.size() - 4].faces |= kFaceYMax;
  boxes[boxes.size() - 3].faces |= kFaceYMin;
}

// The ramp surface, its side wall (closing the wedge below it and rising kRailing above it),
// the wall closing the wedge at its high end, and railings along the hole's open edges on the
// storey above. The outer wall closes the other side of the ramp.
void sampleRamp(const Ramp& r, double spacing, PointCloud& out) {
  const double length = r.x_high - r.x_low;
  const double x_start = r.rises_with_x ? r.x_low : r.x_high;
  const double x_top = r.rises_with_x ? r.x_high : r.x_low;
  const double dir = r.rises_with_x ? 1 : -1;
  sampleParallelogram(Vec3(x_start, r.y0, r.floor_z), Vec3(dir * length, 0, kStorey),
                      Vec3(0, r.y1 - r.y0, 0), spacing, out);
  const double y_side = std::abs(r.y0) < std::abs(r.y1) ? r.y0 : r.y1;  // the inner side
  sampleParallelogram(Vec3(r.x_low, y_side, r.floor_z), Vec3(length, 0, 0),
                      Vec3(0, 0, kStorey + kRailing), spacing, out, [&](const Vec3& p) {
                        return p.z() <= r.heightAt(p.x()) + kRailing + 1e-9 ||
                               p.z() >= r.floor_z + kStorey - 1e-9;  // railing above
                      });
  sampleParallelogram(Vec3(x_top, r.y0, r.floor_z), Vec3(0, r.y1 - r.y0, 0),
                      Vec3(0, 0, kStorey - kSlab), spacing, out);
  sampleParallelogram(Vec3(x_start, r.y0, r.floor_z + kStorey), Vec3(0, r.y1 - r.y0, 0),
                      Vec3(0, 0, kRailing), spacing, out);
}

struct StoreyWalls {
  std::vector<SolidBox> boxes;
  std::vector<Vec3> probes;
};

// Two walls along x (south and north) and one along y between them, with openings: the four
// rooms they make are joined by five openings, which is two loops per storey.
StoreyWalls interiorWalls(double half, double z0, double band, SceneRng& rng) {
  StoreyWalls w;
  const double inner = half - kWall;  // inner face of the outer walls
  const double y_s = rng.uniform(-inner + band + 2.8, -4.0);
  const double y_n = rng.uniform(4.0, inner - band - 2.8);
  const double x_m = rng.uniform(-half / 3, half / 3);
  const double z1 = z0 + kStorey - kSlab;
  auto wallWithGaps = [&](bool along_x, double at, double lo, double hi, std::vector<double> gaps) {
    double from = lo;
    for (const double g : gaps) {
      const double a = g - kOpening / 2;
      w.boxes.push_back(along_x ? wallBox(Vec3(from, at, 0), Vec3(a, at, 0), kWall, z0, z1, false)
                                : wallBox(Vec3(at, from, 0), Vec3(at, a, 0), kWall, z0, z1, false));
      from = a + kOpening;
    }
    w.boxes.push_back(along_x ? wallBox(Vec3(from, at, 0), Vec3(hi, at, 0), kWall, z0, z1, false)
                              : wallBox(Vec3(at, from, 0), Vec3(at, hi, 0), kWall, z0, z1, false));
  };
  const double m = kOpening / 2 + kWall + 0.5;  // keep openings clear of crossing walls
  for (const double y : {y_s, y_n})
    wallWithGaps(true, y, -inner, inner,
                 {rng.uniform(-inner + m, x_m - m), rng.uniform(x_m + m, inner - m)});
  wallWithGaps(false, x_m, y_s, y_n, {rng.uniform(y_s + m, y_n - m)});

  const double zp = z0 + kProbeZ;
  const double edge = inner - band;  // ramp bands lie beyond |y| = edge
  w.probes = {Vec3(0, 0.5 * (y_s - edge), zp), Vec3(0, 0.5 * (y_n + edge), zp),
              Vec3(0.5 * (-inner + x_m), 0.5 * (y_s + y_n), zp),
              Vec3(0.5 * (inner + x_m), 0.5 * (y_s + y_n), zp)};
  return w;
}

}  // namespace

Scene buildMultistorey(const SceneOptions& options) {
  SceneRng rng(options.seed);
  const double half = options.size / 2, inner = half - kWall;
  const double run = kStorey / std::tan(kRampSlopeDeg * std::numbers::pi / 180);
  const double margin = 2.5;  // flat landing before and after each ramp

  // Ramp k climbs from storey k to k+1, along the south (even k) or north wall, alternating
  // direction so that a robot crosses each storey.
  std::vector<Ramp> ramps;
  for (int k = 0; k + 1 < kStoreys; ++k) {
    const bool south = k % 2 == 0;
    Ramp r;
    r.x_low = rng.uniform(-inner + margin, inner - margin - run);
    r.x_high = r.x_low + run;
    r.y0 = south ? -inner : inner - kRampWidth;
    r.y1 = r.y0 + kRampWidth;
    r.rises_with_x = south;
    r.floor_z = kStorey * k;
    ramps.push_back(r);
  }

  Scene scene;
  std::vector<SolidBox> boxes;
  const std::uint8_t floor_face = options.with_floor ? kFaceZMax : 0;
  boxes.push_back({Vec3(-half, -half, -kSlab), Vec3(half, half, 0), floor_face});
  for (int k = 1; k <= kStoreys; ++k) {
    const bool roof = k == kStoreys;
    const std::uint8_t top_face = roof ? std::uint8_t(kFaceZMax) : floor_face;
    const auto faces = std::uint8_t(kFaceZMin | top_face);
    addSlabWithHole(half, kStorey * k, faces, roof ? nullptr : &ramps[std::size_t(k - 1)], boxes);
  }
  const double top = kStorey * kStoreys;
  boxes.push_back({Vec3(-half, -half, 0), Vec3(-inner, half, top), kSideFaces});
  boxes.push_back({Vec3(inner, -half, 0), Vec3(half, half, top), kSideFaces});
  boxes.push_back({Vec3(-half, -half, 0), Vec3(half, -inner, top), kSideFaces});
  boxes.push_back({Vec3(-half, inner, 0), Vec3(half, half, top), kSideFaces});
  for (int k = 0; k < kStoreys; ++k) {
    StoreyWalls w = interiorWalls(half, kStorey * k, kRampWidth, rng);
    boxes.insert(boxes.end(), w.boxes.begin(), w.boxes.end());
    scene.probes.insert(scene.probes.end(), w.probes.begin(), w.probes.end());
    scene.storey_floors.push_back(kStorey * k);
  }
  sampleBoxUnion(boxes, options.point_spacing, scene.cloud);
  for (const Ramp& r : ramps) sampleRamp(r, options.point_spacing, scene.cloud);

  scene.bounds = {Vec3(-half, -half, 0), Vec3(half, half, top)};
  scene.preset = "multi_floor_hall";
  scene.start = scene.probes[2];
  scene.loops = 2 * kStoreys;
  return scene;
}

}  // namespace skelgraph::scenes_detail
