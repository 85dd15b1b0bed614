// loadMap on hand-written files of every format and encoding: meshes (STL ascii/binary,
// OBJ, PLY with faces) sampled on their surface, plain xyz text, OctoMap .bt/.ot (written
// with liboctomap), and the errors (path, line number, what is wrong). The surface sampling
// is checked against brute force: no point of a triangle is farther than the spacing from
// a sample, and the sample count stays near area / spacing^2.

#include "io/triangle_mesh.hpp"
#include "skelgraph/io.hpp"

#include "temp_dir_test.hpp"

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <tuple>

namespace fs = std::filesystem;
using skelgraph::Aabb;
using skelgraph::LoadOptions;
using skelgraph::LoadReport;
using skelgraph::OctomapObservation;
using skelgraph::PointCloud;
using skelgraph::UnknownSpace;
using skelgraph::Vec3;
using skelgraph::Vec3f;

namespace {

class MapLoaderTest : public skelgraph::testing::TempDirTest {
 protected:
  MapLoaderTest() : TempDirTest("skelgraph_test_maps_") {}
  static void expectRefused(const std::string& p, const std::string& why,
                            const LoadOptions& options = {}) {
    try {
      skelgraph::loadMap(p, options);
      ADD_FAILURE() << p << " loaded, expected an error about '" << why << "'";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(p + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(why), std::string::npos) << "'" << msg << "' lacks '" << why << "'";
    }
  }
};

double nearestSample(const PointCloud& cloud, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3f& q : cloud.points) best = std::min(best, (q.cast<double>() - p).norm());
  return best;
}

// Brute force: random points of triangle abc are all within `spacing` of a sample, and (for
// a cloud of this one triangle) every sample lies on its plane.
void expectCovers(const PointCloud& cloud, const Vec3& a, const Vec3& b, const Vec3& c,
                  double spacing, std::mt19937& rng, bool only_this_triangle = true) {
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < 500; ++t) {
    double s = u(rng), r = u(rng);
    if (s + r > 1) s = 1 - s, r = 1 - r;
    const Vec3 p = a + s * (b - a) + r * (c - a);
    ASSERT_LE(nearestSample(cloud, p), spacing + 1e-6) << "at " << p.transpose();
  }
  if (!only_this_triangle) return;
  const Vec3 normal = (b - a).cross(c - a).normalized();
  for (const Vec3f& q : cloud.points) EXPECT_NEAR(normal.dot(q.cast<double>() - a), 0, 1e-5);
}

const Vec3 kA(0, 0, 0), kB(1, 0, 0), kC(0, 0.5, 0.5);

std::string asciiStl() {
  return "solid t\n facet normal 0 -0.7 0.7\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
         "   vertex 0 0.5 0.5\n  endloop\n endfacet\nendsolid t\n";
}

std::string binaryStl() {
  std::string data(80, ' ');
  data.replace(0, 5, "solid");  // binary files may start with "solid" too
  const std::uint32_t n = 1;
  data.append(reinterpret_cast<const char*>(&n), 4);
  const float facet[12] = {0, -0.7f, 0.7f, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f};
  data.append(reinterpret_cast<const char*>(facet), sizeof facet);
  data.append(2, '\0');
  return data;
}

}  // namespace

TEST(MeshSampling, CoversRandomTrianglesWithinTheSpacing) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 12; ++t) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    // Every third triangle is a sliver: c close to the segment ab.
    const Vec3 c = t % 3 == 0 ? 0.5 * (a + b) + 0.01 * Vec3(u(rng), u(rng), u(rng))
                              : Vec3(u(rng), u(rng), u(rng));
    PointCloud cloud;
    skelgraph::io_detail::sampleTriangle(a, b, c, 0.1, cloud.points);
    const std::size_t n = skelgraph::io_detail::triangleSteps(a, b, c, 0.1);
    EXPECT_EQ(cloud.size(), (n + 1) * (n + 2) / 2);
    expectCovers(cloud, a, b, c, 0.1, rng);
  }
}

