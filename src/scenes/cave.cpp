// The cave: tunnels of 1.5-2.5 m radius between 6-8 chambers placed in 3D, joined like a
// tree plus one or two extra tunnels that close loops (cave_layout.cpp). Tunnel axes wiggle
// and climb or fall by several metres. Only the surface of the union of tubes and chambers is
// sampled, so junctions are open.

#include "scenes/cave_layout.hpp"
#include "scenes/scene_builders.hpp"
#include "scenes/surface_sampling.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace skelgraph::scenes_detail {

namespace {

constexpr double kEps = 0.02;  // m, a point this far inside another solid is still "on" it
// Axes are polylines this fine (or finer, for finer spacings); the inside test uses chords of
// kChord: their sagitta on the tightest bends stays well under kEps.
constexpr double kAxisStep = 0.05;
constexpr double kChord = 0.4;

// Solids for the inside test: tunnels as chains of capsules, chambers as spheres, in a
// uniform grid of buckets.
class SolidIndex {
 public:
  SolidIndex(const std::vector<Tunnel>& tunnels, const std::vector<Vec3>& nodes,
             const std::vector<double>& node_radius, double axis_step) {
    const auto stride = std::max<std::size_t>(1, std::size_t(std::lround(kChord / axis_step)));
    for (const Tunnel& t : tunnels)
      for (std::size_t i = 0; i + 1 < t.axis.size(); i += stride) {
        const std::size_t j = std::min(i + stride, t.axis.size() - 1);
        capsules_.push_back({t.axis[i], t.axis[j], t.radius});
      }
    for (std::size_t k = 0; k < nodes.size(); ++k)
      capsules_.push_back({nodes[k], nodes[k], node_radius[k]});
    lo_ = Vec3::Constant(1e300);
    Vec3 hi = Vec3::Constant(-1e300);
    for (const Capsule& c : capsules_) {
      lo_ = lo_.cwiseMin(c.a.cwiseMin(c.b) - Vec3::Constant(c.r));
      hi = hi.cwiseMax(c.a.cwiseMax(c.b) + Vec3::Constant(c.r));
    }
    for (int k = 0; k < 3; ++k) n_[k] = std::size_t((hi[k] - lo_[k]) / kCell) + 1;
    cells_.resize(n_[0] * n_[1] * n_[2]);
    for (std::size_t i = 0; i < capsules_.size(); ++i) {
      const Capsule& c = capsules_[i];
      const Vec3 cmin = c.a.cwiseMin(c.b) - Vec3::Constant(c.r);
      const Vec3 cmax = c.a.cwiseMax(c.b) + Vec3::Constant(c.r);
      const auto c0 = cell(cmin), c1 = cell(cmax);
      for (std::size_t x = c0[0]; x <= c1[0]; ++x)
        for (std::size_t y = c0[1]; y <= c1[1]; ++y)
          for (std::size_t z = c0[2]; z <= c1[2]; ++z)
            cells_[(x * n_[1] + y) * n_[2] + z].push_back(i);
    }
  }

  /// True if p is more than kEps inside any tunnel or chamber.
  bool inside(const Vec3& p) const {
    const auto c = cell(p);
    for (const std::size_t i : cells_[(c[0] * n_[1] + c[1]) * n_[2] + c[2]]) {
      const Capsule& s = capsules_[i];
      const double d =
          (s.a - s.b).squaredNorm() > 0 ? pointSegmentDistance(p, s.a, s.b) : (p - s.a).norm();
      if (d < s.r - kEps) return true;
    }
    return false;
  }

 private:
  static constexpr double kCell = 3.0;
  struct Capsule {
    Vec3 a, b;
    double r;
  };
  std::array<std::size_t, 3> cell(const Vec3& p) const {
    std::array<std::size_t, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[std::size_t(k)] =
          std::min(n_[std::size_t(k)] - 1, std::size_t(std::max(0.0, (p[k] - lo_[k]) / kCell)));
    return c;
  }
  std::vector<Capsule> capsules_;
  Vec3 lo_;
  std::array<std::size_t, 3> n_{};
  std::vector<std::vector<std::size_t>> cells_;
};

// Rings around the axis, each perpendicular to the local direction (parallel-transported
// frame, so rings do not twist between neighbours).
void sampleTube(const Tunnel& t, double spacing, double axis_step, const SolidIndex& solids,
                PointCloud& out) {
  const std::size_t around = latticeSteps(2 * std::numbers::pi * t.radius, spacing);
  const auto stride = std::max<std::size_t>(1, std::size_t(std::lround(spacing / axis_step)));
  Vec3 tangent = (t.axis[1] - t.axis[0]).normalized();
  Vec3 normal = tangent.unitOrthogonal();
  for (std::size_t i = 0; i < t.axis.size(); ++i) {
    const Vec3 next = i + 1 < t.axis.size() ? t.axis[i + 1] : t.axis[i];
    const Vec3 prev = i > 0 ? t.axis[i - 1] : t.axis[i];
    const Vec3 new_tangent = (next - prev).normalized();
    normal = (normal - normal.dot(new_tangent) * new_tangent).normalized();
    tangent = new_tangent;
    if (i % stride != 0 && i + 1 != t.axis.size()) continue;
    const Vec3 binormal = tangent.cross(normal);
    for (std::size_t k = 0; k < around; ++k) {
      const double a = 2 * std::numbers::pi * double(k) / double(around);
      const Vec3 p = t.axis[i] + t.radius * (std::cos(a) * normal + std::sin(a) * binormal);
      if (!solids.inside(p)) addPoint(out, p);
    }
  }
}

}  // namespace

Scene buildCave(const SceneOptions& options) {
  SceneRng rng(options.seed);
  const double axis_step = std::min(kAxisStep, options.point_spacing);
  const CaveLayout cave = layOutCave(options.size / 2, axis_step, rng);
  const SolidIndex solids(cave.tunnels, cave.chambers, cave.chamber_radius, axis_step);

  Scene scene;
  for (const Tunnel& t : cave.tunnels)
    sampleTube(t, options.point_spacing, axis_step, solids, scene.cloud);
  for (std::size_t k = 0; k < cave.chambers.size(); ++k)
    for (const Vec3& p :
         sphereLattice(cave.chambers[k], cave.chamber_radius[k], options.point_spacing))
      if (!solids.inside(p)) addPoint(scene.cloud, p);

  scene.bounds = boundingBox(scene.cloud);
  scene.preset = "cave";
  scene.start = cave.chambers[0];
  scene.probes = cave.chambers;
  for (const Tunnel& t : cave.tunnels) scene.probes.push_back(t.axis[t.axis.size() / 2]);
  scene.loops = cave.tunnels.size() - (cave.chambers.size() - 1);
  return scene;
}

}  // namespace skelgraph::scenes_detail
