// Unit tests of the skeleton's geometric pieces against brute-force references.

#include "skeleton/cell_table.hpp"
#include "skeleton/directions.hpp"
#include "skeleton/geometry.hpp"
#include "skeleton/node_shape.hpp"
#include "skeleton/polyhedron_store.hpp"
#include "skeleton/sphere_hull.hpp"
#include "skeleton/subset_hull.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>

namespace skelgraph::detail {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53;
}

TEST(Directions, FibonacciLatticeIsUnitAndEvenlySpread) {
  for (int n : {20, 50, 100, 400}) {
    const auto dirs = fibonacciDirections(n);
    ASSERT_EQ(dirs.size(), std::size_t(n));
    double mean_z = 0, min_gap = 10, max_gap = 0;
    for (const auto& d : dirs) {
      EXPECT_NEAR(d.norm(), 1.0, 1e-12);
      mean_z += d.z();
    }
    EXPECT_NEAR(mean_z / n, 0.0, 1e-9);
    // Nearest-neighbour angles: an even lattice has no clumps and no holes.
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      double best = 10;
      for (std::size_t j = 0; j < dirs.size(); ++j) {
        if (i != j) best = std::min(best, std::acos(std::clamp(dirs[i].dot(dirs[j]), -1.0, 1.0)));
      }
      min_gap = std::min(min_gap, best);
      max_gap = std::max(max_gap, best);
    }
    EXPECT_GT(min_gap, 0.5 * max_gap) << n;
  }
}

TEST(Directions, MeshIsAClosedTriangulation) {
  const DirectionMesh mesh = makeDirectionMesh(100);
  // Euler: a triangulated sphere with V vertices has 2V - 4 triangles.
  EXPECT_EQ(mesh.triangles.size(), 2 * mesh.directions.size() - 4);
  for (const auto& t : mesh.triangles) {
    const Vec3 n = (mesh.directions[t[1]] - mesh.directions[t[0]])
                       .cross(mesh.directions[t[2]] - mesh.directions[t[0]]);
    EXPECT_GT(n.dot(mesh.directions[t[0]]), 0) << "triangle not outward";
  }
  for (const auto& nb : mesh.neighbours) {
    EXPECT_GE(nb.size(), 3u);
    EXPECT_LE(nb.size(), 9u);
  }
  // The triangle across each edge holds the edge reversed.
  ASSERT_EQ(mesh.across.size(), mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (std::size_t e = 0; e < 3; ++e) {
      const auto& g = mesh.triangles[mesh.across[f][e]];
      const std::uint32_t from = mesh.triangles[f][(e + 1) % 3], to = mesh.triangles[f][e];
      EXPECT_TRUE((g[0] == from && g[1] == to) || (g[1] == from && g[2] == to) ||
                  (g[2] == from && g[0] == to))
          << f << " " << e;
    }
}

TEST(SphereHull, RejectsTooFewPoints) {
  EXPECT_THROW(sphereHull({Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}), std::runtime_error);
}

// ---- sphereHull: the incremental fast path against Qhull ----

// Brute-force reference checks, written apart from isClosedConvexHull so a bug there cannot hide.
// Empty string: `triangles` is a closed, outward, convex hull of `points` (within `tolerance`).
std::string hullDefect(const std::vector<Vec3>& points, const HullTriangles& triangles,
                       double tolerance = 1e-9) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  std::set<std::uint32_t> used;
  for (const auto& t : triangles) {
    for (int i = 0; i < 3; ++i) {
      if (t[i] >= points.size()) return "index out of range";
      ++edges[{t[i], t[(i + 1) % 3]}];
      used.insert(t[i]);
    }
  }
  for (const auto& [edge, count] : edges) {
    if (count != 1) return "directed edge used twice";
    if (!edges.count({edge.second, edge.first})) return "edge without its reverse";
  }
  if (triangles.size() != 2 * used.size() - 4) return "not a sphere: F != 2V - 4";
  for (const auto& t : triangles) {
    const Vec3& a = points[t[0]];
    const Vec3 n = (points[t[1]] - a).cross(points[t[2]] - a);
    if (n.norm() < 1e-12) return "degenerate triangle";
    for (const Vec3& q : points) {
      if (n.normalized().dot(q - a) > tolerance) return "a point above a face: not convex/outward";
    }
  }
  return "";
}

double hullVolume(const std::vector<Vec3>& points, const HullTriangles& triangles) {
  double six_volume = 0;
  for (const auto& t : triangles) {
    six_volume += points[t[0]].dot(points[t[1]].cross(points[t[2]]));
  }
  return six_volume / 6;
}

// Triangles as a set, each rotated to start at its smallest index (orientation kept).
std::set<std::array<std::uint32_t, 3>> triangleSet(HullTriangles triangles) {
  for (auto& t : triangles) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return {triangles.begin(), triangles.end()};
}