TEST(MeshSampling, DensityIsNearAreaOverSpacingSquared) {
  // A right triangle with legs 2 m: area 2 m^2. At 0.05 m: n = ceil(2.83 / 0.05) = 57
  // steps, 1711 samples; 855 per m^2, between 1 and 2.5 per spacing^2 (400 per m^2).
  skelgraph::io_detail::TriangleMesh mesh;
  mesh.vertices = {Vec3f(0, 0, 0), Vec3f(2, 0, 0), Vec3f(0, 2, 0)};
  mesh.triangles = {{0, 1, 2}};
  LoadReport report;
  const PointCloud cloud = skelgraph::io_detail::sampleMeshSurface(mesh, 0.05, 1 << 30, report);
  EXPECT_EQ(cloud.size(), 58u * 59u / 2u);
  EXPECT_NEAR(report.surface_area, 2.0, 1e-9);
  const double per_spacing2 = double(cloud.size()) / report.surface_area * 0.05 * 0.05;
  EXPECT_GT(per_spacing2, 1.0);
  EXPECT_LT(per_spacing2, 2.5);
  // Deterministic.
  LoadReport again;
  EXPECT_EQ(skelgraph::io_detail::sampleMeshSurface(mesh, 0.05, 1 << 30, again).points,
            cloud.points);
  // The memory is checked before sampling: 1711 points need 20532 bytes.
  EXPECT_THROW(skelgraph::io_detail::sampleMeshSurface(mesh, 0.05, 20000, again),
               skelgraph::MemoryLimitError);
}

TEST_F(MapLoaderTest, StlAsciiAndBinaryGiveTheSameSurface) {
  write(path("a.stl"), asciiStl());
  write(path("b.stl"), binaryStl());
  LoadOptions options;
  options.resolution = 0.1;
  LoadReport ra, rb;
  const PointCloud a = skelgraph::loadMap(path("a.stl"), options, &ra);
  const PointCloud b = skelgraph::loadMap(path("b.stl"), options, &rb);
  EXPECT_EQ(ra.format, "stl-ascii");
  EXPECT_EQ(rb.format, "stl-binary");
  EXPECT_EQ(ra.triangles, 1u);
  EXPECT_EQ(ra.points_read, 3u);
  EXPECT_EQ(a.points, b.points);
  std::mt19937 rng(1);
  expectCovers(a, kA, kB, kC, 0.1, rng);
}

TEST_F(MapLoaderTest, ObjPolygonsAreFannedAndIndicesResolved) {
  // A unit square as one quad (v//vn corners) and a triangle with negative indices.
  write(path("m.obj"),
        "# square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n"
        "v 0 0 1\nv 1 0 1\nv 0 1 1\nf -3/1 -2/1 -1/1\n");
  LoadOptions options;
  options.resolution = 0.25;
  LoadReport report;
  const PointCloud cloud = skelgraph::loadMap(path("m.obj"), options, &report);
  EXPECT_EQ(report.format, "obj");
  EXPECT_EQ(report.triangles, 3u);
  EXPECT_NEAR(report.surface_area, 1.5, 1e-9);
  std::mt19937 rng(2);
  expectCovers(cloud, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), 0.25, rng, false);
  expectCovers(cloud, Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), 0.25, rng, false);
  EXPECT_EQ(std::count_if(cloud.points.begin(), cloud.points.end(),
                          [](const Vec3f& p) { return p.z() == 1; }),
            28);  // the top triangle: longest edge 1.41 m / 0.25 m -> 6 steps, 7 * 8 / 2 samples
}

