// The point-cloud backend's own index (src/map/point_bvh) and the DistanceMap queries built
// on it, against brute force on random clouds.

#include "map/point_bvh.hpp"
#include "skelgraph/clearance.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace skelgraph {
namespace {

// Only nearest(): every other query takes DistanceMap's default implementation.
class BruteForceMap final : public DistanceMap {
 public:
  explicit BruteForceMap(const PointCloud& cloud) : cloud_(cloud) {}
  NearestObstacle nearest(const Vec3& p) const override {
    NearestObstacle best;
    for (const Vec3f& q : cloud_.points) {
      const double d = (q.cast<double>() - p).norm();
      if (d < best.distance) best = {d, q.cast<double>()};
    }
    return best;
  }

 private:
  const PointCloud& cloud_;
};

// Clustered points (walls of a few boxes) plus uniform noise and exact duplicates: the
// cases a Morton-ordered tree must get right.
PointCloud randomCloud(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3f p(u(rng), u(rng), u(rng));
    if (i % 3 == 0) p.x() = std::round(p.x());  // planes x = integer
    c.points.push_back(p);
    if (i % 17 == 0) c.points.push_back(p);  // duplicate
  }
  return c;
}

// randomCloud moved by `offset` (far from the origin, floats round the most).
PointCloud randomCloudAt(std::mt19937& rng, std::size_t n, const Vec3f& offset) {
  PointCloud c = randomCloud(rng, n);
  for (Vec3f& p : c.points) p += offset;
  return c;
}

// The cloud's outermost point along +axis (side 1) or -axis (side -1): it lies on the faces
// of every index box that holds it.
Vec3 outermostPoint(const PointCloud& cloud, int axis, double side) {
  std::size_t far = 0;
  for (std::size_t i = 1; i < cloud.points.size(); ++i) {
    if (side * cloud.points[i][axis] > side * cloud.points[far][axis]) far = i;
  }
  return cloud.points[far].cast<double>();
}

Vec3 randomPoint(std::mt19937& rng, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  return {u(rng), u(rng), u(rng)};
}

Vec3 randomDirection(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Vec3 d(g(rng), g(rng), g(rng));
  if (rng() % 5 == 0) d = Vec3::Unit(int(rng() % 3));  // axis-parallel rays too
  return d.normalized();
}

TEST(PointIndex, NearestMatchesBruteForce) {
  std::mt19937 rng(1);
  for (std::size_t n : {1u, 2u, 9u, 100u, 3000u}) {
    const PointCloud cloud = randomCloud(rng, n);
    const detail::PointBvh tree(cloud.points);
    const BruteForceMap brute(cloud);
    for (int i = 0; i < 300; ++i) {
      const Vec3 p = randomPoint(rng, 7);
      const auto got = tree.nearest(p);
      const double want = brute.nearest(p).distance;
      EXPECT_NEAR(got.distance, want, 1e-9) << "n=" << n;
      EXPECT_NEAR((cloud.points[got.index].cast<double>() - p).norm(), want, 1e-9);
    }
  }
}

// Also far from the origin (the traversal's float box distances round the most there), and
// just outside the outermost point along each axis, which lies on the faces of its boxes.
TEST(PointIndex, DistanceUpToIsTheDistanceBelowTheCapAndTheCapBeyond) {
  std::mt19937 rng(4);
  for (const Vec3f offset : {Vec3f(0, 0, 0), Vec3f(3000.f, -2000.f, 700.f)})
    for (std::size_t n : {1u, 9u, 3000u}) {
      const PointCloud cloud = randomCloudAt(rng, n, offset);
      const KdTreeMap map(cloud);
      const BruteForceMap brute(cloud);
      for (int axis = 0; axis < 3; ++axis) {
        for (const double side : {1.0, -1.0}) {
          const Vec3 outer = outermostPoint(cloud, axis, side);
          for (const double gap : {1e-7, 1e-3, 0.2}) {
            const Vec3 p = outer + side * gap * Vec3::Unit(axis);
            EXPECT_EQ(map.distanceUpTo(p, 10.0), map.nearest(p).distance) << "axis " << axis;
            EXPECT_EQ(map.distance(p), map.nearest(p).distance) << "axis " << axis;
          }
        }
      }
      std::size_t capped = 0, below = 0;
      for (int i = 0; i < 400; ++i) {
        const Vec3 p = randomPoint(rng, 9) + offset.cast<double>();
        const double cap = std::uniform_real_distribution<double>(0.1, 4)(rng);
        // nearest() searches the binary tree in doubles; distance() and distanceUpTo() the
        // wide tree with float boxes: the same value.
        const double exact = map.nearest(p).distance;
        EXPECT_NEAR(exact, brute.distance(p), 1e-9);
        EXPECT_EQ(map.distance(p), exact) << "n=" << n;
        const double got = map.distanceUpTo(p, cap);
        if (exact < cap) {
          EXPECT_EQ(got, exact) << "n=" << n;  // the same value, not only a close one
          ++below;
        } else {
          EXPECT_EQ(got, cap) << "n=" << n;
          ++capped;
        }
      }
      EXPECT_GT(below, 0u);
      EXPECT_GT(capped, 0u);
    }
  EXPECT_EQ(KdTreeMap(PointCloud{}).distanceUpTo(Vec3::Zero(), 2.5), 2.5);
}

