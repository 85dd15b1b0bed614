// Point-cloud loading and saving: exact round trips, the PCD encodings and field layouts
// found in the wild, PLY, NaN handling, and one test per refused file (with the path in the
// message). Test files are written by hand so that each one is exactly the case named.

#include "skelgraph/io.hpp"

#include "sample_maps.hpp"
#include "temp_dir_test.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

namespace fs = std::filesystem;
using skelgraph::LoadReport;
using skelgraph::PointCloud;
using skelgraph::Vec3f;

namespace {

class IoTest : public skelgraph::testing::TempDirTest {
 protected:
  IoTest() : TempDirTest("skelgraph_test_io_") {}

  // Expects loadPointCloud to throw a runtime_error starting with the path and saying `why`.
  static void expectRefused(const std::string& p, const std::string& why) {
    try {
      skelgraph::loadPointCloud(p);
      ADD_FAILURE() << p << " loaded, expected an error about '" << why << "'";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(p + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(why), std::string::npos)
          << "message '" << msg << "' lacks '" << why << "'";
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
};

PointCloud sampleCloud(std::size_t n) {
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const float t = float(i);
    c.points.emplace_back(0.1f * t - 3.7f, -1e-3f * t * t, 12345.678f + 1.0f / (t + 1));
  }
  return c;
}

void appendFloat(std::string& out, float v) {
  const auto bits = std::bit_cast<std::uint32_t>(v);
  for (int s = 0; s < 32; s += 8) out.push_back(char((bits >> s) & 0xffu));
}

void appendU32(std::string& out, std::uint32_t v) {
  for (int s = 0; s < 32; s += 8) out.push_back(char((v >> s) & 0xffu));
}

std::string pcdHeader(const std::string& fields, const std::string& sizes, const std::string& types,
                      std::size_t points, const std::string& data) {
  std::string counts;
  for (std::size_t i = 0, n = std::size_t(std::count(fields.begin(), fields.end(), ' ')) + 1; i < n;
       ++i)
    counts += i ? " 1" : "1";
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " +
         sizes + "\nTYPE " + types + "\nCOUNT " + counts + "\nWIDTH " + std::to_string(points) +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " +
         data + "\n";
}

// LZF stream made only of literal runs (control byte = run length - 1, at most 32 bytes):
// valid input for any LZF decoder, so the test does not need a compressor.
std::string lzfLiterals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out.push_back(char(n - 1));
    out.append(raw, i, n);
  }
  return out;
}

void expectSame(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]) << "point " << i;
}

}  // namespace

TEST_F(IoTest, PcdRoundTripIsExact) {
  const PointCloud cloud = sampleCloud(1000);
  skelgraph::savePcd(cloud, path("a.pcd"));
  EXPECT_FALSE(fs::exists(path("a.pcd.tmp")));
  LoadReport report;
  expectSame(skelgraph::loadPointCloud(path("a.pcd"), &report), cloud);
  EXPECT_EQ(report.format, "pcd-binary");
  EXPECT_EQ(report.points_read, 1000u);
  EXPECT_EQ(report.points_skipped, 0u);
}

TEST_F(IoTest, SaveOverwritesAtomicallyAndReportsBadDirectory) {
  skelgraph::savePcd(sampleCloud(10), path("a.pcd"));
  skelgraph::savePcd(sampleCloud(20), path("a.pcd"));
  EXPECT_EQ(skelgraph::loadPointCloud(path("a.pcd")).size(), 20u);
  const std::string bad = path("no/such/dir/a.pcd");
  EXPECT_THROW(skelgraph::savePcd(sampleCloud(3), bad), std::runtime_error);
  EXPECT_THROW(skelgraph::savePly(sampleCloud(3), bad), std::runtime_error);
}

TEST_F(IoTest, PlyRoundTripIsExact) {
  const PointCloud cloud = sampleCloud(500);
  skelgraph::savePly(cloud, path("a.ply"));
  LoadReport report;
  expectSame(skelgraph::loadPointCloud(path("a.ply"), &report), cloud);
  EXPECT_EQ(report.format, "ply");
  EXPECT_EQ(report.points_read, 500u);
}

