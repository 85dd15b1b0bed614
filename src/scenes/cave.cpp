// The cave: tunnels of 1.5-2.5 m radius between 6-8 chambers placed in 3D, joined like a
// tree plus one or two extra tunnels that close loops. Tunnel axes wiggle and climb or fall
// by several metres. Only the surface of the union of tubes and chambers is sampled, so
// junctions are open.

#include "scenes/scene_builders.hpp"
#include "scenes/scene_rng.hpp"
#include "scenes/surface_sampling.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace skelgraph::scenes_detail {

namespace {

constexpr double kMaxRadius = 2.5;
constexpr double kMaxWiggle = 1.0;      // m, sideways offset of an axis from the straight line
constexpr double kVerticalRange = 3.0;  // chambers at z in [-3, 3]
constexpr double kEps = 0.02;           // m, a point this far inside another solid is still "on" it
// Axes are polylines this fine (or finer, for finer spacings); the inside test uses chords of
// kChord: their sagitta on the tightest bends stays well under kEps.
constexpr double kAxisStep = 0.05;
constexpr double kChord = 0.4;

struct Tunnel {
  std::size_t a, b;
  double radius;
  std::vector<Vec3> axis;  // resampled at the point spacing
};

double segmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Closest points of two segments (clamped parameters, Ericson's method).
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double c = d1.dot(r), b = d1.dot(d2), denom = a * e - b * b;
  double s = denom > 1e-12 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0)
    t = 0, s = std::clamp(-c / a, 0.0, 1.0);
  else if (t > 1)
    t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
  return (p0 + d1 * s - (q0 + d2 * t)).norm();
}

double pointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

// A tunnel a-b may be added if it keeps clear of every tunnel and chamber it does not touch
// and leaves the tunnels it shares a chamber with at a clear angle.
bool fits(const std::vector<Vec3>& nodes, const std::vector<Tunnel>& tunnels, std::size_t a,
          std::size_t b) {
  const double clear = 2 * (kMaxRadius + kMaxWiggle) + 0.5;  // surfaces 0.5 m apart at worst
  for (std::size_t k = 0; k < nodes.size(); ++k)
    if (k != a && k != b && pointSegmentDistance(nodes[k], nodes[a], nodes[b]) < clear)
      return false;
  for (const Tunnel& t : tunnels) {
    if ((t.a == a && t.b == b) || (t.a == b && t.b == a)) return false;
    const bool shares = t.a == a || t.a == b || t.b == a || t.b == b;
    if (!shares) {
      if (segmentDistance(nodes[a], nodes[b], nodes[t.a], nodes[t.b]) < clear) return false;
      continue;
    }
    const std::size_t common = (t.a == a || t.a == b) ? t.a : t.b;
    const std::size_t mine = common == a ? b : a, theirs = common == t.a ? t.b : t.a;
    const Vec3 u = (nodes[mine] - nodes[common]).normalized();
    const Vec3 v = (nodes[theirs] - nodes[common]).normalized();
    if (u.dot(v) > std::cos(45 * std::numbers::pi / 180)) return false;
  }
  return true;
}

// Chambers and the tunnel graph; false if this draw could not be completed.
bool layOut(double half, SceneRng& rng, std::vector<Vec3>& nodes, std::vector<Tunnel>& tunnels) {
  const std::size_t count = 6 + rng.index(3);
  const double spread = half - kMaxRadius - kMaxWiggle - 0.5;
  const double separation = std::clamp(0.25 * 2 * half, 7.0, 10.0);
  nodes.clear();
  tunnels.clear();
  for (int attempt = 0; nodes.size() < count && attempt < 2000; ++attempt) {
    const Vec3 p(rng.uniform(-spread, spread), rng.uniform(-spread, spread),
                 rng.uniform(-kVerticalRange, kVerticalRange));
    bool ok = true;
    for (const Vec3& q : nodes) ok = ok && (p - q).norm() >= separation;
    if (ok) nodes.push_back(p);
  }
  if (nodes.size() < count) return false;
  // Tree: each chamber joins the nearest earlier one it can reach.
  for (std::size_t i = 1; i < count; ++i) {
    std::vector<std::size_t> order(i);
    for (std::size_t j = 0; j < i; ++j) order[j] = j;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return (nodes[x] - nodes[i]).norm() < (nodes[y] - nodes[i]).norm();
    });
    const auto j = std::find_if(order.begin(), order.end(),
                                [&](std::size_t c) { return fits(nodes, tunnels, c, i); });
    if (j == order.end()) return false;
    tunnels.push_back({*j, i, 0, {}});
  }
  // Loops: the shortest extra tunnels that fit.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t j = i + 1; j < count; ++j) pairs.emplace_back(i, j);
  std::sort(pairs.begin(), pairs.end(), [&](const auto& x, const auto& y) {
    return (nodes[x.first] - nodes[x.second]).norm() < (nodes[y.first] - nodes[y.second]).norm();
  });
  const std::size_t loops = 1 + rng.index(2);
  std::size_t added = 0;
  for (const auto& [i, j] : pairs)
    if (added < loops && fits(nodes, tunnels, i, j)) tunnels.push_back({i, j, 0, {}}), ++added;
  return added > 0;
}