// The first t at which the ray comes within r of q, by the closed form per point.
double bruteFirstContact(const PointCloud& cloud, const Vec3& o, const Vec3& d, double max_t,
                         double r) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3f& qf : cloud.points) {
    const Vec3 w = qf.cast<double>() - o;
    const double c = w.squaredNorm() - r * r;
    const double b = w.dot(d);
    double t = std::numeric_limits<double>::infinity();
    if (c <= 0) {
      t = 0;
    } else if (b > 0 && b * b >= c) {
      t = b - std::sqrt(b * b - c);
    }
    if (t <= max_t) best = std::min(best, t);
  }
  return best;
}

// Also far from the origin, where the float box tests of the traversal round the most (their
// padding must cover it: a missed box would lose a contact).
TEST(PointIndex, FirstContactMatchesBruteForce) {
  std::mt19937 rng(2);
  for (const Vec3f offset : {Vec3f(0, 0, 0), Vec3f(3000.f, -2000.f, 700.f)})
    for (std::size_t n : {1u, 50u, 4000u}) {
      const PointCloud cloud = randomCloudAt(rng, n, offset);
      const detail::PointBvh tree(cloud.points);
      int hits = 0, misses = 0;
      for (int i = 0; i < 400; ++i) {
        const Vec3 o = randomPoint(rng, 6) + offset.cast<double>(), d = randomDirection(rng);
        const double max_t = 0.5 + 4.0 * double(rng() % 100) / 100.0, r = 0.05 + 0.3 * (i % 4);
        const double want = bruteFirstContact(cloud, o, d, max_t, r);
        const auto got = tree.firstContact(o, d, max_t, r);
        ASSERT_EQ(got.has_value(), std::isfinite(want)) << "n=" << n << " i=" << i;
        if (got) {
          ++hits;
          EXPECT_NEAR(got->t, want, 1e-9);
          // The reported point is the one touched: at distance r from the contact position.
          EXPECT_NEAR((got->point.cast<double>() - (o + got->t * d)).norm(), got->t > 0 ? r : 0.0,
                      got->t > 0 ? 1e-6 : r);
        } else {
          ++misses;
        }
      }
      if (n > 1) {
        EXPECT_GT(hits, 20);
        EXPECT_GT(misses, 5);
      }
    }
}

