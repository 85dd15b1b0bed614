// The graph value type and its JSON file: structure queries, lossless round trips,
// deterministic bytes, strict reading and atomic writes.

#include "skelgraph/graph.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace skelgraph {
namespace {

using Json = nlohmann::ordered_json;

template <typename Exception, typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const Exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

void expectSameGraph(const SkeletonGraph& a, const SkeletonGraph& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i].kind, b.vertices[i].kind) << i;
    EXPECT_EQ(a.vertices[i].position, b.vertices[i].position) << i;
    EXPECT_EQ(a.vertices[i].clearance, b.vertices[i].clearance) << i;
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_EQ(a.edges[i].source, b.edges[i].source) << i;
    EXPECT_EQ(a.edges[i].target, b.edges[i].target) << i;
    EXPECT_EQ(a.edges[i].length, b.edges[i].length) << i;
  }
  EXPECT_EQ(a.meta.map, b.meta.map);
  EXPECT_EQ(a.meta.bounds.min, b.meta.bounds.min);
  EXPECT_EQ(a.meta.bounds.max, b.meta.bounds.max);
  EXPECT_EQ(a.meta.start, b.meta.start);
  EXPECT_EQ(a.meta.params, b.meta.params);
  EXPECT_EQ(a.meta.timings_s, b.meta.timings_s);
  EXPECT_EQ(a.meta.stats, b.meta.stats);
  EXPECT_EQ(a.meta.complete, b.meta.complete);
  EXPECT_EQ(a.meta.version, b.meta.version);
}

// Four vertices on a path 0-1-2 plus an isolated gate 3, with awkward doubles and full meta.
SkeletonGraph sampleGraph() {
  SkeletonGraph g;
  g.addVertex(VertexKind::Node, Vec3(0.1 + 0.2, -1.5, 1e-300), 0.7);
  g.addVertex(VertexKind::Gate, Vec3(1.0 / 3.0, 2.0, 3.0), 0.25);
  g.addVertex(VertexKind::Node, Vec3(4.0, 5.0, -6.125), 1.0 / 7.0);
  g.addVertex(VertexKind::Gate, Vec3(-1e6, 123456.789, 0.0), 0);
  g.addEdge(1, 0);
  g.addEdge(1, 2);
  g.meta.map = "maps/h\u00e9llo \"quoted\"\\path.pcd";
  g.meta.bounds.min = Vec3(-10, -10.5, 0);
  g.meta.bounds.max = Vec3(10, 10.5, 3.3);
  g.meta.start = Vec3(0.5, 0.25, 1.2);
  g.meta.params = paramValuesJson(preset("machine_hall"));
  g.meta.timings_s = {{"load", 0.0123}, {"expansion", 1.5}, {"total", 1.5123}};
  g.meta.stats = {{"repairs", 2}, {"rejected_frontiers", 17}};
  g.meta.complete = false;
  g.meta.version = "0.1.0";
  return g;
}

class GraphFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("skelgraph_graph_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::vector<std::string> filesInDir() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  std::filesystem::path dir_;
};

TEST(Graph, KindNames) {
  EXPECT_STREQ(toString(VertexKind::Node), "node");
  EXPECT_STREQ(toString(VertexKind::Gate), "gate");
}

TEST(Graph, AddVertexAndEdge) {
  SkeletonGraph g;
  EXPECT_EQ(g.addVertex(VertexKind::Node, Vec3(0, 0, 0), 1.0), 0u);
  EXPECT_EQ(g.addVertex(VertexKind::Gate, Vec3(3, 4, 0)), 1u);
  EXPECT_EQ(g.vertices[1].clearance, 0.0);
  g.addEdge(1, 0);
  ASSERT_EQ(g.edges.size(), 1u);
  EXPECT_EQ(g.edges[0].source, 0u);
  EXPECT_EQ(g.edges[0].target, 1u);
  EXPECT_DOUBLE_EQ(g.edges[0].length, 5.0);

  const GraphCounts c = g.counts();
  EXPECT_EQ(c.nodes, 1u);
  EXPECT_EQ(c.gates, 1u);
  EXPECT_EQ(c.edges, 1u);
}