TEST_F(MapLoaderTest, PlyWithFacesIsAMesh) {
  write(path("m.ply"),
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 0.5 0.5\n3 0 1 2\n");
  LoadOptions options;
  options.resolution = 0.1;
  LoadReport report;
  const PointCloud cloud = skelgraph::loadMap(path("m.ply"), options, &report);
  EXPECT_EQ(report.format, "ply-mesh");
  EXPECT_EQ(report.triangles, 1u);
  write(path("a.stl"), asciiStl());
  EXPECT_EQ(cloud.points, skelgraph::loadMap(path("a.stl"), options).points);
}

TEST_F(MapLoaderTest, PlyPointCloudAndPcdGoThroughLoadMap) {
  write(path("p.ply"),
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n1 2 3\n4 5 6\n");
  EXPECT_EQ(skelgraph::loadMap(path("p.ply")).points,
            (std::vector<Vec3f>{Vec3f(1, 2, 3), Vec3f(4, 5, 6)}));
  write(path("p.pcd"),
        "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
        "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\nnan nan nan\n");
  LoadReport report;
  EXPECT_EQ(skelgraph::loadMap(path("p.pcd"), {}, &report).points,
            (std::vector<Vec3f>{Vec3f(1, 2, 3)}));
  EXPECT_EQ(report.format, "pcd-ascii");
  EXPECT_EQ(report.points_skipped, 1u);
}

TEST_F(MapLoaderTest, XyzTextWithCommentsCommasAndNan) {
  write(path("m.xyz"), "# x y z\n1 2 3\n\n4,5,6  # a comment\n\t7 8 9 0.5 extra\nnan 1 1\r\n");
  LoadReport report;
  const PointCloud cloud = skelgraph::loadMap(path("m.xyz"), {}, &report);
  EXPECT_EQ(cloud.points, (std::vector<Vec3f>{Vec3f(1, 2, 3), Vec3f(4, 5, 6), Vec3f(7, 8, 9)}));
  EXPECT_EQ(report.format, "xyz");
  EXPECT_EQ(report.points_read, 4u);
  EXPECT_EQ(report.points_skipped, 1u);
  write(path("m.txt"), "1 2 3\n");
  EXPECT_EQ(skelgraph::loadMap(path("m.txt")).size(), 1u);
}

TEST_F(MapLoaderTest, RefusesBadFilesWithPathAndLine) {
  write(path("bad.xyz"), "1 2 3\n4 five 6\n");
  expectRefused(path("bad.xyz"), "line 2: 'five' is not a number");
  write(path("short.xyz"), "1 2 3\n# ok\n4 5\n");
  expectRefused(path("short.xyz"), "line 3: expected x y z, got 2 numbers");
  write(path("none.txt"), "# nothing\n\n");
  expectRefused(path("none.txt"), "no points");
  write(path("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  expectRefused(path("bad.obj"), "line 3: face index 3 is outside the 2 vertices");
  write(path("nofaces.obj"), "v 0 0 0\n");
  expectRefused(path("nofaces.obj"), "no faces");
  write(path("bad.stl"), "garbage that is not an STL file at all");
  expectRefused(path("bad.stl"), "not an STL file");
  write(path("facet.stl"),
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
        "endloop\nendfacet\nendsolid\n");
  expectRefused(path("facet.stl"), "line 7: facet has 2 vertices, expected 3");
  write(path("m.bt"), "# Octomap OcTree file\nid OcTree\n");
  expectRefused(path("m.bt"), "not an OctoMap .bt file");
  write(path("m.ot"), "hello\n");
  expectRefused(path("m.ot"), "not an OctoMap .ot file");
  write(path("trunc.bt"), "# Octomap OcTree binary file\nid OcTree\nsize 5\nres 0.1\ndata\n");
  expectRefused(path("trunc.bt"), "corrupt OctoMap");
  write(path("m.las"), "x");
  expectRefused(path("m.las"), "unsupported extension '.las'");
  expectRefused(path("missing.stl"), "file not found");
  EXPECT_THROW(skelgraph::parseUnknownSpace("maybe"), std::invalid_argument);
  EXPECT_EQ(skelgraph::parseUnknownSpace("free"), UnknownSpace::Free);
}

namespace {

using KeyTuple = std::tuple<int, int, int>;

// A small tree at 0.1 m: a free 6 x 5 x 4 box of voxels, one occupied voxel inside it, and
// an aligned solid 4 x 4 x 4 block elsewhere (pruned into one leaf).
void fillTree(octomap::OcTree& tree) {
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k)
        tree.updateNode(octomap::point3d(0.05f + 0.1f * i, 0.05f + 0.1f * j, 0.05f + 0.1f * k),
                        false);
  tree.updateNode(octomap::point3d(0.25f, 0.25f, 0.15f), true);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        tree.updateNode(octomap::point3d(1.65f + 0.1f * i, 0.05f + 0.1f * j, 0.05f + 0.1f * k),
                        true);
  tree.updateInnerOccupancy();
  tree.prune();
}

std::set<KeyTuple> voxelSet(const PointCloud& cloud) {
  std::set<KeyTuple> out;
  for (const Vec3f& p : cloud.points)
    out.emplace(int(std::floor(p.x() * 10 + 1e-3)), int(std::floor(p.y() * 10 + 1e-3)),
                int(std::floor(p.z() * 10 + 1e-3)));
  return out;
}

}  // namespace

// What the tree observed: its free leaves (pruned ones whole) cover exactly the free voxels,
// and its occupied points are loadMap's with unknown space free.
TEST_F(MapLoaderTest, OctomapObservationListsFreeLeavesAndOccupiedPoints) {
  octomap::OcTree tree(0.1);
  fillTree(tree);
  ASSERT_TRUE(tree.writeBinary(path("obs.bt")));
  LoadReport report;
  const OctomapObservation seen = skelgraph::loadOctomapObservation(path("obs.bt"), {}, &report);
  EXPECT_DOUBLE_EQ(seen.resolution, 0.1);
  EXPECT_EQ(seen.free.size(), report.free_leaves);
  LoadOptions unknown_free;
  unknown_free.unknown = UnknownSpace::Free;
  EXPECT_EQ(voxelSet(seen.occupied), voxelSet(skelgraph::loadMap(path("obs.bt"), unknown_free)));
  for (int i = -1; i <= 20; ++i)
    for (int j = -1; j <= 5; ++j)
      for (int k = -1; k <= 4; ++k) {
        const Vec3 c(0.05 + 0.1 * i, 0.05 + 0.1 * j, 0.05 + 0.1 * k);
        const bool free =
            i >= 0 && i < 6 && j >= 0 && j < 5 && k >= 0 && k < 4 && !(i == 2 && j == 2 && k == 1);
        std::size_t holding = 0;
        for (const Aabb& box : seen.free) holding += box.contains(c) ? 1 : 0;
        EXPECT_EQ(holding, free ? 1u : 0u) << i << " " << j << " " << k;
      }
  EXPECT_THROW(skelgraph::loadOctomapObservation(path("missing.bt")), std::runtime_error);
}

TEST_F(MapLoaderTest, OctomapOccupiedLeavesAndUnknownBorder) {
  octomap::OcTree tree(0.1);
  fillTree(tree);
  ASSERT_TRUE(tree.writeBinary(path("m.bt")));
  ASSERT_TRUE(tree.write(path("m.ot")));
  // Brute force: occupied voxels (the block's shell: 64 - 8 interior), and the unknown voxels
  // that are face neighbours of free ones.
  std::set<KeyTuple> occupied{{2, 2, 1}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const bool inner = i > 0 && i < 3 && j > 0 && j < 3 && k > 0 && k < 3;
        if (!inner) occupied.emplace(16 + i, j, k);
      }
  const auto known = [](int i, int j, int k) {
    return (i >= 0 && i < 6 && j >= 0 && j < 5 && k >= 0 && k < 4) ||
           (i >= 16 && i < 20 && j >= 0 && j < 4 && k >= 0 && k < 4);
  };
  std::set<KeyTuple> border;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k) {
        if (i == 2 && j == 2 && k == 1) continue;  // the occupied one
        for (const auto& [di, dj, dk] : {KeyTuple{1, 0, 0}, KeyTuple{-1, 0, 0}, KeyTuple{0, 1, 0},
                                         KeyTuple{0, -1, 0}, KeyTuple{0, 0, 1}, KeyTuple{0, 0, -1}})
          if (!known(i + di, j + dj, k + dk)) border.emplace(i + di, j + dj, k + dk);
      }
  for (const std::string name : {"m.bt", "m.ot"}) {
    LoadOptions free_options;
    free_options.unknown = UnknownSpace::Free;
    LoadReport report;
    const PointCloud as_free = skelgraph::loadMap(path(name), free_options, &report);
    EXPECT_EQ(report.format, name == "m.bt" ? "octomap-bt" : "octomap-ot");
    EXPECT_DOUBLE_EQ(report.octree_resolution, 0.1);
    EXPECT_EQ(as_free.size(), occupied.size());
    EXPECT_EQ(voxelSet(as_free), occupied);
    EXPECT_EQ(report.unknown_border_voxels, 0u);
    // Points are voxel centres.
    for (const Vec3f& p : as_free.points) EXPECT_NEAR(std::fmod(p.x() * 10 + 100, 1.0), 0.5, 1e-3);

    const PointCloud as_occupied = skelgraph::loadMap(path(name), {}, &report);
    EXPECT_EQ(report.unknown_border_voxels, border.size());
    std::set<KeyTuple> expected = occupied;
    expected.insert(border.begin(), border.end());
    EXPECT_EQ(as_occupied.size(), expected.size());  // no duplicates
    EXPECT_EQ(voxelSet(as_occupied), expected);
  }
  // The expansion is checked against the memory limit before allocating.
  LoadOptions tight;
  tight.memory_limit_bytes = 100;
  EXPECT_THROW(skelgraph::loadMap(path("m.bt"), tight), skelgraph::MemoryLimitError);
}

// Unknown pockets inside observed free space: a small one is a gap between the sensor's
// rays and stays free, a larger one (more than unknown_gap_volume) is unobserved space and
// is bounded by obstacles as before.
TEST_F(MapLoaderTest, OctomapSmallUnknownPocketsAreGapsLargeOnesObstacles) {
  octomap::OcTree tree(0.1);
  const auto in_hole = [](int i, int j, int k, int lo, int n) {
    return i >= lo && i < lo + n && j >= 2 && j < 2 + n && k >= 2 && k < 2 + n;
  };
  // Free 20 x 10 x 10 voxels, but for a 2 x 2 x 2 hole at x 3..4 and a 6 x 6 x 6 one at
  // x 10..15 (0.008 and 0.216 m^3).
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k)
        if (!in_hole(i, j, k, 3, 2) && !in_hole(i, j, k, 10, 6))
          tree.updateNode(octomap::point3d(0.05f + 0.1f * i, 0.05f + 0.1f * j, 0.05f + 0.1f * k),
                          false);
  ASSERT_TRUE(tree.writeBinary(path("holes.bt")));
  const auto count_in = [&](const PointCloud& cloud, int lo, int n) {
    std::size_t c = 0;
    for (const auto& [i, j, k] : voxelSet(cloud)) c += in_hole(i, j, k, lo, n) ? 1 : 0;
    return c;
  };
  LoadReport report;
  const PointCloud with_gaps = skelgraph::loadMap(path("holes.bt"), {}, &report);
  EXPECT_EQ(count_in(with_gaps, 3, 2), 0u);                       // a gap: free
  EXPECT_EQ(count_in(with_gaps, 10, 6), 6u * 6 * 6 - 4 * 4 * 4);  // its shell bounds it
  EXPECT_EQ(report.unknown_gap_voxels, 8u);
  LoadOptions no_gaps;
  no_gaps.unknown_gap_volume = 0;
  const PointCloud strict = skelgraph::loadMap(path("holes.bt"), no_gaps, &report);
  EXPECT_EQ(count_in(strict, 3, 2), 8u);
  EXPECT_EQ(report.unknown_gap_voxels, 0u);
  EXPECT_EQ(strict.size(), with_gaps.size() + 8);
}

TEST_F(MapLoaderTest, OctomapColorTreeInOtFile) {
  octomap::ColorOcTree tree(0.2);
  tree.updateNode(octomap::point3d(0.1f, 0.1f, 0.1f), true);
  ASSERT_TRUE(tree.write(path("c.ot")));
  LoadOptions options;
  options.unknown = UnknownSpace::Free;
  const PointCloud cloud = skelgraph::loadMap(path("c.ot"), options);
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_NEAR(cloud.points[0].x(), 0.1, 1e-6);
}