TEST_F(IoTest, ExtensionIsCaseInsensitive) {
  skelgraph::savePcd(sampleCloud(5), path("A.PCD"));
  skelgraph::savePly(sampleCloud(5), path("B.Ply"));
  EXPECT_EQ(skelgraph::loadPointCloud(path("A.PCD")).size(), 5u);
  EXPECT_EQ(skelgraph::loadPointCloud(path("B.Ply")).size(), 5u);
}

TEST_F(IoTest, AsciiPcdWithExtraFieldsInAnyOrder) {
  // x/y/z not first, y stored as float64, an rgb and an intensity field around them.
  const std::string text = pcdHeader("intensity z rgb y x", "4 4 4 8 4", "F F U F F", 3, "ascii") +
                           "0.5 3.25 4278190080 2.5 1.125\n"
                           "7 -6 0 -5 -4\n"
                           "\n"
                           "1 0.001 255 100000 -0.75\n";
  write(path("odd.pcd"), text);
  LoadReport report;
  const PointCloud c = skelgraph::loadPointCloud(path("odd.pcd"), &report);
  EXPECT_EQ(report.format, "pcd-ascii");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[0], Vec3f(1.125f, 2.5f, 3.25f));
  EXPECT_EQ(c.points[1], Vec3f(-4, -5, -6));
  EXPECT_EQ(c.points[2], Vec3f(-0.75f, 100000, 0.001f));
}

TEST_F(IoTest, BinaryPcdWithPaddingAndDoubles) {
  // Layout: rgb (u32), x (f64), y (f64), z (f64), a 2-byte pad field ("_").
  std::string body;
  for (int i = 0; i < 4; ++i) {
    appendU32(body, 0xff00ffu);
    for (const double v : {1.0 + i, -2.0 * i, 0.5 * i}) {
      const auto bits = std::bit_cast<std::uint64_t>(v);
      for (int s = 0; s < 64; s += 8) body.push_back(char((bits >> s) & 0xffu));
    }
    body += std::string(2, '\0');
  }
  std::string header = pcdHeader("rgb x y z _", "4 8 8 8 2", "U F F F U", 4, "binary");
  // An organized cloud: 2 x 2 points.
  header.replace(header.find("WIDTH 4\nHEIGHT 1"), 16, "WIDTH 2\nHEIGHT 2");
  write(path("d.pcd"), header + body);
  const PointCloud c = skelgraph::loadPointCloud(path("d.pcd"));
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c.points[3], Vec3f(4, -6, 1.5f));
}

TEST_F(IoTest, BinaryCompressedPcd) {
  // PCL's layout: the points are stored field by field (all x, then all y, ...), LZF packed.
  const PointCloud cloud = sampleCloud(100);
  std::string raw;
  for (int axis : {0, 1, 2})
    for (const Vec3f& p : cloud.points) appendFloat(raw, p[axis]);
  for (std::size_t i = 0; i < cloud.size(); ++i) appendFloat(raw, float(i));  // intensity
  const std::string packed = lzfLiterals(raw);
  std::string file =
      pcdHeader("x y z intensity", "4 4 4 4", "F F F F", cloud.size(), "binary_compressed");
  appendU32(file, std::uint32_t(packed.size()));
  appendU32(file, std::uint32_t(raw.size()));
  write(path("c.pcd"), file + packed);
  LoadReport report;
  expectSame(skelgraph::loadPointCloud(path("c.pcd"), &report), cloud);
  EXPECT_EQ(report.format, "pcd-binary_compressed");

  // The same file cut short, and one whose sizes disagree with the header.
  write(path("cut.pcd"), file + packed.substr(0, packed.size() / 2));
  expectRefused(path("cut.pcd"), "truncated");
  std::string wrong =
      pcdHeader("x y z intensity", "4 4 4 4", "F F F F", cloud.size(), "binary_compressed");
  appendU32(wrong, std::uint32_t(packed.size()));
  appendU32(wrong, std::uint32_t(raw.size() - 16));
  write(path("wrong.pcd"), wrong + packed);
  expectRefused(path("wrong.pcd"), "corrupt");
}

