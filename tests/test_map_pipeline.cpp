// The library's build pipeline (map_pipeline.hpp): a file and the same points give the same
// graph, the meta and timings are the library's, errors name the map and no CLI flag, and
// reading maps leaves process-wide state (std::cerr, PCL's verbosity) as it was.

#include "temp_dir_test.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <pcl/console/print.h>

#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using skelgraph::MapBuildOptions;
using skelgraph::MapBuildResult;
using skelgraph::PointCloud;

class MapPipelineTest : public skelgraph::testing::TempDirTest {
 protected:
  MapPipelineTest() : TempDirTest("skelgraph_pipeline_") {}

  void SetUp() override {
    TempDirTest::SetUp();
    skelgraph::SceneOptions options;
    options.size = 12;
    scene_ = skelgraph::generateScene("maze", options);
    skelgraph::savePcd(scene_.cloud, path("maze.pcd"));
  }

  skelgraph::Scene scene_;
};

std::vector<std::string> timingNames(const skelgraph::SkeletonGraph& graph) {
  std::vector<std::string> names;
  for (const auto& [name, value] : graph.meta.timings_s)
    if (name.find('.') == std::string::npos) names.push_back(name);
  return names;
}

// Collects what is written to std::cerr while it lives (the test's own swap, not the library's).
class CerrCapture {
 public:
  CerrCapture() : saved_(std::cerr.rdbuf(captured_.rdbuf())) {}
  ~CerrCapture() { std::cerr.rdbuf(saved_); }
  CerrCapture(const CerrCapture&) = delete;
  CerrCapture& operator=(const CerrCapture&) = delete;
  std::string text() const { return captured_.str(); }

 private:
  std::ostringstream captured_;
  std::streambuf* saved_;
};

}  // namespace

TEST_F(MapPipelineTest, AFileAndItsPointsGiveTheSameGraph) {
  const auto params = skelgraph::preset("maze");
  const MapBuildResult from_file = skelgraph::buildFromFile(path("maze.pcd"), params);
  const MapBuildResult from_points =
      skelgraph::buildFromPoints(scene_.cloud, params, {}, path("maze.pcd"));
  EXPECT_EQ(skelgraph::graphToJson(from_file.graph, false),
            skelgraph::graphToJson(from_points.graph, false));
  EXPECT_EQ(from_file.graph.meta.map, path("maze.pcd"));
  EXPECT_EQ(from_file.graph.meta.backend, "kdtree");
  EXPECT_EQ(from_file.backend.name, "kdtree");
  EXPECT_EQ(from_file.map.report.format, "pcd-binary");
  EXPECT_EQ(from_file.map.cloud.size(), scene_.cloud.size());
  // Without bounds: the suggested ones (floor to ceiling), as `skelgraph build` takes them.
  EXPECT_EQ(from_file.graph.meta.bounds.min, from_file.map.suggested_bounds.min);
  EXPECT_EQ(from_file.graph.meta.bounds.max, from_file.map.suggested_bounds.max);
  const std::vector<std::string> expected{"load", "index", "start_search", "expansion", "total"};
  EXPECT_EQ(timingNames(from_file.graph), expected);
  double parts = 0, total = 0;
  for (const auto& [name, value] : from_file.graph.meta.timings_s) {
    if (name == "total") total = value;
    if (name == "load" || name == "index" || name == "start_search" || name == "expansion")
      parts += value;
  }
  EXPECT_GE(total, parts * 0.999);
}

TEST_F(MapPipelineTest, OptionsReachTheBuild) {
  MapBuildOptions options;
  options.bounds = scene_.bounds;
  options.start = scene_.start;
  options.backend = skelgraph::BackendKind::Grid;
  options.map_name = "named";
  const MapBuildResult result =
      skelgraph::buildFromFile(path("maze.pcd"), skelgraph::preset("maze"), options);
  EXPECT_EQ(result.graph.meta.map, "named");
  EXPECT_EQ(result.graph.meta.backend, "grid");
  EXPECT_EQ(result.graph.meta.bounds.min, scene_.bounds.min);
  EXPECT_EQ(result.graph.meta.start, scene_.start);
  const std::vector<std::string> expected{"load", "index", "expansion", "total"};
  EXPECT_EQ(timingNames(result.graph), expected);  // a given start needs no search
}