// Whether the hull's triangulation is ambiguous: two adjacent triangles nearly coplanar (four
// nearly co-circular points), or points Qhull left off as coplanar.
bool nearlyCoplanarFaces(const std::vector<Vec3>& points, const HullTriangles& triangles) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> opposite;  // edge -> 3rd vertex
  std::set<std::uint32_t> used;
  for (const auto& t : triangles) {
    for (int i = 0; i < 3; ++i) {
      opposite[{t[i], t[(i + 1) % 3]}] = t[(i + 2) % 3];
      used.insert(t[i]);
    }
  }
  if (used.size() != points.size()) return true;
  for (const auto& t : triangles) {
    const Vec3& a = points[t[0]];
    const Vec3 n = (points[t[1]] - a).cross(points[t[2]] - a).normalized();
    for (int i = 0; i < 3; ++i) {
      const auto other = opposite.find({t[(i + 1) % 3], t[i]});
      if (other != opposite.end() && std::abs(n.dot(points[other->second] - a)) < 1e-9) {
        return true;
      }
    }
  }
  return false;
}

// Checks the fast hull of `points` against Qhull's; counts the inputs compared triangle by
// triangle (no nearly coplanar faces).
void expectMatchesQhull(const std::vector<Vec3>& points, int& compared, const std::string& what) {
  SCOPED_TRACE(what + ", " + std::to_string(points.size()) + " points");
  const auto fast = incrementalSphereHull(points);
  ASSERT_TRUE(fast.has_value()) << "the fast path gave up on points on the sphere";
  EXPECT_EQ(hullDefect(points, *fast), "");
  const HullTriangles qhull = qhullHull(points);
  ASSERT_EQ(hullDefect(points, qhull), "") << "the reference itself";
  EXPECT_NEAR(hullVolume(points, *fast), hullVolume(points, qhull), 1e-9);
  if (!nearlyCoplanarFaces(points, qhull)) {
    ++compared;
    const auto fast_set = triangleSet(*fast);
    EXPECT_EQ(fast_set, triangleSet(qhull));
    // The public call: the same triangles, in canonical order.
    EXPECT_EQ(sphereHull(points), HullTriangles(fast_set.begin(), fast_set.end()));
  }
}

std::vector<Vec3> randomUnitPoints(std::mt19937_64& rng, std::size_t count) {
  std::normal_distribution<double> gauss;
  std::vector<Vec3> points;
  while (points.size() < count) points.push_back(Vec3(gauss(rng), gauss(rng), gauss(rng)));
  for (auto& p : points) p.normalize();
  return points;
}

// The canonical order against its definition: each triangle rotated to start at its least
// index, then the triples sorted; with small indices (sorted by packed keys) and with
// indices past 21 bits (sorted as triples).
TEST(SphereHull, CanonicalOrderIsRotatedThenSorted) {
  std::mt19937_64 rng(23);
  for (const std::uint32_t range : {200u, 1u << 22}) {
    HullTriangles triangles;
    for (int i = 0; i < 300; ++i) {
      const auto a = std::uint32_t(rng() % range);
      triangles.push_back({a, std::uint32_t((a + 1 + rng() % 7) % range),
                           std::uint32_t((a + 9 + rng() % 7) % range)});
    }
    HullTriangles want = triangles;
    for (auto& t : want) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    std::sort(want.begin(), want.end());
    canonicalOrder(triangles);
    EXPECT_EQ(triangles, want) << range;
  }
}

TEST(SphereHull, FastHullMatchesQhullOnFibonacciSubsets) {
  std::mt19937_64 rng(11);
  int cases = 0, compared = 0;
  for (int lattice : {50, 100, 200}) {
    const auto dirs = fibonacciDirections(lattice);
    for (int trial = 0; trial < 60; ++trial) {
      // Random subsets, and caps (a node by a wall sees black rays on one side only).
      const double keep = uniform(rng, 0.2, 1.0);
      const Vec3 axis = randomUnitPoints(rng, 1)[0];
      const double cap = uniform(rng, -0.6, 0.4);
      std::vector<Vec3> subset, in_cap;
      for (const auto& d : dirs) {
        if (uniform(rng, 0, 1) < keep) subset.push_back(d);
        if (d.dot(axis) > cap) in_cap.push_back(d);
      }
      for (const auto* points : {&subset, &in_cap}) {
        if (points->size() < 4) continue;
        ++cases;
        expectMatchesQhull(*points, compared, "lattice " + std::to_string(lattice));
      }
    }
  }
  // The triangle sets were compared on most inputs, not skipped as nearly coplanar.
  EXPECT_GT(compared, cases * 3 / 4) << compared << " of " << cases;
}

TEST(SphereHull, FastHullMatchesQhullOnFullLatticesAndRandomPoints) {
  int cases = 0, compared = 0;
  for (int lattice : {20, 100, 400, 2000}) {
    ++cases;
    expectMatchesQhull(fibonacciDirections(lattice), compared, "full lattice");
  }
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    ++cases;
    const auto count = std::size_t(4 + rng() % 300);
    expectMatchesQhull(randomUnitPoints(rng, count), compared, "random points");
  }
  EXPECT_GT(compared, cases * 3 / 4) << compared << " of " << cases;
}