TEST_F(IoTest, NonFinitePointsAreSkippedAndCounted) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  PointCloud cloud = sampleCloud(6);
  cloud.points[1].y() = nan;
  cloud.points[4].z() = -inf;
  skelgraph::savePcd(cloud, path("n.pcd"));
  LoadReport report;
  const PointCloud c = skelgraph::loadPointCloud(path("n.pcd"), &report);
  EXPECT_EQ(report.points_read, 6u);
  EXPECT_EQ(report.points_skipped, 2u);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c.points[1], cloud.points[2]);
  EXPECT_EQ(c.points[3], cloud.points[5]);

  write(path("ascii_nan.pcd"),
        pcdHeader("x y z", "4 4 4", "F F F", 2, "ascii") + "nan nan nan\n1 2 3\n");
  EXPECT_EQ(skelgraph::loadPointCloud(path("ascii_nan.pcd"), &report).size(), 1u);
  EXPECT_EQ(report.points_skipped, 1u);
}

TEST_F(IoTest, PlyMeshGivesItsVertices) {
  // A face element before the vertex element (as some exporters write it) and a real face.
  write(path("mesh.ply"),
        "ply\nformat ascii 1.0\ncomment a tetrahedron\nelement face 1\n"
        "property list uchar int vertex_indices\nelement vertex 4\nproperty float x\n"
        "property float y\nproperty float z\nproperty uchar red\nend_header\n"
        "3 0 1 2\n0 0 0 9\n1 0 0 9\n0 1 0 9\n0 0 1 9\n");
  const PointCloud c = skelgraph::loadPointCloud(path("mesh.ply"));
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c.points[3], Vec3f(0, 0, 1));
}

TEST_F(IoTest, BigEndianDoublePly) {
  std::string file =
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\n"
      "property double y\nproperty double z\nend_header\n";
  for (const double v : {1.5, -2.0, 3.0, 4.0, 5.0, -6.25}) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int s = 56; s >= 0; s -= 8) file.push_back(char((bits >> s) & 0xffu));
  }
  write(path("be.ply"), file);
  const PointCloud c = skelgraph::loadPointCloud(path("be.ply"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Vec3f(1.5f, -2, 3));
  EXPECT_EQ(c.points[1], Vec3f(4, 5, -6.25f));
}

TEST_F(IoTest, RefusesMissingDirectoryEmptyAndUnknown) {
  expectRefused(path("missing.pcd"), "not found");
  fs::create_directories(path("dir.pcd"));
  expectRefused(path("dir.pcd"), "directory");
  write(path("empty.pcd"), "");
  expectRefused(path("empty.pcd"), "empty");
  write(path("empty.ply"), "");
  expectRefused(path("empty.ply"), "empty");
  write(path("cloud.xyz"), "1 2 3\n");
  expectRefused(path("cloud.xyz"), "extension");
}

