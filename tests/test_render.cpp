// `skelgraph render`: a tiny hand-made graph and map are drawn to PNG; the PNG is decoded
// with libpng here and its pixels are checked where the projection puts the edges, nodes,
// gates and path, and away from everything (background). The CLI must write the same bytes
// as the library, every time.

#include "render_image.hpp"
#include "view_inputs.hpp"

#include "skelgraph/graph.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"

#include "png_decode.hpp"
#include "shell_test_utils.hpp"

#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using skelgraph::Vec3;
using skelgraph::render::Rgb;
namespace palette = skelgraph::render::palette;

namespace {

using skelgraph::testing::readFile;
using skelgraph::testing::runShell;
using skelgraph::testing::shellQuote;

using DecodedPng = skelgraph::testing::DecodedPng<Rgb>;

DecodedPng decodePng(const std::string& bytes) {
  return skelgraph::testing::decodePng<Rgb>(bytes);
}

int runCli(const std::string& args, const fs::path& log) {
  return runShell(shellQuote(SKELGRAPH_CLI) + " " + args, log);
}

std::string str(Rgb c) {
  return "(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}

/// Whether `colour` occurs within `radius` px of pixel (x, y).
bool colourNear(const DecodedPng& img, double fx, double fy, Rgb colour, int radius = 1) {
  const int x = int(std::floor(fx)), y = int(std::floor(fy));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int px = x + dx, py = y + dy;
      if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
      if (img.at(px, py) == colour) return true;
    }
  return false;
}

// The scene: a wall of points along y = 0 (z from 0 to 2), a node at (1, 1, 1) joined to a
// gate at (5, 1, 1) joined to a node at (5, 4, 1.5), and a path from (1, 2.5) to (4, 2.5)
// to (4, 3.5). The square around (2.5, 4) holds nothing.
class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    graph_.addVertex(skelgraph::VertexKind::Node, {1, 1, 1}, 1.0);
    graph_.addVertex(skelgraph::VertexKind::Gate, {5, 1, 1}, 1.0);
    graph_.addVertex(skelgraph::VertexKind::Node, {5, 4, 1.5}, 1.0);
    graph_.addEdge(0, 1);
    graph_.addEdge(1, 2);
    graph_.meta.map = "hand-made";
    for (int i = 0; i <= 60; ++i)
      for (int k = 0; k <= 20; ++k) cloud_.points.emplace_back(0.1f * i, 0.0f, 0.1f * k);
    cloud_.points.emplace_back(0.0f, 5.0f, 0.0f);  // corner: the map spans 6 m x 5 m
    path_ = {{1, 2.5, 1}, {4, 2.5, 1}, {4, 3.5, 1}};
    std::string pattern = (fs::path(::testing::TempDir()) / "skelgraph_render_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  skelgraph::render::RenderOutput draw(skelgraph::render::View view, int width) const {
    skelgraph::render::RenderScene scene;
    scene.graph = &graph_;
    scene.cloud = &cloud_;
    scene.path = path_;
    return skelgraph::render::renderScene(scene, {view, width});
  }

  skelgraph::SkeletonGraph graph_;
  skelgraph::PointCloud cloud_;
  std::vector<Vec3> path_;
  fs::path dir_;
};

TEST_F(RenderTest, TopViewPixelsAreWhereTheProjectionPutsThem) {
  const auto out = draw(skelgraph::render::View::Top, 600);
  const DecodedPng png = decodePng(skelgraph::render::encodePng(out.image));
  ASSERT_EQ(png.width, 600);
  ASSERT_EQ(png.height, out.image.height);
  // 6 m wide at 600 px less padding: about 96 px per metre; the 5 m height plus a footer.
  EXPECT_NEAR(out.projection.scale, (600 - 2 * 12) / 6.0, 1e-9);
  EXPECT_GT(png.height, int(5 * out.projection.scale));
  EXPECT_LT(png.height, int(5 * out.projection.scale) + 120);

  const auto& proj = out.projection;
  auto check = [&](const Vec3& p, Rgb colour, const char* what) {
    const auto xy = proj.toImage(p);
    EXPECT_TRUE(colourNear(png, xy[0], xy[1], colour))
        << what << " colour " << str(colour) << " missing near pixel (" << xy[0] << ", " << xy[1]
        << "), found " << str(png.at(int(xy[0]), int(xy[1])));
  };
  check({3, 1, 1}, palette::edge, "edge (node-gate)");
  check({5, 2.2, 1}, palette::edge, "edge (gate-node)");
  check({1, 1, 1}, palette::node, "node");
  check({5, 4, 1.5}, palette::node, "node");
  check({5, 1, 1}, palette::gate, "gate");
  check({2.5, 2.5, 1}, palette::path, "path");
  check({4, 3, 1}, palette::path, "path");

  // Away from everything: background only (a 0.8 m square around (2.5, 4)).
  const auto c = proj.toImage({2.5, 4, 1});
  const int r = int(0.4 * proj.scale);
  for (int y = int(c[1]) - r; y <= int(c[1]) + r; ++y)
    for (int x = int(c[0]) - r; x <= int(c[0]) + r; ++x)
      ASSERT_EQ(png.at(x, y), palette::background) << "pixel " << x << "," << y;

  // The wall of points along y = 0: coloured dots, neither background nor graph colours.
  const auto w = proj.toImage({3, 0, 0});
  const Rgb wall = png.at(int(w[0]), int(w[1]));
  EXPECT_NE(wall, palette::background);
  EXPECT_NE(wall, palette::edge);
  // Coloured by the mean height of the points there (z = 1, mid-ramp: green), lightened.
  EXPECT_GT(wall.g, wall.r) << str(wall);
  EXPECT_GT(wall.g, wall.b) << str(wall);
  EXPECT_GT(std::min({wall.r, wall.g, wall.b}), 60) << "lighter than the graph: " << str(wall);
}