TEST(SphereHull, CoCircularAndDuplicatePointsStillGiveAValidHull) {
  // A cube's corners on the unit sphere: six faces of four co-circular points each.
  std::vector<Vec3> cube;
  for (int i = 0; i < 8; ++i) {
    cube.push_back(Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1) / std::sqrt(3.0));
  }
  const auto fast = incrementalSphereHull(cube);
  ASSERT_TRUE(fast.has_value());
  EXPECT_EQ(hullDefect(cube, *fast), "");
  EXPECT_EQ(fast->size(), 12u);
  EXPECT_NEAR(hullVolume(cube, *fast), 8 / std::pow(3.0, 1.5), 1e-12);
  // Repeated directions: each point once, its copy left inside.
  auto doubled = fibonacciDirections(60);
  for (int i = 0; i < 60; i += 3) doubled.push_back(doubled[std::size_t(i)]);
  const HullTriangles hull = sphereHull(doubled);
  EXPECT_EQ(hullDefect(doubled, hull), "");
  EXPECT_EQ(hull.size(), 2 * 60u - 4);
  EXPECT_NEAR(hullVolume(doubled, hull), hullVolume(doubled, qhullHull(doubled)), 1e-9);
}

TEST(SphereHull, InputOffTheSphereOrFlatFallsBackToQhull) {
  // Four coplanar points: no hull, from either code.
  const std::vector<Vec3> flat{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)};
  EXPECT_FALSE(incrementalSphereHull(flat).has_value());
  EXPECT_THROW(sphereHull(flat), std::runtime_error);
  // A cube of side 2 with points inside: not on the unit sphere, so Qhull's hull, still right.
  std::mt19937_64 rng(3);
  std::vector<Vec3> box;
  for (int i = 0; i < 30; ++i) {
    box.push_back(Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)));
  }
  for (int i = 0; i < 8; ++i) box.push_back(Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  EXPECT_FALSE(incrementalSphereHull(box).has_value());
  const HullTriangles box_hull = sphereHull(box);
  EXPECT_EQ(hullDefect(box, box_hull), "");
  EXPECT_EQ(box_hull.size(), 12u);
  EXPECT_NEAR(hullVolume(box, box_hull), 8.0, 1e-9);
  // Directions scaled to radius 2: the same triangles as on the unit sphere.
  const auto dirs = fibonacciDirections(80);
  std::vector<Vec3> scaled;
  for (const auto& d : dirs) scaled.push_back(2 * d);
  EXPECT_FALSE(incrementalSphereHull(scaled).has_value());
  EXPECT_EQ(sphereHull(scaled), sphereHull(dirs));
}

TEST(SphereHull, ValidationRejectsBrokenHulls) {
  const auto dirs = fibonacciDirections(50);
  const HullTriangles good = sphereHull(dirs);
  ASSERT_TRUE(isClosedConvexHull(dirs, good, 1e-9));
  HullTriangles flipped = good;
  std::swap(flipped[7][1], flipped[7][2]);
  EXPECT_FALSE(isClosedConvexHull(dirs, flipped, 1e-9));
  HullTriangles holed = good;
  holed.pop_back();
  EXPECT_FALSE(isClosedConvexHull(dirs, holed, 1e-9));
  HullTriangles doubled = good;
  doubled.insert(doubled.end(), good.begin(), good.end());
  EXPECT_FALSE(isClosedConvexHull(dirs, doubled, 1e-9));
  auto pushed_out = dirs;
  pushed_out.push_back(Vec3(0.3, 0.2, 1.1));  // not a vertex, outside the hull
  EXPECT_FALSE(isClosedConvexHull(pushed_out, good, 1e-9));
  // An index past the points.
  HullTriangles out_of_range = good;
  out_of_range[0][0] = std::uint32_t(dirs.size());
  EXPECT_FALSE(isClosedConvexHull(dirs, out_of_range, 1e-9));
}

// The hull of a subset of the mesh's directions by deleting the others from the mesh's hull
// is the hull built anew, triangle for triangle in the same order: on random subsets and
// on caps (a node beside a wall or above a floor keeps the rays of one side), with up to
// 40 % of the directions deleted (more than that, the build makes the hull anew).
TEST(SubsetHull, IsTheHullBuiltAnew) {
  std::mt19937_64 rng(17);
  int compared = 0, given_up = 0;
  for (int lattice : {50, 100, 200}) {
    const DirectionMesh mesh = makeDirectionMesh(lattice);
    for (int trial = 0; trial < 80; ++trial) {
      const double drop = uniform(rng, 0.0, 0.25);
      const Vec3 axis = randomUnitPoints(rng, 1)[0];
      const double cap = uniform(rng, -1.0, -0.3);
      std::vector<std::uint32_t> kept;
      for (std::uint32_t i = 0; i < mesh.directions.size(); ++i) {
        const bool keep =
            trial % 2 == 0 ? uniform(rng, 0, 1) >= drop : mesh.directions[i].dot(axis) > cap;
        if (keep) kept.push_back(i);
      }
      if (kept.size() < 4 ||
          10 * (mesh.directions.size() - kept.size()) > 4 * mesh.directions.size())
        continue;
      std::vector<Vec3> points;
      for (const auto i : kept) points.push_back(mesh.directions[i]);
      const auto fast = subsetHull(mesh, kept, points);
      if (!fast) {
        ++given_up;
        continue;
      }
      ++compared;
      EXPECT_EQ(*fast, sphereHull(points)) << lattice << " " << trial;
    }
  }
  EXPECT_GT(compared, 150);
  EXPECT_LE(given_up, compared / 20);  // giving up is for the rare close call
}