// A node's rays may stop their obstacle cast short (at a polyhedron crossing): the short cast
// must report the full cast's contact, the same t and the same point, whenever that contact
// is no farther, and nothing when it is farther. Points on a grid in two walls, like a
// scanned maze, and rays along the grid from between grid points (binary fractions, so the
// symmetry is exact): then several points are touched at exactly the same t, and the point
// reported is the first of them the cast tests.
TEST(PointIndex, ShortCastFindsTheFullCastsContact) {
  PointCloud cloud;
  for (int j = -16; j <= 16; ++j)
    for (int k = -8; k <= 8; ++k) {
      cloud.points.emplace_back(2.0f, 0.125f * float(j), 0.125f * float(k));
      cloud.points.emplace_back(0.125f * float(j), 1.5f, 0.125f * float(k));
    }
  const detail::PointBvh tree(cloud.points);
  // The contact t of one point, as the cast computes it (infinite if the ray passes wide).
  const auto contact = [](const Vec3f& q, const Vec3& o, const Vec3& d, double r) {
    const Vec3 w = q.cast<double>() - o;
    const double c = w.squaredNorm() - r * r, b = w.dot(d);
    if (c <= 0) return 0.0;
    if (b <= 0 || b * b - c < 0) return std::numeric_limits<double>::infinity();
    return b - std::sqrt(b * b - c);
  };
  std::mt19937 rng(9);
  int ties = 0, shortened = 0;
  for (int i = 0; i < 600; ++i) {
    const Vec3 o(0.0625 * double(int(rng() % 9)), 0.0625 * double(int(rng() % 9)) - 0.25,
                 0.0625 * double(int(rng() % 9)) - 0.25);
    const Vec3 d = i % 3 == 0 ? Vec3::Unit(int(rng() % 2)) : randomDirection(rng);
    const double r = i % 2 == 0 ? 0.25 : 0.3;
    const auto full = tree.firstContact(o, d, 5.0, r);
    if (!full) continue;
    int touched = 0;
    for (const Vec3f& q : cloud.points) touched += contact(q, o, d, r) == full->t ? 1 : 0;
    ties += touched > 1 ? 1 : 0;
    for (const double bound : {full->t, full->t * (1 + 1e-9) + 1e-9, 0.5 * (full->t + 5.0)}) {
      const auto cut = tree.firstContact(o, d, bound, r);
      ASSERT_TRUE(cut.has_value()) << i;
      EXPECT_EQ(cut->t, full->t) << i;
      EXPECT_EQ(cut->point, full->point) << i;
      ++shortened;
    }
    if (full->t > 0) EXPECT_FALSE(tree.firstContact(o, d, 0.999 * full->t, r).has_value()) << i;
  }
  EXPECT_GT(ties, 20);
  EXPECT_GT(shortened, 600);
}

// Rays grazing the cloud's outermost point along an axis, a hair inside the radius: that
// point lies on the faces of every box holding it, so a box test that rounds the wrong way
// by any amount loses the contact.
TEST(PointIndex, FirstContactGrazingTheOutermostPoint) {
  std::mt19937 rng(5);
  for (const Vec3f offset : {Vec3f(0, 0, 0), Vec3f(3000.f, -2000.f, 700.f)}) {
    const PointCloud cloud = randomCloudAt(rng, 4000, offset);
    const detail::PointBvh tree(cloud.points);
    for (int axis = 0; axis < 3; ++axis) {
      for (const double side : {1.0, -1.0}) {
        const Vec3 e = side * Vec3::Unit(axis);
        const Vec3 q = outermostPoint(cloud, axis, side);
        for (int k = 0; k < 20; ++k) {
          Vec3 d = randomDirection(rng);
          d = (d - d.dot(e) * e).normalized();  // perpendicular to the axis
          if (!d.allFinite()) continue;
          const double r = 0.05 + 0.3 * (k % 4);
          const Vec3 o = q + e * (r * (1 - 1e-9)) - 2.0 * d;
          const double want = bruteFirstContact(cloud, o, d, 4.0, r);
          ASSERT_TRUE(std::isfinite(want));
          const auto got = tree.firstContact(o, d, 4.0, r);
          ASSERT_TRUE(got.has_value()) << "axis " << axis << " side " << side << " k " << k;
          EXPECT_NEAR(got->t, want, 1e-9);
        }
      }
    }
  }
}

// The DistanceMap contract of castSphere, for the exact backend and for the default
// sphere tracing: no point before the contact is closer than the radius, the contact is
// closer than radius + tolerance, and a miss means the whole ray keeps the radius.
void expectCastSphereContract(const DistanceMap& map, const BruteForceMap& brute,
                              std::mt19937& rng) {
  const double tol = 0.01;
  for (int i = 0; i < 200; ++i) {
    const Vec3 o = randomPoint(rng, 6), d = randomDirection(rng);
    const double max_t = 3.0, r = 0.2;
    const auto c = map.castSphere(o, d, max_t, r, tol);
    const double end = c ? c->t : max_t;
    for (int k = 0; k <= 200; ++k) {
      const double t = end * k / 200.0;
      if (c && t >= c->t) break;  // only the points before the contact
      EXPECT_GE(brute.distance(o + t * d), r - 1e-9) << "i=" << i << " t=" << t;
    }
    if (c) {
      EXPECT_LE(brute.distance(o + c->t * d), r + tol + 1e-9);
      EXPECT_LE((c->obstacle - (o + c->t * d)).norm(), r + tol + 1e-9);
    }
  }
}

