// `skelgraph view`: the page for a small generated maze (gen, build, plan, view through the
// real CLI) is opened from disk in headless Chromium. Any console error or uncaught
// exception fails the test; the screenshot must show the scene with the edge and path
// colours. Skipped where /usr/bin/chromium is missing (scripts/setup.sh installs it).

#include "view_html.hpp"

#include "skelgraph/graph.hpp"
#include "skelgraph/graph_io.hpp"

#include "png_decode.hpp"
#include "shell_test_utils.hpp"

#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using skelgraph::testing::readFile;
using skelgraph::testing::runShell;
using skelgraph::testing::shellQuote;

constexpr const char* kChromium = "/usr/bin/chromium";

// The page's colours (viewer/view.js, COLOURS) and background.
struct Colour {
  int r, g, b;
};
constexpr Colour kBackground{0x0f, 0x13, 0x1a};
constexpr Colour kEdge{0xd9, 0xde, 0xe7};
constexpr Colour kPath{0xff, 0x3d, 0x8b};

using Screenshot = skelgraph::testing::DecodedPng<Colour>;

Screenshot decodePng(const std::string& bytes) {
  return skelgraph::testing::decodePng<Colour>(bytes);
}

bool close(Colour a, Colour b, int tolerance) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
         std::abs(a.b - b.b) <= tolerance;
}

class ViewerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::path(::testing::TempDir()) / "skelgraph_viewer_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    if (HasFailure()) {
      std::fprintf(stderr, "viewer test files kept in %s\n", dir_.c_str());
      return;
    }
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  int cli(const std::string& args, const std::string& log_name) {
    return runShell(shellQuote(SKELGRAPH_CLI) + " " + args, dir_ / log_name);
  }
  std::string log(const std::string& name) const { return readFile(dir_ / name); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(ViewerTest, MazePageRendersInHeadlessChromiumWithoutErrors) {
  if (!fs::exists(kChromium)) {
    GTEST_SKIP() << kChromium << " is missing: install Debian's chromium package "
                 << "(scripts/setup.sh does) to run the viewer test";
  }
  ASSERT_EQ(cli("gen maze --size 12 --seed 3 -o " + shellQuote(file("maze.pcd")), "gen.log"), 0)
      << log("gen.log");
  ASSERT_EQ(cli("build " + shellQuote(file("maze.pcd")) + " --preset maze -o " +
                    shellQuote(file("graph.json")),
                "build.log"),
            0)
      << log("build.log");

  // A query between the two vertices of the largest component farthest apart.
  const skelgraph::SkeletonGraph graph = skelgraph::loadGraph(file("graph.json"));
  ASSERT_GE(graph.vertices.size(), 4u);
  std::vector<std::uint32_t> component;
  const std::size_t components = graph.connectedComponents(&component);
  std::vector<std::size_t> size(components, 0);
  for (auto c : component) ++size[c];
  std::uint32_t largest = 0;
  for (std::uint32_t c = 0; c < components; ++c)
    if (size[c] > size[largest]) largest = c;
  std::uint32_t from = 0, to = 0;
  double best = -1;
  for (std::uint32_t i = 0; i < graph.vertices.size(); ++i)
    for (std::uint32_t j = i + 1; j < graph.vertices.size(); ++j) {
      if (component[i] != largest || component[j] != largest) continue;
      const double d = (graph.vertices[i].position - graph.vertices[j].position).norm();
      if (d > best) {
        best = d;
        from = i;
        to = j;
      }
    }
  auto xyz = [&](std::uint32_t v) {
    const auto& p = graph.vertices[v].position;
    std::ostringstream s;
    s.precision(17);
    s << p.x() << "," << p.y() << "," << p.z();
    return s.str();
  };
  ASSERT_EQ(
      cli("plan " + shellQuote(file("graph.json")) + " --map " + shellQuote(file("maze.pcd")) +
              " --from " + xyz(from) + " --to " + xyz(to) + " -o " + shellQuote(file("path.json")),
          "plan.log"),
      0)
      << log("plan.log");
  ASSERT_NE(log("path.json").find("\"found\": true"), std::string::npos) << log("path.json");

  ASSERT_EQ(cli("view " + shellQuote(file("graph.json")) + " --map " +
                    shellQuote(file("maze.pcd")) + " --path " + shellQuote(file("path.json")) +
                    " --polyhedra -o " + shellQuote(file("view.html")),
                "view.log"),
            0)
      << log("view.log");
  const std::string html = log("view.html");
  ASSERT_GT(html.size(), 100000u);
  // Self-contained: nothing is fetched from anywhere.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);

  // Headless Chromium, fresh profile, no network services, software WebGL (SwiftShader:
  // without a GPU Chromium asks for --enable-unsafe-swiftshader to allow it).
  const fs::path profile = dir_ / "profile";
  const fs::path shot = dir_ / "screenshot.png";
  const std::string chromium =
      std::string("timeout 120 ") + kChromium +
      " --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --disable-quic"
      " --no-first-run --disable-background-networking --disable-component-update"
      " --disable-sync --user-data-dir=" +
      shellQuote(profile.string()) +
      " --enable-logging=stderr --v=0 --screenshot=" + shellQuote(shot.string()) +
      " --window-size=1000,800 --virtual-time-budget=5000 " +
      shellQuote("file://" + fs::absolute(dir_ / "view.html").string());
  const int status = runShell(chromium, dir_ / "chromium.log");
  const std::string chromium_log = log("chromium.log");
  ASSERT_EQ(status, 0) << chromium_log;

  // Chromium logs every console message as INFO:CONSOLE, whatever its level: the page marks
  // console.error with "ERROR", and uncaught exceptions read "Uncaught ...".
  std::istringstream lines(chromium_log);
  std::string errors;
  bool ready = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("CONSOLE") == std::string::npos) continue;
    if (line.find("ERROR") != std::string::npos || line.find("Uncaught") != std::string::npos)
      errors += line + "\n";
    if (line.find("skelgraph view: ready") != std::string::npos) ready = true;
  }
  EXPECT_TRUE(errors.empty()) << "console errors:\n" << errors;
  EXPECT_TRUE(ready) << "the page never reported ready:\n" << chromium_log;

  const Screenshot png = decodePng(readFile(shot));
  ASSERT_EQ(png.width, 1000);
  ASSERT_EQ(png.height, 800);
  // The scene, right of the panel (the panel is 264 px wide at 12 px from the left and shows
  // the legend swatches in the same colours).
  std::size_t scene = 0, not_background = 0, edge = 0, path = 0;
  std::set<int> colours;
  for (int y = 0; y < png.height; ++y)
    for (int x = 300; x < png.width; ++x) {
      const Colour c = png.at(x, y);
      ++scene;
      if (!close(c, kBackground, 6)) ++not_background;
      if (close(c, kEdge, 14)) ++edge;
      if (close(c, kPath, 14)) ++path;
      colours.insert((c.r << 16) | (c.g << 8) | c.b);
    }
  EXPECT_GT(not_background, scene / 20) << "the scene is (nearly) blank";
  EXPECT_GT(colours.size(), 50u) << "too few colours for points, graph and path";
  // Edges are 1 px lines, partly under the path: a small maze shows some 80-200 such pixels.
  EXPECT_GT(edge, 30u) << "no edge colour in the screenshot";
  EXPECT_GT(path, 100u) << "no path colour in the screenshot";
}