TEST(SubsetHull, RefusesWhatItCannotUse) {
  const DirectionMesh mesh = makeDirectionMesh(50);
  const auto points_of = [&](const std::vector<std::uint32_t>& kept) {
    std::vector<Vec3> points;
    for (const auto i : kept) points.push_back(mesh.directions[i]);
    return points;
  };
  const std::vector<std::uint32_t> three = {0, 1, 2}, unsorted = {5, 3, 8, 9, 12, 20};
  EXPECT_FALSE(subsetHull(mesh, three, points_of(three)).has_value());
  EXPECT_FALSE(subsetHull(mesh, unsorted, points_of(unsorted)).has_value());
  std::vector<std::uint32_t> all(50);
  for (std::uint32_t i = 0; i < 50; ++i) all[i] = i;
  const auto full = subsetHull(mesh, all, mesh.directions);
  ASSERT_TRUE(full.has_value());  // nothing deleted: the mesh's own hull
  EXPECT_EQ(*full, mesh.triangles);
}

TEST(Geometry, RayTriangleMatchesBruteForceMarching) {
  std::mt19937_64 rng(7);
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 a(uniform(rng, -1, 1), uniform(rng, -1, 1), 2);
    const Vec3 b(uniform(rng, -1, 1), uniform(rng, -1, 1), 2.5);
    const Vec3 c(uniform(rng, -1, 1), uniform(rng, -1, 1), 1.5);
    const Vec3 dir = Vec3(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), 1).normalized();
    const auto t = rayTriangle(Vec3::Zero(), dir, a, b, c, 10);
    // Reference: the ray crosses the plane at s; inside test by barycentric signs.
    const Vec3 n = (b - a).cross(c - a);
    const double s = (a.dot(n)) / dir.dot(n);
    const bool inside = s >= 0 && projectsInsideTriangle(s * dir, a, b, c);
    ASSERT_EQ(t.has_value(), inside) << trial;
    if (t) {
      EXPECT_NEAR(*t, s, 1e-9);
      ++hits;
    }
  }
  EXPECT_GT(hits, 10);
}

TEST(Geometry, ClosestPointOnTriangleMatchesDenseSampling) {
  std::mt19937_64 rng(3);
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0.5, 1.5, 0.3);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 p(uniform(rng, -2, 3), uniform(rng, -2, 3), uniform(rng, -1, 1));
    const double exact = (closestPointOnTriangle(p, a, b, c) - p).norm();
    double brute = 1e9;
    const int n = 200;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        brute = std::min(brute, (q - p).norm());
      }
    EXPECT_LE(exact, brute + 1e-12);
    EXPECT_NEAR(exact, brute, 0.02);
  }
}

// A star-shaped polyhedron: the direction mesh with a radius that depends on direction.
Polyhedron starPolyhedron(const DirectionMesh& mesh, const Vec3& centre) {
  Polyhedron poly;
  poly.center = centre;
  for (const auto& d : mesh.directions) {
    const double r = 1.0 + 0.6 * std::sin(3 * d.x()) * std::cos(2 * d.y()) + 0.3 * d.z();
    poly.vertices.push_back(centre + r * d);
  }
  poly.facets = mesh.triangles;
  poly.finalize();
  return poly;
}

TEST(Polyhedron, InsideTestMatchesRadialReference) {
  const DirectionMesh mesh = makeDirectionMesh(100);
  const Vec3 centre(1, 2, 3);
  const Polyhedron poly = starPolyhedron(mesh, centre);
  for (std::size_t f = 0; f < poly.facets.size(); ++f) {
    const Vec3& a = poly.vertices[poly.facets[f][0]];
    EXPECT_GT(poly.normals[f].dot(a - centre), 0) << "normal not outward";
  }
  std::mt19937_64 rng(11);
  int inside = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 p = centre + Vec3(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2));
    // Reference: count crossings of the segment centre->p with the surface (star-shaped:
    // at most one crossing).
    const Vec3 dir = (p - centre).normalized();
    double surface = 1e9;
    for (const auto& t : poly.facets) {
      if (auto s = rayTriangle(centre, dir, poly.vertices[t[0]], poly.vertices[t[1]],
                               poly.vertices[t[2]], 100)) {
        surface = std::min(surface, *s);
      }
    }
    const bool expected = (p - centre).norm() < surface;
    EXPECT_EQ(poly.contains(p), expected) << trial;
    inside += expected;
  }
  EXPECT_GT(inside, 100);
}