TEST(PointIndex, CastSphereKeepsTheContract) {
  std::mt19937 rng(3);
  const PointCloud cloud = randomCloud(rng, 500);
  const BruteForceMap brute(cloud);
  const KdTreeMap map(cloud);
  expectCastSphereContract(map, brute, rng);
  expectCastSphereContract(brute, brute, rng);
}

// A batch of casts (several in flight, taking turns) answers each ray exactly as a cast
// alone: the same contact parameter and point, bit for bit, for every batch size (a batch
// smaller than, equal to and larger than the number in flight, and one that refills), for a
// tree of one leaf, and for rays with a negative or NaN length.
TEST(PointIndex, BatchedCastsMatchSingleCastsExactly) {
  std::mt19937 rng(11);
  for (std::size_t n : {0u, 10u, 4000u}) {
    const PointCloud cloud = randomCloud(rng, n);
    const detail::PointBvh tree(cloud.points);
    const KdTreeMap map(cloud);
    for (std::size_t count : {1u, 5u, 8u, 37u, 300u}) {
      std::vector<SphereCast> rays;
      const Vec3 shared_origin = randomPoint(rng, 4);
      for (std::size_t i = 0; i < count; ++i) {
        const Vec3 o = i % 2 == 0 ? shared_origin : randomPoint(rng, 6);
        double max_t = 0.5 + 4.0 * double(rng() % 100) / 100.0;
        if (i % 17 == 5) max_t = -1;
        if (i % 29 == 7) max_t = std::numeric_limits<double>::quiet_NaN();
        rays.push_back({o, randomDirection(rng), max_t});
      }
      const double r = 0.25;
      std::vector<std::optional<detail::PointBvh::Contact>> got(count);
      tree.firstContacts(rays.data(), count, r, got.data());
      std::vector<std::optional<RayContact>> got_map(count);
      map.castSpheres(rays, r, 0.01, got_map);
      int hits = 0;
      for (std::size_t i = 0; i < count; ++i) {
        const auto want = tree.firstContact(rays[i].origin, rays[i].dir, rays[i].max_t, r);
        ASSERT_EQ(got[i].has_value(), want.has_value()) << "n=" << n << " i=" << i;
        const auto want_map = map.castSphere(rays[i].origin, rays[i].dir, rays[i].max_t, r, 0.01);
        ASSERT_EQ(got_map[i].has_value(), want_map.has_value()) << "n=" << n << " i=" << i;
        if (want) {
          ++hits;
          EXPECT_EQ(got[i]->t, want->t);
          EXPECT_EQ(got[i]->point, want->point);
        }
        if (want_map) {
          EXPECT_EQ(got_map[i]->t, want_map->t);
          EXPECT_EQ(got_map[i]->obstacle, want_map->obstacle);
        }
      }
      if (n == 4000 && count >= 37) EXPECT_GT(hits, int(count) / 4);
    }
  }
}

// The default castSpheres (one castSphere per ray) for a map that only answers nearest().
TEST(PointIndex, DefaultBatchedCastsAreSingleCasts) {
  std::mt19937 rng(12);
  const PointCloud cloud = randomCloud(rng, 2000);
  const BruteForceMap brute(cloud);
  std::vector<SphereCast> casts;
  for (int i = 0; i < 40; ++i) casts.push_back({randomPoint(rng, 6), randomDirection(rng), 3.0});
  std::vector<std::optional<RayContact>> got(casts.size());
  brute.castSpheres(casts, 0.2, 0.01, got);
  int hits = 0, misses = 0;
  for (std::size_t i = 0; i < casts.size(); ++i) {
    const auto want = brute.castSphere(casts[i].origin, casts[i].dir, 3.0, 0.2, 0.01);
    ASSERT_EQ(got[i].has_value(), want.has_value()) << "ray " << i;
    if (want) {
      ++hits;
      EXPECT_EQ(got[i]->t, want->t) << "ray " << i;
      EXPECT_EQ(got[i]->obstacle, want->obstacle) << "ray " << i;
    } else {
      ++misses;
    }
  }
  // Both kinds occur, so an answer put in another ray's place would show.
  EXPECT_GT(hits, 5);
  EXPECT_GT(misses, 0);
}