TEST(Graph, AddEdgeRejectsSelfLoopsAndBadIds) {
  SkeletonGraph g;
  g.addVertex(VertexKind::Node, Vec3::Zero());
  g.addVertex(VertexKind::Node, Vec3::Ones());
  EXPECT_THROW(g.addEdge(1, 1), std::invalid_argument);
  EXPECT_THROW(g.addEdge(0, 2), std::invalid_argument);
  EXPECT_THROW(g.addEdge(7, 0), std::invalid_argument);
  EXPECT_TRUE(g.edges.empty());
}

TEST(Graph, DeduplicateEdgesKeepsFirstInOrder) {
  SkeletonGraph g;
  for (int i = 0; i < 4; ++i) g.addVertex(VertexKind::Node, Vec3(i, 0, 0));
  g.addEdge(0, 1);
  g.addEdge(2, 3);
  g.addEdge(1, 0);
  g.addEdge(1, 2);
  g.addEdge(3, 2);
  EXPECT_EQ(g.deduplicateEdges(), 2u);
  ASSERT_EQ(g.edges.size(), 3u);
  EXPECT_EQ(g.edges[0].source, 0u);
  EXPECT_EQ(g.edges[1].source, 2u);
  EXPECT_EQ(g.edges[2].source, 1u);
  EXPECT_EQ(g.deduplicateEdges(), 0u);
}

TEST(Graph, Adjacency) {
  SkeletonGraph g = sampleGraph();
  g.edges.push_back(Edge{0, 1, 1.0});  // a repeat pushed by hand shows up once
  const auto adjacency = g.adjacency();
  ASSERT_EQ(adjacency.size(), 4u);
  EXPECT_EQ(adjacency[0], std::vector<std::uint32_t>({1}));
  EXPECT_EQ(adjacency[1], std::vector<std::uint32_t>({0, 2}));
  EXPECT_EQ(adjacency[2], std::vector<std::uint32_t>({1}));
  EXPECT_TRUE(adjacency[3].empty());
}

TEST(Graph, ConnectedComponents) {
  SkeletonGraph g;
  for (int i = 0; i < 7; ++i) g.addVertex(VertexKind::Node, Vec3(i, 0, 0));
  // {0, 4, 5}, {1, 3}, {2}, {6}; edges listed so the roots are not the lowest ids at first.
  g.addEdge(5, 4);
  g.addEdge(3, 1);
  g.addEdge(4, 0);
  std::vector<std::uint32_t> component;
  EXPECT_EQ(g.connectedComponents(&component), 4u);
  EXPECT_EQ(component, std::vector<std::uint32_t>({0, 1, 2, 1, 0, 0, 3}));
  EXPECT_EQ(g.connectedComponents(), 4u);

  g.addEdge(2, 6);
  g.addEdge(6, 5);
  g.addEdge(1, 2);
  EXPECT_EQ(g.connectedComponents(&component), 1u);
  EXPECT_EQ(component, std::vector<std::uint32_t>(7, 0));

  EXPECT_EQ(SkeletonGraph().connectedComponents(), 0u);
}

TEST(GraphJson, RoundTripIsLossless) {
  const SkeletonGraph g = sampleGraph();
  const std::string text = graphToJson(g);
  expectSameGraph(graphFromJson(text), g);
  EXPECT_EQ(graphToJson(graphFromJson(text)), text);
}

// Bit patterns, not ==: -0.0 == 0.0 would hide a lost sign.
void expectBitEqual(double a, double b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << ": " << a << " vs " << b;
}