// The walk of contains() finds, for every direction, the facet the ray from the centre
// crosses (so the linear fallback is the exception).
// crossing() against the least rayTriangle over every facet: random directions, and the
// hard ones, straight at a corner (six facets meet) or at the middle of an edge; and a
// polyhedron whose cones do not tile, where it tries every facet.
TEST(Polyhedron, CrossingIsTheLeastOverAllFacets) {
  const DirectionMesh mesh = makeDirectionMesh(100);
  const Vec3 centre(1, 2, 3);
  Polyhedron off_centre = starPolyhedron(mesh, centre);
  off_centre.center = centre + Vec3(0, 0, -2.5);
  off_centre.finalize();
  ASSERT_FALSE(off_centre.cones_tile);
  std::mt19937_64 rng(21);
  for (const Polyhedron& poly : {starPolyhedron(mesh, centre), off_centre}) {
    std::vector<Vec3> dirs;
    for (int i = 0; i < 500; ++i)
      dirs.push_back(
          Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized());
    for (const auto& t : poly.facets) {
      dirs.push_back((poly.vertices[t[0]] - poly.center).normalized());
      dirs.push_back(
          (0.5 * (poly.vertices[t[0]] + poly.vertices[t[1]]) - poly.center).normalized());
    }
    int crossed = 0;
    for (const Vec3& d : dirs) {
      std::optional<double> want;
      for (const auto& t : poly.facets)
        if (const auto s = rayTriangle(poly.center, d, poly.vertices[t[0]], poly.vertices[t[1]],
                                       poly.vertices[t[2]], poly.outer_radius + 1))
          want = want ? std::min(*want, *s) : *s;
      const auto got = poly.crossing(d);
      ASSERT_EQ(got.has_value(), want.has_value());
      if (got) {
        EXPECT_EQ(*got, *want);
        ++crossed;
      }
    }
    EXPECT_GT(crossed, 300);
  }
}

TEST(Polyhedron, FacetWalkFindsTheCrossedFacet) {
  const DirectionMesh mesh = makeDirectionMesh(100);
  const Vec3 centre(-1, 0.5, 2);
  const Polyhedron poly = starPolyhedron(mesh, centre);
  ASSERT_TRUE(poly.cones_tile);
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
    const std::uint32_t f = poly.facetToward(dir);
    ASSERT_NE(f, Polyhedron::kNoFacet) << trial;
    const auto& t = poly.facets[f];
    EXPECT_TRUE(
        rayTriangle(centre, dir, poly.vertices[t[0]], poly.vertices[t[1]], poly.vertices[t[2]], 100)
            .has_value())
        << trial;
  }
}

// The walk starts in the direction's own cell of the cube map: the start facet's centroid
// lies in the cell of every facet centroid's direction, and every cell some facet's centroid
// falls in has one.
TEST(Polyhedron, FacetWalkStartsInTheDirectionsCell) {
  const DirectionMesh mesh = makeDirectionMesh(100);
  const Vec3 centre(0.3, -1, 2);
  const Polyhedron poly = starPolyhedron(mesh, centre);
  const auto cellOfFacet = [&](std::uint32_t f) {
    const auto& t = poly.facets[f];
    return Polyhedron::startCell(
        (poly.vertices[t[0]] + poly.vertices[t[1]] + poly.vertices[t[2]]) / 3.0 - centre);
  };
  std::set<std::size_t> cells;
  for (std::uint32_t f = 0; f < poly.facets.size(); ++f) {
    const std::size_t cell = cellOfFacet(f);
    cells.insert(cell);
    EXPECT_EQ(cellOfFacet(poly.start_facet[cell]), cell) << f;
  }
  EXPECT_EQ(cells.size(), poly.start_facet.size());  // ~200 facets fill all 54 cells
  // Opposite directions and the faces of the cube are told apart.
  EXPECT_NE(Polyhedron::startCell(Vec3(1, 0, 0)), Polyhedron::startCell(Vec3(-1, 0, 0)));
  EXPECT_NE(Polyhedron::startCell(Vec3(0, 1, 0)), Polyhedron::startCell(Vec3(0, 0, 1)));
}

// A long, flat polyhedron (a corridor's): its ball holds much that its box does not, and
// the box's quick refusal agrees with the reference everywhere.
TEST(Polyhedron, InsideTestOfALongPolyhedronMatchesTheReference) {
  const DirectionMesh mesh = makeDirectionMesh(100);
  const Vec3 centre(2, -1, 0.5);
  Polyhedron poly = starPolyhedron(mesh, centre);
  for (Vec3& v : poly.vertices) v = centre + Vec3(4, 1, 0.5).cwiseProduct(v - centre);
  poly.finalize();
  ASSERT_TRUE(poly.cones_tile);
  std::mt19937_64 rng(14);
  int inside = 0, outside_box_in_ball = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Vec3 p = centre + Vec3(uniform(rng, -8, 8), uniform(rng, -3, 3), uniform(rng, -2, 2));
    const Vec3 dir = (p - centre).normalized();
    double surface = 1e9;
    for (const auto& t : poly.facets)
      if (auto s = rayTriangle(centre, dir, poly.vertices[t[0]], poly.vertices[t[1]],
                               poly.vertices[t[2]], 100))
        surface = std::min(surface, *s);
    const bool expected = (p - centre).norm() < surface;
    EXPECT_EQ(poly.contains(p), expected) << trial;
    inside += expected;
    outside_box_in_ball +=
        (p - centre).norm() <= poly.outer_radius &&
        ((p.array() < poly.box_min.array()).any() || (p.array() > poly.box_max.array()).any());
  }
  EXPECT_GT(inside, 80);
  EXPECT_GT(outside_box_in_ball, 500);
}

