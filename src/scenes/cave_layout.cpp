#include "scenes/cave_layout.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace skelgraph::scenes_detail {

namespace {

constexpr double kMaxWiggle = 1.0;      // m, sideways offset of an axis from the straight line
constexpr double kVerticalRange = 3.0;  // chambers at z in [-3, 3]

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

// A tunnel a-b may be added if it keeps clear of every tunnel and chamber it does not touch
// and leaves the tunnels it shares a chamber with at a clear angle.
bool fits(const std::vector<Vec3>& nodes, const std::vector<Tunnel>& tunnels, std::size_t a,
          std::size_t b) {
  const double clear = 2 * (kCaveMaxRadius + kMaxWiggle) + 0.5;  // surfaces 0.5 m apart at worst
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
  const double spread = half - kCaveMaxRadius - kMaxWiggle - 0.5;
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

}  // namespace

double pointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

CaveLayout layOutCave(double half, double axis_step, SceneRng& rng) {
  CaveLayout cave;
  int attempt = 0;
  while (!layOut(half, rng, cave.chambers, cave.tunnels))
    if (++attempt == 200)
      throw std::runtime_error("cave: no tunnel layout found; try a larger size");
  cave.chamber_radius.assign(cave.chambers.size(), 0);
  for (Tunnel& t : cave.tunnels) {
    t.radius = rng.uniform(1.5, kCaveMaxRadius);
    t.axis = tunnelAxis(cave.chambers[t.a], cave.chambers[t.b], axis_step, rng);
    cave.chamber_radius[t.a] = std::max(cave.chamber_radius[t.a], t.radius);
    cave.chamber_radius[t.b] = std::max(cave.chamber_radius[t.b], t.radius);
  }
  return cave;
}

}  // namespace skelgraph::scenes_detail