TEST(PointIndex, SegmentClearAgreesWithBruteForce) {
  std::mt19937 rng(4);
  const PointCloud cloud = randomCloud(rng, 300);
  const BruteForceMap brute(cloud);
  const KdTreeMap map(cloud);
  int clear = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 a = randomPoint(rng, 6), b = a + randomDirection(rng) * (0.1 + (i % 10) * 0.3);
    const bool got = segmentClear(map, a, b, 0.2);
    // Densely sampled ground truth, with a band for the tolerance and the sampling.
    double worst = HUGE_VAL;
    for (int k = 0; k <= 2000; ++k)
      worst = std::min(worst, brute.distance(a + (b - a) * (k / 2000.0)));
    if (worst > 0.2 + 0.01) EXPECT_TRUE(got) << i;
    if (worst < 0.2) EXPECT_FALSE(got) << i;
    clear += got ? 1 : 0;
  }
  EXPECT_GT(clear, 10);
  EXPECT_LT(clear, 290);
}

TEST(PointIndex, LatticeSplatMatchesDistanceQueries) {
  std::mt19937 rng(5);
  const PointCloud cloud = randomCloud(rng, 400);
  const BruteForceMap brute(cloud);
  const KdTreeMap map(cloud);
  Lattice lattice;
  lattice.origin = Vec3(-6.1, -5.9, -6.05);
  lattice.spacing = 0.3;
  lattice.dims = {41, 40, 39};
  for (double radius : {0.25, 0.6}) {
    std::vector<std::uint8_t> splat, queried;
    map.classifyLattice(lattice, radius, splat);
    brute.classifyLattice(lattice, radius, queried);
    ASSERT_EQ(splat.size(), lattice.size());
    EXPECT_EQ(splat, queried) << "radius " << radius;
    const auto free = std::count(splat.begin(), splat.end(), std::uint8_t{1});
    EXPECT_GT(free, 1000);
    EXPECT_LT(std::size_t(free), lattice.size() - 300);  // some blocked too
  }
}

// Points a hair inside and a hair outside the radius of lattice points (closer to it than
// the float pre-test can tell apart): the exact test decides them.
TEST(PointIndex, LatticeSplatDecidesPointsAtTheRadiusExactly) {
  Lattice lattice;
  lattice.origin = Vec3(1.05, -2.15, 0.55);
  lattice.spacing = 0.25;
  lattice.dims = {30, 30, 12};
  const double radius = 0.25;
  std::mt19937 rng(8);
  PointCloud cloud;
  for (int n = 0; n < 600; ++n) {
    const Vec3 c = lattice.point(rng() % 30, rng() % 30, rng() % 12);
    const double scale = n % 2 == 0 ? 1 - 2e-5 : 1 + 2e-5;  // blocks c, or just misses it
    const Vec3 p = c + scale * radius * randomDirection(rng);
    cloud.points.push_back(p.cast<float>());
  }
  const BruteForceMap brute(cloud);
  const KdTreeMap map(cloud);
  std::vector<std::uint8_t> splat, queried;
  map.classifyLattice(lattice, radius, splat);
  brute.classifyLattice(lattice, radius, queried);
  EXPECT_EQ(splat, queried);
  EXPECT_GT(std::count(splat.begin(), splat.end(), std::uint8_t{0}), 200);
}

TEST(PointIndex, EmptyCloud) {
  const KdTreeMap map{PointCloud{}};
  EXPECT_TRUE(std::isinf(map.distance(Vec3::Zero())));
  EXPECT_FALSE(map.castSphere(Vec3::Zero(), Vec3::UnitX(), 10, 1, 0.01).has_value());
  std::vector<std::uint8_t> free;
  Lattice l;
  l.dims = {2, 2, 2};
  map.classifyLattice(l, 1, free);
  EXPECT_EQ(free, std::vector<std::uint8_t>(8, 1));
}

}  // namespace
}  // namespace skelgraph