// The centre outside the hull of the vertex directions (every vertex above it): the cones
// overlap, and the inside test keeps the first facet in order that the ray crosses.
TEST(Polyhedron, OverlappingConesUseTheFirstFacetCrossed) {
  const DirectionMesh mesh = makeDirectionMesh(100);
  Polyhedron poly = starPolyhedron(mesh, Vec3::Zero());
  poly.center = Vec3(0, 0, -3);  // below every vertex
  poly.finalize();
  EXPECT_FALSE(poly.cones_tile);
  // No ball about a centre outside the facets is inside (the one the facet planes leave
  // free reached below this polyhedron, where no facet is).
  EXPECT_EQ(poly.inner_radius, 0.0);
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 1000; ++trial) {
    // Half about the vertices, half about the centre.
    const Vec3 about = trial % 2 == 0 ? Vec3::Zero() : poly.center;
    const Vec3 p = about + Vec3(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2));
    const Vec3 dir = (p - poly.center).normalized();
    std::optional<double> first;
    for (const auto& t : poly.facets) {
      first = rayTriangle(poly.center, dir, poly.vertices[t[0]], poly.vertices[t[1]],
                          poly.vertices[t[2]], poly.outer_radius + 1.0);
      if (first) break;
    }
    EXPECT_EQ(poly.contains(p), first && (p - poly.center).norm() < *first) << trial;
  }
}

// Cell lists in chains of chunks: every id comes back, in the order appended, in flat and
// hashed cells alike, and across chunk boundaries (15 ids a chunk).
TEST(CellTable, ListsHoldEveryIdInAppendOrder) {
  CellTable table(1.0, Aabb{Vec3(0, 0, 0), Vec3(4, 4, 4)});
  const std::vector<std::array<int, 3>> cells = {{1, 1, 1}, {3, 0, 2}, {-5, 2, 9}, {40, 40, 40}};
  std::map<std::array<int, 3>, std::vector<std::uint32_t>> expected;
  std::mt19937_64 rng(3);
  for (std::uint32_t id = 0; id < 200; ++id) {
    const auto& c = cells[rng() % cells.size()];
    table.append(c[0], c[1], c[2], id);
    expected[c].push_back(id);
  }
  for (const auto& [c, ids] : expected) {
    const auto found = table.find(c[0], c[1], c[2]);
    ASSERT_TRUE(found.has_value());
    std::vector<std::uint32_t> walked;
    found->forEach([&](std::uint32_t id) { walked.push_back(id); });
    EXPECT_EQ(walked, ids);
    EXPECT_GT(ids.size(), 15u);  // each list spans several chunks
    // any() stops at the first id that holds, after trying those before it in order.
    for (const std::size_t stop : {std::size_t(0), std::size_t(15), ids.size() - 1}) {
      std::vector<std::uint32_t> tried;
      EXPECT_TRUE(found->any([&](std::uint32_t id) {
        tried.push_back(id);
        return id == ids[stop];
      }));
      EXPECT_EQ(tried, std::vector<std::uint32_t>(ids.begin(), ids.begin() + long(stop) + 1));
    }
    EXPECT_FALSE(found->any([](std::uint32_t) { return false; }));
  }
  EXPECT_FALSE(table.find(2, 2, 2).has_value());
  EXPECT_FALSE(table.find(-1, -1, -1).has_value());
}

class PolyhedronStoreTest : public ::testing::TestWithParam<std::optional<Aabb>> {};

// Cells all hashed (no region), partly in the flat table and partly hashed (a region
// covering some of the polyhedra), and all hashed again (a region too large to be flat).
INSTANTIATE_TEST_SUITE_P(
    Regions, PolyhedronStoreTest,
    ::testing::Values(std::nullopt, std::optional<Aabb>(Aabb{Vec3(-1, -1, -1), Vec3(6, 3, 2)}),
                      std::optional<Aabb>(Aabb{Vec3(-1e5, -1e5, -1e5), Vec3(1e5, 1e5, 1e5)})));

