// What a person sees first: in a building with a ceiling, `skelgraph view` opens its height
// slice under the ceiling (the slab of ceiling points would hide the graph from above) and
// `skelgraph render` leaves the ceiling's points out; `--slice all` shows every height.

#include "view_slice.hpp"

#include "skelgraph/graph.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/map_pipeline.hpp"

#include "shell_test_utils.hpp"
#include "temp_dir_test.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace {

using skelgraph::testing::readFile;
using skelgraph::testing::runShell;
using skelgraph::testing::shellQuote;
using skelgraph::view::defaultHeightSlice;

class ViewSliceTest : public skelgraph::testing::TempDirTest {
 protected:
  ViewSliceTest() : TempDirTest("skelgraph_view_slice_") {}

  void cli(const std::string& args) {
    const std::string log = path("cli.log");
    ASSERT_EQ(runShell(shellQuote(SKELGRAPH_CLI) + " " + args, log), 0) << args << "\n"
                                                                        << readFile(log);
  }
  // The data the page carries (<script id="sg-data">).
  nlohmann::json pageData(const std::string& html_file) {
    const std::string html = readFile(html_file);
    const std::string open = "<script type=\"application/json\" id=\"sg-data\">";
    const std::size_t begin = html.find(open);
    EXPECT_NE(begin, std::string::npos);
    const std::size_t start = begin + open.size();
    return nlohmann::json::parse(html.substr(start, html.find("</script>", start) - start));
  }
};

TEST_F(ViewSliceTest, OfficeOpensUnderTheCeilingWithTheWholeGraphInView) {
  const std::string map = shellQuote(path("office.pcd"));
  const std::string graph = shellQuote(path("graph.json"));
  cli("gen office -o " + map);
  cli("build " + map + " --preset machine_hall -o " + graph);
  // The floor and ceiling as `view` finds them (the map set-up `build` runs).
  const skelgraph::FloorCeiling layers =
      skelgraph::prepareMap(path("office.pcd"), skelgraph::preset("machine_hall")).layers;
  ASSERT_TRUE(layers.ceiling.has_value());
  ASSERT_TRUE(layers.floor.has_value());
  const double ceiling = *layers.ceiling;
  const double floor = *layers.floor;

  cli("view " + graph + " --map " + map + " -o " + shellQuote(path("view.html")));
  const nlohmann::json slice = pageData(path("view.html"))["slice"];
  ASSERT_TRUE(slice.is_object()) << slice.dump();
  EXPECT_TRUE(slice["min"].is_null()) << "the floor stays in view: " << slice.dump();
  const double top = slice["max"];
  EXPECT_LT(top, ceiling - 0.1);
  EXPECT_GT(top, floor + 1.0);
  // The slice hides the ceiling's points, not the graph.
  for (const skelgraph::Vertex& v : skelgraph::loadGraph(path("graph.json")).vertices)
    EXPECT_LT(v.position.z(), top);
  std::size_t above = 0;
  for (const skelgraph::Vec3f& p : skelgraph::loadPointCloud(path("office.pcd")).points)
    above += p.z() > top ? 1 : 0;
  EXPECT_GT(above, 1000u) << "no ceiling points were left out";

  cli("view " + graph + " --map " + map + " --slice all -o " + shellQuote(path("all.html")));
  EXPECT_TRUE(pageData(path("all.html"))["slice"].is_null());
  cli("view " + graph + " --map " + map + " --slice 0.5,1.5 -o " + shellQuote(path("band.html")));
  EXPECT_EQ(pageData(path("band.html"))["slice"], nlohmann::json({{"min", 0.5}, {"max", 1.5}}));

  // render: the default picture leaves the ceiling out, --slice all draws it.
  cli("render " + graph + " --map " + map + " -o " + shellQuote(path("default.png")));
  cli("render " + graph + " --map " + map + " --slice all -o " + shellQuote(path("all.png")));
  EXPECT_NE(readFile(path("default.png")), readFile(path("all.png")));
}

TEST(DefaultHeightSlice, OnlyUnderADetectedCeiling) {
  skelgraph::SkeletonGraph graph;
  graph.addVertex(skelgraph::VertexKind::Node, {0, 0, 1.0});
  skelgraph::FloorCeiling layers;
  layers.floor = 0.0;
  EXPECT_FALSE(defaultHeightSlice(layers, graph).has_value()) << "no ceiling, nothing hidden";
  layers.ceiling = 3.0;
  const auto slice = defaultHeightSlice(layers, graph);
  ASSERT_TRUE(slice.has_value());
  EXPECT_DOUBLE_EQ(slice->max, 3.0 - skelgraph::view::kSliceBelowCeiling);
  EXPECT_FALSE(slice->contains(3.0));
  EXPECT_TRUE(slice->contains(-1.0));  // the floor and below stay in view
}

TEST(DefaultHeightSlice, NeverCutsOffAVertex) {
  skelgraph::SkeletonGraph graph;
  graph.addVertex(skelgraph::VertexKind::Gate, {0, 0, 2.9});
  skelgraph::FloorCeiling layers;
  layers.floor = 0.0;
  layers.ceiling = 3.0;
  const auto slice = defaultHeightSlice(layers, graph);
  ASSERT_TRUE(slice.has_value());
  EXPECT_TRUE(slice->contains(2.9));
}

TEST(DefaultHeightSlice, NoneWhenTheBandWouldEndUnderTheFloor) {
  skelgraph::SkeletonGraph graph;  // no vertices
  skelgraph::FloorCeiling layers;
  layers.floor = 1.0;
  layers.ceiling = 1.1;
  EXPECT_FALSE(defaultHeightSlice(layers, graph).has_value());
}

}  // namespace