void expectBitIdentical(const SkeletonGraph& a, const SkeletonGraph& b) {
  expectSameGraph(a, b);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      expectBitEqual(a.vertices[i].position[axis], b.vertices[i].position[axis], "position");
    }
    expectBitEqual(a.vertices[i].clearance, b.vertices[i].clearance, "clearance");
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    expectBitEqual(a.edges[i].length, b.edges[i].length, "length");
  }
  for (int axis = 0; axis < 3; ++axis) {
    expectBitEqual(a.meta.bounds.min[axis], b.meta.bounds.min[axis], "bounds.min");
    expectBitEqual(a.meta.bounds.max[axis], b.meta.bounds.max[axis], "bounds.max");
    expectBitEqual(a.meta.start[axis], b.meta.start[axis], "start");
  }
  ASSERT_EQ(a.meta.timings_s.size(), b.meta.timings_s.size());
  for (std::size_t i = 0; i < a.meta.timings_s.size(); ++i) {
    expectBitEqual(a.meta.timings_s[i].second, b.meta.timings_s[i].second, "timing");
  }
  ASSERT_EQ(a.meta.stats.size(), b.meta.stats.size());
  for (std::size_t i = 0; i < a.meta.stats.size(); ++i) {
    expectBitEqual(a.meta.stats[i].second, b.meta.stats[i].second, "stat");
  }
}

TEST(GraphJson, RoundTripKeepsEveryFieldBitExact) {
  // Awkward doubles everywhere a double is stored, and random finite bit patterns.
  const double awkward[] = {-0.0,
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            std::nextafter(1.0, 2.0),
                            0.1,
                            1e22,
                            9007199254740993.0};
  std::mt19937_64 bits(7);  // the engine's output is fixed by the standard
  std::vector<double> values(std::begin(awkward), std::end(awkward));
  while (values.size() < 400) {
    const double v = std::bit_cast<double>(bits());
    if (std::isfinite(v)) values.push_back(v);
  }
  // Positions and bounds must lie within 1e6 m (the reader refuses more): the same mantissa
  // bits with the exponent brought into range.
  const auto tame = [](double v) {
    return std::abs(v) <= 1e5 ? v : std::scalbn(v, -std::ilogb(v)) * 1024.0;
  };
  SkeletonGraph g;
  for (std::size_t i = 0; i + 3 < values.size(); i += 4) {
    g.addVertex(i % 8 == 0 ? VertexKind::Node : VertexKind::Gate,
                Vec3(tame(values[i]), tame(values[i + 1]), tame(values[i + 2])),
                std::abs(values[i + 3]));
  }
  for (std::uint32_t i = 1; i < g.vertices.size(); ++i) {
    g.edges.push_back(Edge{i - 1, i, std::abs(values[i])});  // lengths as given, not computed
  }
  g.meta = sampleGraph().meta;
  g.meta.bounds.min = Vec3(-std::abs(tame(values[4])) - 1, -std::abs(tame(values[7])) - 1,
                           -std::abs(tame(values[8])) - 1);
  g.meta.bounds.max = Vec3(std::abs(tame(values[5])) + 1, 0.1, std::abs(tame(values[6])) + 1);
  g.meta.start = Vec3(values[1], -0.0, tame(values[9]));
  g.meta.params.emplace_back("label", "\"a \\\"quoted\\\" text\"");
  g.meta.timings_s = {{"load", values[10]}, {"total", -0.0}};
  g.meta.stats = {{"big", values[4]}, {"tiny", values[1]}, {"neg", values[20]}};
  g.meta.complete = true;
  const std::string text = graphToJson(g);
  const SkeletonGraph back = graphFromJson(text);
  expectBitIdentical(back, g);
  EXPECT_EQ(graphToJson(back), text);
}

TEST(GraphJson, BuiltGraphRoundTripsBitExact) {
  SceneOptions options;
  options.size = 12;
  const Scene scene = generateScene("maze", options);
  PipelineOptions pipeline;
  pipeline.bounds = scene.bounds;
  pipeline.map_name = scene.name;
  const SkeletonGraph g = buildFromCloud(scene.cloud, preset(scene.preset), pipeline).graph;
  ASSERT_GT(g.edges.size(), 3u);
  ASSERT_FALSE(g.meta.timings_s.empty());
  ASSERT_FALSE(g.meta.params.empty());
  const std::string text = graphToJson(g);
  const SkeletonGraph back = graphFromJson(text);
  expectBitIdentical(back, g);
  EXPECT_EQ(graphToJson(back), text);
}

TEST(GraphJson, EmptyGraphRoundTrips) {
  const SkeletonGraph g;
  const std::string text = graphToJson(g);
  expectSameGraph(graphFromJson(text), g);
}