TEST_P(PolyhedronStoreTest, RayAndNearQueriesMatchBruteForce) {
  const DirectionMesh mesh = makeDirectionMesh(60);
  PolyhedronStore store(1.0, GetParam());
  std::vector<Polyhedron> polys = {starPolyhedron(mesh, Vec3(0, 0, 0)),
                                   starPolyhedron(mesh, Vec3(5, 1, 0)),
                                   starPolyhedron(mesh, Vec3(-3, 4, 1))};
  // A polyhedron whose centre lies below every vertex, outside the vertices' box: what it
  // holds between the centre and its facets is outside that box too.
  polys.push_back(starPolyhedron(mesh, Vec3(2, -2, 0)));
  polys.back().center = Vec3(2, -2, -2.5);
  polys.back().finalize();
  ASSERT_FALSE(polys.back().cones_tile);
  for (const auto& p : polys) store.add(p);
  std::mt19937_64 rng(5);
  int inside_last = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3 o = trial % 2 == 0
                       ? Vec3(uniform(rng, -6, 9), uniform(rng, -4, 8), uniform(rng, -3, 3))
                       : Vec3(uniform(rng, 1.9, 2.1), uniform(rng, -2.1, -1.9),
                              uniform(rng, -2.5, -1));  // above that centre, below its vertices
    const Vec3 d = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized();
    double best = 1e9;
    std::uint32_t best_id = 0;
    for (std::uint32_t k = 0; k < polys.size(); ++k)
      for (const auto& t : polys[k].facets)
        if (auto s = rayTriangle(o, d, polys[k].vertices[t[0]], polys[k].vertices[t[1]],
                                 polys[k].vertices[t[2]], 6.0)) {
          if (*s < best) {
            best = *s;
            best_id = k;
          }
        }
    const auto hit = store.castRay(o, d, 6.0);
    ASSERT_EQ(hit.has_value(), best < 1e9) << trial;
    if (hit) {
      EXPECT_NEAR(hit->length, best, 1e-9);
      EXPECT_EQ(hit->polyhedron, best_id);
    }
    // near(): inside any, or within 0.3 of any facet.
    bool expected = false;
    for (const auto& poly : polys) {
      expected = expected || poly.contains(o);
      for (const auto& t : poly.facets) {
        const Vec3 q = closestPointOnTriangle(o, poly.vertices[t[0]], poly.vertices[t[1]],
                                              poly.vertices[t[2]]);
        expected = expected || (q - o).norm() < 0.3;
      }
    }
    EXPECT_EQ(store.near(o, 0.3), expected) << trial;
    inside_last += polys.back().contains(o) && o.z() < -2.0;
  }
  EXPECT_GT(inside_last, 50);  // the test reaches the points outside the vertices' box
}

// A ray walked in stages (a first look near the origin, then as far as the obstacle ray
// allows) gives castRay's answer for the final reach, bit for bit, and a crossing the first
// stage calls settled is castRay's answer for every reach from its length up.
TEST_P(PolyhedronStoreTest, StagedWalkGivesCastRaysAnswer) {
  const DirectionMesh mesh = makeDirectionMesh(60);
  PolyhedronStore store(1.0, GetParam());
  for (const Vec3& c : {Vec3(0, 0, 0), Vec3(5, 1, 0), Vec3(-3, 4, 1), Vec3(1.5, 2.5, 0.5)})
    store.add(starPolyhedron(mesh, c));
  PolyhedronStore::RayScratch scratch;
  std::mt19937_64 rng(11);
  int settled = 0, unsettled = 0, hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 o(uniform(rng, -6, 9), uniform(rng, -4, 8), uniform(rng, -3, 3));
    const Vec3 d = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized();
    const double first = uniform(rng, 0, 3), last = uniform(rng, first, 6);
    PolyhedronStore::RayWalk walk = store.startRay(o, d, 6.0, scratch);
    store.walkTo(walk, first, scratch);
    if (const auto early = walk.settled()) {
      ++settled;
      for (const double reach : {early->length, 0.5 * (early->length + 6.0), 6.0}) {
        const auto want = store.castRay(o, d, reach);
        ASSERT_TRUE(want.has_value()) << trial;
        EXPECT_EQ(want->length, early->length) << trial;
        EXPECT_EQ(want->polyhedron, early->polyhedron) << trial;
      }
    } else {
      ++unsettled;
    }
    store.walkTo(walk, last, scratch);
    for (const double reach : {last, 0.5 * last}) {
      const auto want = store.castRay(o, d, reach);
      const auto got = walk.hitWithin(reach);
      ASSERT_EQ(got.has_value(), want.has_value()) << trial;
      if (got) {
        ++hits;
        EXPECT_EQ(got->length, want->length) << trial;
        EXPECT_EQ(got->polyhedron, want->polyhedron) << trial;
      }
    }
  }
  EXPECT_GT(settled, 40);
  EXPECT_GT(unsettled, 100);
  EXPECT_GT(hits, 200);
}

// Neighbours by definition: facets sharing two corners (an edge), ascending.
std::vector<std::vector<std::uint32_t>> neighboursByPairs(
    const std::vector<std::array<std::uint32_t, 3>>& facets) {
  std::vector<std::vector<std::uint32_t>> out(facets.size());
  for (std::uint32_t f = 0; f < facets.size(); ++f)
    for (std::uint32_t g = 0; g < facets.size(); ++g) {
      if (f == g) continue;
      int shared = 0;
      for (auto a : facets[f])
        for (auto b : facets[g]) shared += a == b ? 1 : 0;
      if (shared >= 2) out[f].push_back(g);
    }
  return out;
}