TEST_F(RenderTest, SideViewLooksAlongY) {
  const auto out = draw(skelgraph::render::View::Side, 800);
  const DecodedPng png = decodePng(skelgraph::render::encodePng(out.image));
  ASSERT_EQ(png.width, 800);
  const auto& proj = out.projection;
  // x right, z up: the node at z = 1.5 is above the one at z = 1.
  const auto a = proj.toImage({1, 1, 1});
  const auto b = proj.toImage({5, 4, 1.5});
  EXPECT_LT(b[1], a[1]);
  EXPECT_TRUE(colourNear(png, b[0], b[1], palette::node));
  // The path's start marker (1, 2.5, 1) covers the node at (1, 1, 1): the path is drawn last.
  EXPECT_TRUE(colourNear(png, a[0], a[1], palette::path));
  const auto g = proj.toImage({5, 1, 1});
  EXPECT_TRUE(colourNear(png, g[0], g[1], palette::gate));
  // The path runs at z = 1 from x = 1 to x = 4, in front of the edge at z = 1 (drawn last).
  EXPECT_TRUE(
      colourNear(png, proj.toImage({2.5, 0, 1})[0], proj.toImage({2.5, 0, 1})[1], palette::path));
}

TEST_F(RenderTest, SameInputsSameBytesAndTheCliAgrees) {
  const fs::path graph = dir_ / "graph.json";
  const fs::path map = dir_ / "map.ply";
  const fs::path path = dir_ / "path.json";
  skelgraph::saveGraph(graph_, graph.string());
  skelgraph::savePly(cloud_, map.string());
  {
    std::ofstream out(path);
    out << R"({"paths": [{"found": true, "waypoints": [[1, 2.5, 1], [4, 2.5, 1], [4, 3.5, 1]]}]})";
  }
  const std::string args = shellQuote(graph.string()) + " --map " + shellQuote(map.string()) +
                           " --path " + shellQuote(path.string()) + " --width 640";
  ASSERT_EQ(
      runCli("render " + args + " -o " + shellQuote((dir_ / "a.png").string()), dir_ / "a.log"), 0)
      << readFile(dir_ / "a.log");
  ASSERT_EQ(
      runCli("render " + args + " -o " + shellQuote((dir_ / "b.png").string()), dir_ / "b.log"), 0)
      << readFile(dir_ / "b.log");
  const std::string a = readFile(dir_ / "a.png");
  EXPECT_EQ(a, readFile(dir_ / "b.png"));

  // The library on the files as the CLI read them gives the same bytes.
  const skelgraph::SkeletonGraph loaded = skelgraph::loadGraph(graph.string());
  const skelgraph::PointCloud cloud = skelgraph::loadPointCloud(map.string());
  skelgraph::render::RenderScene scene;
  scene.graph = &loaded;
  scene.cloud = &cloud;
  scene.path = skelgraph::view::loadPathWaypoints(path.string());
  const auto out = skelgraph::render::renderScene(scene, {skelgraph::render::View::Top, 640});
  EXPECT_EQ(a, skelgraph::render::encodePng(out.image));
  const DecodedPng png = decodePng(a);
  EXPECT_EQ(png.width, 640);
  EXPECT_EQ(png.height, out.image.height);
}

TEST_F(RenderTest, BadArgumentsFailWithoutWritingAFile) {
  const fs::path graph = dir_ / "graph.json";
  const fs::path map = dir_ / "map.ply";
  skelgraph::saveGraph(graph_, graph.string());
  skelgraph::savePly(cloud_, map.string());
  const fs::path png = dir_ / "bad.png";
  const std::string base = "render " + shellQuote(graph.string()) + " --map " +
                           shellQuote(map.string()) + " -o " + shellQuote(png.string());
  EXPECT_NE(runCli(base + " --view diagonal", dir_ / "1.log"), 0);
  EXPECT_NE(runCli(base + " --width 10", dir_ / "2.log"), 0);
  {
    std::ofstream out(dir_ / "nopath.json");
    out << R"({"paths": [{"found": false, "reason": "unreachable"}]})";
  }
  EXPECT_EQ(runCli(base + " --path " + shellQuote((dir_ / "nopath.json").string()), dir_ / "3.log"),
            2);
  EXPECT_NE(readFile(dir_ / "3.log").find("unreachable"), std::string::npos)
      << readFile(dir_ / "3.log");
  EXPECT_FALSE(fs::exists(png));
}

TEST(RenderScene, RejectsBadWidthAndEmptyScenes) {
  skelgraph::SkeletonGraph empty;
  skelgraph::render::RenderScene scene;
  scene.graph = &empty;
  EXPECT_THROW(skelgraph::render::renderScene(scene), std::invalid_argument);
  empty.addVertex(skelgraph::VertexKind::Node, {0, 0, 0});
  EXPECT_THROW(skelgraph::render::renderScene(scene, {skelgraph::render::View::Top, 50}),
               std::invalid_argument);
  // A single vertex is a scene: a small square in the middle.
  const auto out = skelgraph::render::renderScene(scene, {skelgraph::render::View::Top, 300});
  const auto c = out.projection.toImage({0, 0, 0});
  EXPECT_EQ(out.image.at(int(c[0]), int(c[1])), palette::node);
}

}  // namespace