TEST(ViewHtml, SampleIndicesAreAFixedSortedSubset) {
  const auto all = skelgraph::view::sampleIndices(10, 20);
  ASSERT_EQ(all.size(), 10u);
  EXPECT_EQ(all.back(), 9u);
  const auto some = skelgraph::view::sampleIndices(100000, 1234);
  ASSERT_EQ(some.size(), 1234u);
  EXPECT_TRUE(std::is_sorted(some.begin(), some.end()));
  EXPECT_EQ(std::adjacent_find(some.begin(), some.end()), some.end());
  EXPECT_EQ(some, skelgraph::view::sampleIndices(100000, 1234));
  // Spread over the whole range, not a prefix.
  EXPECT_GT(some.back(), 90000u);
  EXPECT_LT(some.front(), 1000u);
}

TEST(ViewHtml, Base64) {
  EXPECT_EQ(skelgraph::view::base64(""), "");
  EXPECT_EQ(skelgraph::view::base64("f"), "Zg==");
  EXPECT_EQ(skelgraph::view::base64("fo"), "Zm8=");
  EXPECT_EQ(skelgraph::view::base64("foo"), "Zm9v");
  EXPECT_EQ(skelgraph::view::base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(ViewHtml, PageIsSelfContainedAndScriptSafe) {
  skelgraph::SkeletonGraph graph;
  graph.addVertex(skelgraph::VertexKind::Node, {0, 0, 0});
  graph.addVertex(skelgraph::VertexKind::Gate, {1, 0, 0});
  graph.addEdge(0, 1);
  graph.meta.map = "</script><script>alert(1)</script>";
  skelgraph::view::ViewInput input;
  input.graph = &graph;
  input.title = "a <b> & c";
  const std::string html = skelgraph::view::makeViewHtml(input);
  EXPECT_NE(html.find("<title>a &lt;b&gt; &amp; c</title>"), std::string::npos);
  // The map name is data, never markup: one closing tag per script element.
  std::size_t scripts = 0, closes = 0;
  for (std::size_t p = html.find("<script"); p != std::string::npos;
       p = html.find("<script", p + 1))
    ++scripts;
  for (std::size_t p = html.find("</script"); p != std::string::npos;
       p = html.find("</script", p + 1))
    ++closes;
  EXPECT_EQ(scripts, closes);
  EXPECT_EQ(scripts, 5u);
  EXPECT_EQ(html.find("{{"), std::string::npos) << "a template placeholder was left";
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

}  // namespace