TEST(GraphJson, Layout) {
  const std::string text = graphToJson(sampleGraph());
  const Json j = Json::parse(text);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  EXPECT_EQ(keys,
            std::vector<std::string>({"format", "version", "units", "vertices", "edges", "meta"}));
  EXPECT_EQ(j["format"], "skelgraph");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["units"], "m");
  EXPECT_EQ(j["vertices"][1]["kind"], "gate");
  EXPECT_EQ(j["vertices"][1]["id"], 1);
  EXPECT_EQ(j["edges"][0]["source"], 0);
  EXPECT_EQ(j["edges"][0]["target"], 1);
  const Json& meta = j["meta"];
  EXPECT_EQ(meta["counts"]["nodes"], 2);
  EXPECT_EQ(meta["counts"]["gates"], 2);
  EXPECT_EQ(meta["counts"]["edges"], 2);
  EXPECT_EQ(meta["params"]["max_height_diff"], 1.25);  // a JSON number, not a string
  EXPECT_EQ(meta["params"]["floor_check"], true);
  EXPECT_EQ(meta["complete"], false);
  EXPECT_EQ(text.back(), '\n');
  // One vertex per line.
  EXPECT_NE(text.find("\n  {\"id\":0,\"kind\":\"node\",\"position\":["), std::string::npos);
}

TEST(GraphJson, DeterministicAndTimingsOptional) {
  SkeletonGraph a = sampleGraph();
  SkeletonGraph b = sampleGraph();
  b.meta.timings_s = {{"total", 99.0}};
  EXPECT_EQ(graphToJson(a), graphToJson(a));
  EXPECT_NE(graphToJson(a), graphToJson(b));
  const std::string without = graphToJson(a, false);
  EXPECT_EQ(without, graphToJson(b, false));
  EXPECT_EQ(without.find("timings_s"), std::string::npos);
  EXPECT_TRUE(graphFromJson(without).meta.timings_s.empty());
}

TEST(GraphJson, ReaderAcceptsAnyVertexOrderAndComputesMissingLengths) {
  const std::string text = R"({"format": "skelgraph", "version": 1,
    "vertices": [
      {"id": 1, "kind": "gate", "position": [3, 4, 0], "clearance": 0.5},
      {"id": 0, "kind": "node", "position": [0, 0, 0], "clearance": 1}],
    "edges": [{"source": 1, "target": 0}]})";
  const SkeletonGraph g = graphFromJson(text);
  ASSERT_EQ(g.vertices.size(), 2u);
  EXPECT_EQ(g.vertices[0].kind, VertexKind::Node);
  EXPECT_EQ(g.vertices[1].position, Vec3(3, 4, 0));
  ASSERT_EQ(g.edges.size(), 1u);
  EXPECT_EQ(g.edges[0].source, 0u);
  EXPECT_EQ(g.edges[0].target, 1u);
  EXPECT_DOUBLE_EQ(g.edges[0].length, 5.0);
  EXPECT_TRUE(g.meta.complete);
}

TEST(GraphJson, WriterRefusesWhatTheReaderWouldReject) {
  SkeletonGraph g = sampleGraph();
  g.vertices[2].position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(messageOf<std::runtime_error>([&] { graphToJson(g); }).find("vertex 2"),
            std::string::npos);
  g = sampleGraph();
  g.meta.params.emplace_back("bad", "not json");
  EXPECT_NE(messageOf<std::runtime_error>([&] { graphToJson(g); }).find("meta.params.bad"),
            std::string::npos);
  g = sampleGraph();
  g.edges.push_back(Edge{0, 9, 1.0});
  EXPECT_NE(messageOf<std::runtime_error>([&] { graphToJson(g); }).find("edge 2"),
            std::string::npos);
}