TEST_F(IoTest, RefusesUnreadableHeaders) {
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk.push_back(char((i * 7919) & 0xff));
  write(path("junk.pcd"), junk);
  expectRefused(path("junk.pcd"), "header");
  write(path("junk.ply"), junk);
  expectRefused(path("junk.ply"), "header");
  write(path("nodata.pcd"), "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n");
  expectRefused(path("nodata.pcd"), "no DATA");
  write(path("mismatch.pcd"), "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
  expectRefused(path("mismatch.pcd"), "SIZE");
  write(path("noend.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  expectRefused(path("noend.ply"), "end_header");
}

TEST_F(IoTest, RefusesTruncatedBinaryData) {
  skelgraph::savePcd(sampleCloud(100), path("t.pcd"));
  fs::resize_file(path("t.pcd"), fs::file_size(path("t.pcd")) - 20);
  expectRefused(path("t.pcd"), "truncated");
  skelgraph::savePly(sampleCloud(100), path("t.ply"));
  fs::resize_file(path("t.ply"), fs::file_size(path("t.ply")) - 5);
  expectRefused(path("t.ply"), "truncated");
}

TEST_F(IoTest, EveryCutOfABinaryFileIsRefused) {
  // Cuts anywhere in the header or the body: always a clean error, never a crash or garbage.
  skelgraph::savePcd(sampleCloud(50), path("full.pcd"));
  skelgraph::savePly(sampleCloud(50), path("full.ply"));
  for (const std::string name : {"full.pcd", "full.ply"}) {
    std::ifstream in(path(name), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string cut = path("cut" + name.substr(4));
    for (std::size_t n = 1; n < bytes.size(); n += 37) {
      write(cut, bytes.substr(0, n));
      EXPECT_THROW(skelgraph::loadPointCloud(cut), std::runtime_error) << name << " cut at " << n;
    }
  }
}

TEST_F(IoTest, RefusesHeaderPromisingMorePoints) {
  std::string body;
  for (int i = 0; i < 10 * 3; ++i) appendFloat(body, float(i));
  write(path("more.pcd"), pcdHeader("x y z", "4 4 4", "F F F", 1000, "binary") + body);
  expectRefused(path("more.pcd"), "promises 1000 points");
  write(path("more_ascii.pcd"),
        pcdHeader("x y z", "4 4 4", "F F F", 5, "ascii") + "1 2 3\n4 5 6\n");
  expectRefused(path("more_ascii.pcd"), "promises 5 points");
  write(path("more.ply"),
        "ply\nformat ascii 1.0\nelement vertex 9\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n1 2 3\n");
  expectRefused(path("more.ply"), "promises 9 vertices");
}

TEST_F(IoTest, RefusesMissingOrNonFloatCoordinates) {
  write(path("abc.pcd"), pcdHeader("a b c", "4 4 4", "F F F", 1, "ascii") + "1 2 3\n");
  expectRefused(path("abc.pcd"), "no x/y/z fields");
  write(path("xy.pcd"), pcdHeader("x y", "4 4", "F F", 1, "ascii") + "1 2\n");
  expectRefused(path("xy.pcd"), "missing z");
  write(path("int.pcd"), pcdHeader("x y z", "4 4 4", "I F F", 1, "ascii") + "1 2 3\n");
  expectRefused(path("int.pcd"), "float32 or float64");
  write(path("noz.ply"),
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
        "property float y\nend_header\n1 2\n");
  expectRefused(path("noz.ply"), "no x/y/z fields");
  write(path("int.ply"),
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\n"
        "property float y\nproperty float z\nend_header\n1 2 3\n");
  expectRefused(path("int.ply"), "float32 or float64");
}

TEST_F(IoTest, RefusesZeroPointsNoFinitePointsAndHugeCoordinates) {
  write(path("zero.pcd"), pcdHeader("x y z", "4 4 4", "F F F", 0, "binary"));
  expectRefused(path("zero.pcd"), "zero points");
  write(path("zero.ply"),
        "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n");
  expectRefused(path("zero.ply"), "zero points");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  PointCloud nans;
  nans.points.assign(3, Vec3f(nan, 0, 0));
  skelgraph::savePcd(nans, path("nan.pcd"));
  expectRefused(path("nan.pcd"), "no finite points");
  PointCloud huge = sampleCloud(4);
  huge.points[2].x() = 1e30f;
  skelgraph::savePcd(huge, path("huge.pcd"));
  expectRefused(path("huge.pcd"), "1e6 m");
  skelgraph::savePly(huge, path("huge.ply"));
  expectRefused(path("huge.ply"), "1e6 m");
}

TEST_F(IoTest, LoadsTheSharedSampleMaps) {
  SKIP_WITHOUT_SAMPLE_MAP("geb079.pcd");
  SKIP_WITHOUT_SAMPLE_MAP("espeleo_cave.ply");
  using skelgraph::testing::sampleMap;
  LoadReport report;
  const PointCloud geb = skelgraph::loadPointCloud(sampleMap("geb079.pcd").string(), &report);
  EXPECT_EQ(geb.size(), 185673u);  // as its README says
  EXPECT_EQ(report.format, "pcd-binary");
  const skelgraph::Aabb box = skelgraph::boundingBox(geb);
  EXPECT_NEAR(box.min.x(), -8.0, 0.1);
  EXPECT_NEAR(box.max.x(), 30.9, 0.1);
  const PointCloud cave =
      skelgraph::loadPointCloud(sampleMap("espeleo_cave.ply").string(), &report);
  EXPECT_EQ(cave.size(), 19410u);  // mesh vertices
}