TEST(Frontiers, FacetNeighboursOfClosedAndOpenMeshesMatchTheDefinition) {
  for (int count : {20, 100, 300}) {
    auto facets = makeDirectionMesh(count).triangles;  // closed (the table's fast path)
    EXPECT_EQ(facetNeighbours(facets), neighboursByPairs(facets)) << count;
    for (const auto& n : facetNeighbours(facets)) EXPECT_EQ(n.size(), 3u);
    facets.erase(facets.begin() + 3);  // open: the general path
    EXPECT_EQ(facetNeighbours(facets), neighboursByPairs(facets)) << count;
    std::swap(facets[0][1], facets[0][2]);  // inconsistently oriented
    EXPECT_EQ(facetNeighbours(facets), neighboursByPairs(facets)) << count;
  }
}

TEST(Frontiers, SmallPieceKeepsOneFrontierButSplitsOffAStrayFacet) {
  // Four facets in a strip facing +x, plus a fifth hanging off one end facing -y.
  const std::vector<Vec3> normals = {Vec3(1, 0, 0), Vec3(1, 0.1, 0).normalized(),
                                     Vec3(1, -0.1, 0).normalized(), Vec3(1, 0, 0.1).normalized(),
                                     Vec3(0, -1, 0)};
  const std::vector<std::vector<std::uint32_t>> nbrs = {{1}, {0, 2}, {1, 3}, {2, 4}, {3}};
  SkeletonParams params;
  const auto parts = splitFrontierPiece({0, 1, 2, 3, 4}, normals, nbrs, params);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0], (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(parts[1], (std::vector<std::uint32_t>{4}));
}

TEST(Frontiers, LargePieceIsSplitByNormalAngleAndSize) {
  // A strip of 30 facets: the first 15 face +x, the rest +y. max 10 facets per frontier,
  // split angle 60 degrees.
  std::vector<Vec3> normals;
  std::vector<std::vector<std::uint32_t>> nbrs(30);
  std::vector<std::uint32_t> piece;
  for (std::uint32_t i = 0; i < 30; ++i) {
    normals.push_back(i < 15 ? Vec3(1, 0, 0) : Vec3(0, 1, 0));
    if (i > 0) nbrs[i].push_back(i - 1);
    if (i < 29) nbrs[i].push_back(i + 1);
    piece.push_back(i);
  }
  SkeletonParams params;
  params.max_facets_grouped = 10;
  params.frontier_split_threshold = 3.0;
  const auto parts = splitFrontierPiece(piece, normals, nbrs, params);
  std::size_t total = 0;
  for (const auto& part : parts) {
    EXPECT_LE(part.size(), 10u);
    total += part.size();
    // No frontier mixes the two directions (90 degrees apart > 60).
    const bool first_x = part.front() < 15;
    for (auto f : part) EXPECT_EQ(f < 15, first_x);
  }
  EXPECT_EQ(total, 30u);
  EXPECT_EQ(parts.size(), 4u);  // 10 + 5 facing +x, 10 + 5 facing +y
}

TEST(Frontiers, GroupingFindsBorderOfEachWhiteRegion) {
  // Rays: white in two caps (z > 0.8 and z < -0.8), black elsewhere at radius 1.
  const DirectionMesh mesh = makeDirectionMesh(100);
  NodeRays rays;
  for (const auto& d : mesh.directions) {
    RayVertex v;
    v.black = std::abs(d.z()) <= 0.8;
    v.length = v.black ? 1.0 : 4.0;
    v.position = v.length * d;
    v.probe = v.position;
    v.target = v.black ? HitTarget::Map : HitTarget::None;
    rays.vertices.push_back(v);
    rays.black_count += v.black;
  }
  const auto groups = groupBorderVertices(rays, mesh, [](const Vec3&) { return true; });
  ASSERT_EQ(groups.size(), 2u);
  for (const auto& g : groups) {
    EXPECT_GE(g.vertices.size(), 5u);
    EXPECT_GT(std::abs(g.open_direction.z()), 0.99);
    for (auto i : g.vertices) {
      EXPECT_TRUE(rays.vertices[i].black);
      bool touches_white = false;
      for (auto k : mesh.neighbours[i]) touches_white = touches_white || !rays.vertices[k].black;
      EXPECT_TRUE(touches_white);
    }
  }
  // With a blocked midpoint test every white vertex is its own region.
  const auto split = groupBorderVertices(rays, mesh, [](const Vec3&) { return false; });
  EXPECT_GT(split.size(), 2u);

  // Shape: two frontiers, one up and one down, centres on the cap facets.
  SkeletonParams params;
  const auto shape = buildNodeShape(rays, mesh, params, [](const Vec3&) { return true; });
  ASSERT_TRUE(shape.has_value());
  ASSERT_GE(shape->frontiers.size(), 2u);
  int up = 0, down = 0;
  for (const auto& fr : shape->frontiers) {
    if (fr.blind) continue;
    up += fr.normal.z() > 0.9;
    down += fr.normal.z() < -0.9;
    EXPECT_NEAR(std::abs(fr.center.z()), 0.8, 0.2);
  }
  EXPECT_GE(up, 1);
  EXPECT_GE(down, 1);
}

}  // namespace
}  // namespace skelgraph::detail