Vec3 catmullRom(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 +
                (-p0 + 3 * p1 - 3 * p2 + p3) * t3);
}

// A smooth wiggly axis from A to B (Catmull-Rom through three displaced midpoints),
// resampled every `step` metres of arc length.
std::vector<Vec3> tunnelAxis(const Vec3& a, const Vec3& b, double step, SceneRng& rng) {
  const Vec3 d = b - a;
  std::vector<Vec3> ctrl{a, a, {}, {}, {}, b, b};
  for (int k = 1; k <= 3; ++k) {
    Vec3 off(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    off -= off.dot(d) / d.squaredNorm() * d;  // sideways only
    const double amp = std::min(kMaxWiggle, 0.1 * d.norm());
    ctrl[std::size_t(k + 1)] = a + d * (k / 4.0) + off * (amp / std::sqrt(3.0));
  }
  std::vector<Vec3> dense;
  for (std::size_t s = 0; s + 3 < ctrl.size(); ++s)
    for (int i = 0; i < 200; ++i)
      dense.push_back(catmullRom(ctrl[s], ctrl[s + 1], ctrl[s + 2], ctrl[s + 3], i / 200.0));
  dense.push_back(b);
  std::vector<Vec3> axis{a};
  double travelled = 0;
  for (std::size_t i = 1; i < dense.size(); ++i) {
    travelled += (dense[i] - dense[i - 1]).norm();
    if (travelled >= step) axis.push_back(dense[i]), travelled = 0;
  }
  if ((axis.back() - b).norm() < 0.5 * step)
    axis.back() = b;
  else
    axis.push_back(b);
  return axis;
}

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
  const double half = options.size / 2;
  std::vector<Vec3> nodes;
  std::vector<Tunnel> tunnels;
  int attempt = 0;
  while (!layOut(half, rng, nodes, tunnels))
    if (++attempt == 200)
      throw std::runtime_error("cave: no tunnel layout found; try a larger size");

  const double axis_step = std::min(kAxisStep, options.point_spacing);
  std::vector<double> node_radius(nodes.size(), 0);
  for (Tunnel& t : tunnels) {
    t.radius = rng.uniform(1.5, kMaxRadius);
    t.axis = tunnelAxis(nodes[t.a], nodes[t.b], axis_step, rng);
    node_radius[t.a] = std::max(node_radius[t.a], t.radius);
    node_radius[t.b] = std::max(node_radius[t.b], t.radius);
  }
  const SolidIndex solids(tunnels, nodes, node_radius, axis_step);

  Scene scene;
  for (const Tunnel& t : tunnels)
    sampleTube(t, options.point_spacing, axis_step, solids, scene.cloud);
  for (std::size_t k = 0; k < nodes.size(); ++k)
    for (const Vec3& p : sphereLattice(nodes[k], node_radius[k], options.point_spacing))
      if (!solids.inside(p)) addPoint(scene.cloud, p);

  scene.bounds = boundingBox(scene.cloud);
  scene.preset = "cave";
  scene.start = nodes[0];
  scene.probes = nodes;
  for (const Tunnel& t : tunnels) scene.probes.push_back(t.axis[t.axis.size() / 2]);
  scene.loops = tunnels.size() - (nodes.size() - 1);
  return scene;
}

}  // namespace skelgraph::scenes_detail