TEST_F(MapPipelineTest, ErrorsNameTheMapAndNoFlag) {
  MapBuildOptions options;
  options.start = skelgraph::Vec3(1e3, 0, 1);  // outside the bounds
  try {
    skelgraph::buildFromFile(path("maze.pcd"), skelgraph::preset("maze"), options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path("maze.pcd") + ": ", 0), 0u) << e.what();
  }
  EXPECT_THROW(skelgraph::buildFromPoints(PointCloud{}, skelgraph::SkeletonParams{}),
               std::invalid_argument);
  // A plane of points: nowhere to start, said of the named map in the library's words.
  PointCloud flat;
  for (int i = 0; i < 10; ++i) flat.points.emplace_back(float(i), float(i % 3), 0.f);
  try {
    skelgraph::buildFromPoints(flat, skelgraph::SkeletonParams{}, {}, "flat");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("flat: ", 0), 0u) << message;
    EXPECT_EQ(message.find("--"), std::string::npos) << message;
  }
  for (const auto& parse :
       {+[] { skelgraph::parseBackend("fast"); }, +[] { skelgraph::parseUnknownSpace("maybe"); }}) {
    try {
      parse();
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    }
  }
  MapBuildOptions tight;
  tight.setup.memory_limit_bytes = 1 << 10;
  try {
    skelgraph::buildFromFile(path("maze.pcd"), skelgraph::preset("maze"), tight);
    FAIL() << "expected MemoryLimitError";
  } catch (const skelgraph::MemoryLimitError& e) {
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
}

// A closed room of points 0.3 m apart: at a margin of 0.1 m free space leaks between them
// and no start is found inside; the error says why and what margin closes the gaps, and
// that margin builds.
TEST_F(MapPipelineTest, NoStartOnACoarseMapNamesTheMarginThatClosesIt) {
  PointCloud room;
  const auto add = [&](double x, double y, double z) {
    room.points.emplace_back(float(x), float(y), float(z));
  };
  for (double u = 0; u <= 6 + 1e-9; u += 0.3)
    for (double v = 0; v <= 6 + 1e-9; v += 0.3) {
      add(u, v, 0);
      add(u, v, 3);
    }
  for (double s = 0; s <= 6 + 1e-9; s += 0.3)
    for (double w = 0; w <= 3 + 1e-9; w += 0.3) {
      add(s, 0, w);
      add(s, 6, w);
      add(0, s, w);
      add(6, s, w);
    }
  skelgraph::SkeletonParams params = skelgraph::preset("machine_hall");
  params.search_margin = 0.1;
  try {
    skelgraph::buildFromPoints(room, params, {}, "room");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no free start point"), std::string::npos) << message;
    EXPECT_NE(message.find("0.3 m apart"), std::string::npos) << message;
    EXPECT_NE(message.find("at least 0.22 m"), std::string::npos) << message;
  }
  params.search_margin = 0.22;
  EXPECT_GT(skelgraph::buildFromPoints(room, params, {}, "room").graph.vertices.size(), 0u);
}

TEST_F(MapPipelineTest, ReadingMapsLeavesProcessStateAlone) {
  octomap::OcTree tree(0.1);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) tree.updateNode(octomap::point3d(0.1f * i, 0.1f * j, 0.f), true);
  ASSERT_TRUE(tree.writeBinary(path("m.bt")));
  ASSERT_TRUE(tree.write(path("m.ot")));
  octomap::ColorOcTree color(0.2);
  color.updateNode(octomap::point3d(0.1f, 0.1f, 0.1f), true);
  ASSERT_TRUE(color.write(path("c.ot")));
  // A header line liboctomap's own reader would warn about on std::cerr.
  {
    std::ostringstream original;
    tree.writeBinary(original);
    std::string bytes = original.str();
    bytes.insert(bytes.find("res "), "comment_keyword 1\n");
    write(path("extra.bt"), bytes);
  }
  write(path("bad.pcd"), "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\n");  // PCL would complain

  const auto verbosity = pcl::console::L_DEBUG;
  pcl::console::setVerbosityLevel(verbosity);
  std::streambuf* const cerr_buffer = std::cerr.rdbuf();
  {
    const CerrCapture capture;
    for (const char* name : {"m.bt", "m.ot", "c.ot", "extra.bt", "maze.pcd"})
      EXPECT_FALSE(skelgraph::loadMap(path(name)).empty()) << name;
    EXPECT_THROW(skelgraph::loadMap(path("bad.pcd")), std::runtime_error);
    EXPECT_EQ(capture.text(), "");
  }
  EXPECT_EQ(std::cerr.rdbuf(), cerr_buffer);
  EXPECT_EQ(pcl::console::getVerbosityLevel(), verbosity);  // put back after each read
  pcl::console::setVerbosityLevel(pcl::console::L_INFO);
}