// Each case edits a valid file in one place; the message must say what and where.
TEST(GraphJson, RejectsMalformedFiles) {
  const Json valid = Json::parse(graphToJson(sampleGraph()));
  struct Case {
    const char* name;
    std::function<void(Json&)> edit;
    const char* expected;
  };
  const Case cases[] = {
      {"top level array", [](Json& j) { j = Json::array(); }, "must be a JSON object"},
      {"no format", [](Json& j) { j.erase("format"); }, "missing \"format\""},
      {"other format", [](Json& j) { j["format"] = "graphml"; }, "not a skelgraph graph file"},
      {"version 2", [](Json& j) { j["version"] = 2; }, "unsupported graph format \"version\" 2"},
      {"version text", [](Json& j) { j["version"] = "1"; }, "\"version\""},
      {"units", [](Json& j) { j["units"] = "ft"; }, "\"units\""},
      {"no vertices", [](Json& j) { j.erase("vertices"); }, "missing \"vertices\""},
      {"vertices object", [](Json& j) { j["vertices"] = Json::object(); },
       "\"vertices\" must be an array"},
      {"vertex not object", [](Json& j) { j["vertices"][2] = 5; }, "vertex 2: must be an object"},
      {"no id", [](Json& j) { j["vertices"][1].erase("id"); }, "vertex 1: missing \"id\""},
      {"negative id", [](Json& j) { j["vertices"][1]["id"] = -1; },
       "vertex 1: \"id\" must be a non-negative integer"},
      {"fractional id", [](Json& j) { j["vertices"][1]["id"] = 1.5; },
       "vertex 1: \"id\" must be a non-negative integer"},
      {"duplicate id", [](Json& j) { j["vertices"][2]["id"] = 0; }, "vertex 2: duplicate id 0"},
      {"id gap", [](Json& j) { j["vertices"][3]["id"] = 7; },
       "vertex 3: id 7 is out of range: ids must be 0..3"},
      {"bad kind", [](Json& j) { j["vertices"][0]["kind"] = "door"; },
       "vertex 0: \"kind\" is \"door\""},
      {"no kind", [](Json& j) { j["vertices"][0].erase("kind"); }, "vertex 0: missing \"kind\""},
      {"short position",
       [](Json& j) {
         j["vertices"][0]["position"] = {1, 2};
       },
       "vertex 0: \"position\" must be an array of 3 finite numbers"},
      {"text position", [](Json& j) { j["vertices"][0]["position"][1] = "2"; },
       "vertex 0: \"position\""},
      {"no position", [](Json& j) { j["vertices"][0].erase("position"); },
       "vertex 0: missing \"position\""},
      {"no clearance", [](Json& j) { j["vertices"][3].erase("clearance"); },
       "vertex 3: missing \"clearance\""},
      {"text clearance", [](Json& j) { j["vertices"][3]["clearance"] = "wide"; },
       "vertex 3: \"clearance\" must be a finite number"},
      {"no edges", [](Json& j) { j.erase("edges"); }, "missing \"edges\""},
      {"dangling target", [](Json& j) { j["edges"][1]["target"] = 17; },
       "edge 1: target 17 does not name a vertex"},
      {"dangling source", [](Json& j) { j["edges"][0]["source"] = 4; },
       "edge 0: source 4 does not name a vertex"},
      {"self loop", [](Json& j) { j["edges"][1]["target"] = 1; }, "edge 1: self loop on vertex 1"},
      {"no source", [](Json& j) { j["edges"][0].erase("source"); }, "edge 0: missing \"source\""},
      {"duplicate edge",
       [](Json& j) {
         j["edges"].push_back({{"source", 2}, {"target", 1}});
       },
       "edge 2: duplicates edge 1 {1, 2}"},
      {"negative length", [](Json& j) { j["edges"][0]["length"] = -1; },
       "edge 0: \"length\" must be a finite non-negative number"},
      {"meta not object", [](Json& j) { j["meta"] = 3; }, "\"meta\" must be an object"},
      {"counts mismatch", [](Json& j) { j["meta"]["counts"]["edges"] = 3; },
       "meta.counts.edges is 3 but the file has 2"},
      {"complete text", [](Json& j) { j["meta"]["complete"] = "yes"; }, "meta.complete"},
      {"nested param",
       [](Json& j) {
         j["meta"]["params"]["resolution"] = {{"v", 1}};
       },
       "meta.params.resolution"},
      {"timing text", [](Json& j) { j["meta"]["timings_s"]["total"] = "fast"; },
       "meta.timings_s.total must be a finite number"},
      {"stat text", [](Json& j) { j["meta"]["stats"]["repairs"] = true; }, "meta.stats.repairs"},
      {"bounds no max", [](Json& j) { j["meta"]["bounds"].erase("max"); },
       "meta.bounds: missing \"max\""},
      {"bad start",
       [](Json& j) {
         j["meta"]["start"] = {0, 0};
       },
       "meta.start"},
      {"map number", [](Json& j) { j["meta"]["map"] = 1; }, "meta.map must be a string"},
      {"version number", [](Json& j) { j["meta"]["version"] = 1; }, "meta.version"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Json broken = valid;
    c.edit(broken);
    const std::string message =
        messageOf<std::runtime_error>([&] { graphFromJson(broken.dump()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

TEST(GraphJson, RejectsBrokenText) {
  const std::string text = graphToJson(sampleGraph());
  for (const std::string& broken : {std::string(""), text.substr(0, text.size() / 2),
                                    std::string("{\"format\": \"skelgraph\",}")}) {
    EXPECT_NE(messageOf<std::runtime_error>([&] { graphFromJson(broken); }).find("invalid JSON"),
              std::string::npos);
  }
  // Numbers too large for a double are refused by the parser, with the number.
  const std::string huge = R"({"format": "skelgraph", "version": 1, "edges": [], "vertices": [
      {"id": 0, "kind": "node", "position": [1e400, 0, 0], "clearance": 1}]})";
  const std::string message = messageOf<std::runtime_error>([&] { graphFromJson(huge); });
  EXPECT_NE(message.find("invalid JSON"), std::string::npos) << message;
  EXPECT_NE(message.find("1e400"), std::string::npos) << message;
}

TEST_F(GraphFileTest, SaveAndLoad) {
  const std::string path = (dir_ / "graph.json").string();
  const SkeletonGraph g = sampleGraph();
  saveGraph(g, path);
  expectSameGraph(loadGraph(path), g);
  EXPECT_EQ(filesInDir(), std::vector<std::string>({"graph.json"}));

  // Overwriting replaces the whole content and still leaves no temporary behind.
  saveGraph(SkeletonGraph(), path, false);
  EXPECT_TRUE(loadGraph(path).vertices.empty());
  EXPECT_EQ(filesInDir(), std::vector<std::string>({"graph.json"}));
}

TEST_F(GraphFileTest, LoadErrorsStartWithThePath) {
  const std::string missing = (dir_ / "missing.json").string();
  std::string message = messageOf<std::runtime_error>([&] { loadGraph(missing); });
  EXPECT_EQ(message.rfind(missing + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("No such file"), std::string::npos) << message;

  const std::string bad = (dir_ / "bad.json").string();
  std::ofstream(bad) << R"({"format": "skelgraph", "version": 1, "vertices": [], "edges": 3})";
  message = messageOf<std::runtime_error>([&] { loadGraph(bad); });
  EXPECT_EQ(message.rfind(bad + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("\"edges\" must be an array"), std::string::npos) << message;
}

TEST_F(GraphFileTest, FailedWriteLeavesNoTemporary) {
  // The target is a directory: the temporary file is written, the rename fails.
  const std::filesystem::path target = dir_ / "taken";
  std::filesystem::create_directory(target);
  std::string message =
      messageOf<std::runtime_error>([&] { writeFileAtomically(target.string(), "data"); });
  EXPECT_NE(message.find(target.string()), std::string::npos) << message;
  EXPECT_EQ(filesInDir(), std::vector<std::string>({"taken"}));

  const std::string nowhere = (dir_ / "no_such_dir" / "g.json").string();
  message = messageOf<std::runtime_error>([&] { writeFileAtomically(nowhere, "data"); });
  EXPECT_NE(message.find(nowhere), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
}

TEST_F(GraphFileTest, WriteFileAtomicallyWritesExactBytes) {
  const std::string path = (dir_ / "out.txt").string();
  const std::string content("line 1\n\0binary\xff", 15);
  writeFileAtomically(path, content);
  std::ifstream in(path, std::ios::binary);
  const std::string read((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(read, content);
  EXPECT_EQ(filesInDir(), std::vector<std::string>({"out.txt"}));
}

}  // namespace
}  // namespace skelgraph
