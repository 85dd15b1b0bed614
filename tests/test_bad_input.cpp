// The bad-input corpus, end to end: every file or argument a robot in the field might hand
// the CLI by mistake, each run through the real binary under `timeout`. Every case must give
// exit status 2, exactly one line "skelgraph: error: ..." on stderr that names the file (or
// the option) and the problem, and nothing left in the output directory. The corpus is
// written by the tests themselves, into a temporary directory, so that each file is exactly
// the case named. (tests/test_cli.cpp has the cases that predate this file: missing map,
// directory, empty file, truncated binary PCD, misspelled --set, inverted bounds, start
// outside the bounds or in a wall; they are not repeated here.)

#include "shell_test_utils.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using skelgraph::testing::readFile;

// Far above what any case needs (they fail while loading or checking arguments, in well
// under a second); a hang shows as status 124 instead of a stuck test suite.
constexpr int kTimeoutSeconds = 120;

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

void appendU32(std::string& out, std::uint32_t v) {
  for (int s = 0; s < 32; s += 8) out.push_back(char((v >> s) & 0xffu));
}

void appendFloat(std::string& out, float v) {
  std::uint32_t bits = 0;
  static_assert(sizeof bits == sizeof v);
  std::memcpy(&bits, &v, sizeof v);
  appendU32(out, bits);
}

std::string pcdHeader(const std::string& fields, const std::string& sizes, const std::string& types,
                      std::size_t points, const std::string& data) {
  std::ostringstream h;
  h << "# .PCD v0.7\nVERSION 0.7\nFIELDS " << fields << "\nSIZE " << sizes << "\nTYPE " << types
    << "\nCOUNT";
  for (std::istringstream in(fields); in >> std::ws && !in.eof();) {
    std::string name;
    in >> name;
    h << " 1";
  }
  h << "\nWIDTH " << points << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points << "\nDATA "
    << data << "\n";
  return h.str();
}

std::string xyzHeader(std::size_t points, const std::string& data) {
  return pcdHeader("x y z", "4 4 4", "F F F", points, data);
}

std::string plyHeader(const std::string& format, std::size_t vertices) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

using skelgraph::testing::nonEmptyLines;

using skelgraph::testing::CliRun;

// A small valid graph in the maze of the fixture: two nodes in the corridor at y = -4.5.
nlohmann::json validGraph() {
  return nlohmann::json::parse(R"({
    "format": "skelgraph", "version": 1, "units": "m",
    "vertices": [
      {"id": 0, "kind": "node", "position": [-4.5, -4.5, 1.2], "clearance": 0.4},
      {"id": 1, "kind": "node", "position": [-3.0, -4.5, 1.2], "clearance": 0.4}],
    "edges": [{"source": 0, "target": 1}],
    "meta": {"bounds": {"min": [-6, -6, 0], "max": [6, 6, 3]}, "complete": true}
  })");
}

class BadInputTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string pattern = (fs::path(::testing::TempDir()) / "skelgraph_bad_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << "mkdtemp " << pattern;
    root_ = pattern;
    fs::create_directories(root_ / "bad");
    fs::create_directories(root_ / "logs");
    maze_ = root_ / "maze.pcd";
    const CliRun r = runCli({"gen", "maze", "-o", maze_.string(), "--size", "12", "--seed", "2"});
    ASSERT_EQ(r.status, 0) << r;
    graph_ = root_ / "graph.json";
    writeFile(graph_, validGraph().dump());
  }

  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(maze_)) << "the shared maze was not generated";
    out_ = skelgraph::testing::freshTestDirectory(root_);
  }

  static CliRun runCli(const std::vector<std::string>& args) {
    return skelgraph::testing::runCliLogged(SKELGRAPH_CLI, args, root_ / "logs", kTimeoutSeconds);
  }

  // A corpus file: written under bad/, its path returned.
  static std::string corpus(const std::string& name, const std::string& bytes) {
    const fs::path path = root_ / "bad" / name;
    writeFile(path, bytes);
    return path.string();
  }

  std::string outPath(const std::string& name) const { return (out_ / name).string(); }

  // Status 2 (not 124: no hang), one line "skelgraph: error: ..." holding every one of
  // `parts`, and an empty output directory.
  void expectError(const std::vector<std::string>& args,
                   const std::vector<std::string>& parts) const {
    const CliRun r = runCli(args);
    EXPECT_EQ(r.status, 2) << r;
    const auto lines = nonEmptyLines(r.err);
    ASSERT_EQ(lines.size(), 1u) << "expected one line on stderr\n" << r;
    EXPECT_EQ(lines[0].rfind("skelgraph: error: ", 0), 0u) << r;
    for (const auto& part : parts)
      EXPECT_NE(lines[0].find(part), std::string::npos) << "message lacks '" << part << "'\n" << r;
    std::vector<std::string> left;
    for (const auto& entry : fs::directory_iterator(out_))
      left.push_back(entry.path().filename().string());
    EXPECT_TRUE(left.empty()) << "left in the output directory: " << left.front() << "\n" << r;
  }

  // `build MAP -o G.json` refused with the map's path and `why` in the message.
  void expectMapRefused(const std::string& map, std::initializer_list<std::string> why) const {
    std::vector<std::string> parts{map};
    parts.insert(parts.end(), why.begin(), why.end());
    SCOPED_TRACE(map);
    expectError({"build", map, "-o", outPath("G.json")}, parts);
  }

  // plan, eval and view each refuse the graph file with `why` and its path in the message.
  void expectGraphRefused(const std::string& graph, std::initializer_list<std::string> why) {
    std::vector<std::string> parts{graph};
    parts.insert(parts.end(), why.begin(), why.end());
    SCOPED_TRACE(graph);
    expectError({"plan", graph, "--map", maze_.string(), "--from", "-4.5,-4.5,1.2", "--to",
                 "-3,-4.5,1.2", "-o", outPath("P.json")},
                parts);
    expectError({"eval", graph, "--map", maze_.string(), "--queries", "5"}, parts);
    expectError({"view", graph, "--map", maze_.string(), "-o", outPath("V.html")}, parts);
  }

  static std::string graphCorpus(const std::string& name, const nlohmann::json& graph) {
    return corpus(name, graph.dump());
  }

  static inline fs::path root_;
  static inline fs::path maze_;
  static inline fs::path graph_;
  fs::path out_;
};

// ------------------------------------------------------------------------------- the maps

TEST_F(BadInputTest, MapWithZeroPoints) {
  expectMapRefused(corpus("zero.pcd", xyzHeader(0, "ascii")), {"zero points"});
  expectMapRefused(corpus("zero_binary.pcd", xyzHeader(0, "binary")), {"zero points"});
  expectMapRefused(corpus("zero.ply", plyHeader("ascii", 0)), {"zero points"});
}

TEST_F(BadInputTest, MapWithOnlyNaNPoints) {
  expectMapRefused(corpus("nan.pcd", xyzHeader(3, "ascii") + "nan nan nan\nnan 1 2\n3 nan 4\n"),
                   {"no finite points"});
  std::string binary = xyzHeader(2, "binary");
  for (int i = 0; i < 6; ++i) appendFloat(binary, std::numeric_limits<float>::quiet_NaN());
  expectMapRefused(corpus("nan_binary.pcd", binary), {"no finite points"});
  std::string ply = plyHeader("binary_little_endian", 1);
  for (int i = 0; i < 3; ++i) appendFloat(ply, std::numeric_limits<float>::infinity());
  expectMapRefused(corpus("inf.ply", ply), {"no finite points"});
}

TEST_F(BadInputTest, MapHeaderPromisesMorePointsThanTheData) {
  expectMapRefused(corpus("short.pcd", xyzHeader(5, "ascii") + "1 2 3\n4 5 6\n"),
                   {"promises 5 points"});
  expectMapRefused(corpus("short.ply", plyHeader("ascii", 4) + "1 2 3\n"), {"promises 4"});
}

TEST_F(BadInputTest, MapWithTruncatedBinaryPly) {
  std::string ply = plyHeader("binary_little_endian", 10);
  for (int i = 0; i < 10 * 3 - 1; ++i) appendFloat(ply, float(i));
  expectMapRefused(corpus("truncated.ply", ply), {"truncated"});
}

TEST_F(BadInputTest, MapWithCorruptCompressedData) {
  // An LZF block that starts with a back reference (to before the start of the output).
  std::string file = xyzHeader(4, "binary_compressed");
  const std::string packed = std::string("\xe0\x10\xff", 3) + std::string(20, '\x07');
  appendU32(file, std::uint32_t(packed.size()));
  appendU32(file, 4 * 12);
  expectMapRefused(corpus("corrupt_lzf.pcd", file + packed), {"corrupt"});
  // Sizes that disagree with the header.
  std::string sizes = xyzHeader(4, "binary_compressed");
  appendU32(sizes, 8);
  appendU32(sizes, 4 * 12 + 1);
  expectMapRefused(corpus("corrupt_sizes.pcd", sizes + std::string(8, '\0')), {"corrupt"});
  // Literal runs that claim more bytes than the block holds.
  std::string overrun = xyzHeader(4, "binary_compressed");
  const std::string runs = std::string("\x1f", 1) + std::string(10, '\x01');
  appendU32(overrun, std::uint32_t(runs.size()));
  appendU32(overrun, 4 * 12);
  expectMapRefused(corpus("overrun_lzf.pcd", overrun + runs), {"corrupt"});
}

TEST_F(BadInputTest, MapWithoutCoordinateFields) {
  expectMapRefused(
      corpus("no_xyz.pcd", pcdHeader("a b c", "4 4 4", "F F F", 1, "ascii") + "1 2 3\n"),
      {"no x/y/z", "missing x, y, z"});
  expectMapRefused(
      corpus("no_z.pcd", pcdHeader("x y intensity", "4 4 4", "F F F", 1, "ascii") + "1 2 3\n"),
      {"no x/y/z", "missing z"});
  expectMapRefused(corpus("no_z.ply",
                          "ply\nformat ascii 1.0\nelement vertex 1\n"
                          "property float x\nproperty float y\nend_header\n1 2\n"),
                   {"no x/y/z"});
}

TEST_F(BadInputTest, MapWithNonFloatCoordinates) {
  expectMapRefused(corpus("int.pcd", pcdHeader("x y z", "4 4 4", "I I I", 1, "ascii") + "1 2 3\n"),
                   {"field x is int32", "float32"});
  expectMapRefused(corpus("uchar.ply",
                          "ply\nformat ascii 1.0\nelement vertex 1\n"
                          "property uchar x\nproperty float y\nproperty float z\n"
                          "end_header\n1 2 3\n"),
                   {"field x is uint8"});
}

TEST_F(BadInputTest, MapWithHugeCoordinates) {
  expectMapRefused(corpus("huge.pcd", xyzHeader(2, "ascii") + "0 0 0\n1e30 2 3\n"),
                   {"coordinate beyond 1e6 m", "point 1"});
  std::string ply = plyHeader("binary_little_endian", 1);
  for (const float v : {1.0f, -1e30f, 2.0f}) appendFloat(ply, v);
  expectMapRefused(corpus("huge.ply", ply), {"coordinate beyond 1e6 m"});
}

TEST_F(BadInputTest, MapWithCorruptPly) {
  expectMapRefused(corpus("not_ply.ply", "PLY?\n\x01\x02\x03"), {"unreadable header"});
  expectMapRefused(corpus("bad_count.ply",
                          "ply\nformat ascii 1.0\nelement vertex many\n"
                          "property float x\nend_header\n"),
                   {"unreadable header", "many"});
  expectMapRefused(corpus("no_end.ply",
                          "ply\nformat ascii 1.0\nelement vertex 1\n"
                          "property float x\nproperty float y\nproperty float z\n"),
                   {"end_header"});
  expectMapRefused(corpus("bad_type.ply",
                          "ply\nformat ascii 1.0\nelement vertex 1\n"
                          "property quaternion x\nend_header\n1\n"),
                   {"quaternion"});
  expectMapRefused(corpus("words.ply", plyHeader("ascii", 2) + "1 2 3\nfour five six\n"),
                   {"corrupt"});
}

TEST_F(BadInputTest, FlatMapWithoutBounds) {
  // Every point on z = 0: the bounding box has no height.
  const std::string map = corpus("flat.pcd", xyzHeader(3, "ascii") + "0 0 0\n1 0 0\n0 1 0\n");
  expectMapRefused(map, {"bounds"});
}

// ------------------------------------------------------------------------ build arguments

TEST_F(BadInputTest, EmptyBounds) {
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--bounds", "0,0,0,0,5,5"},
              {"--bounds", "0,0,0,0,5,5", "min must be below max"});
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--bounds", "0,0,nan,1,1,1"},
              {"--bounds"});
}

TEST_F(BadInputTest, UnknownOptionSuggestsTheNearest) {
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--max-node", "3"},
              {"--max-node", "--max-nodes"});
  expectError({"plan", graph_.string(), "--map", maze_.string(), "--form", "1,2,3"},
              {"--form", "--from"});
}

TEST_F(BadInputTest, UnknownParameterSuggestsTheNearest) {
  // --set is covered in test_cli.cpp; the same key in a parameter file and a bare key.
  const std::string yaml = corpus("params.yaml", "sampling_densty: 50\n");
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--config", yaml},
              {yaml, "sampling_densty", "sampling_density"});
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--set", "max_nodes"},
              {"max_nodes", "key=value"});
}

TEST_F(BadInputTest, OutOfRangeArguments) {
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--set", "sampling_density=0"},
              {"sampling_density", "0"});
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--set", "resolution=abc"},
              {"resolution", "abc"});
  const std::string json = corpus("params.json", R"({"max_ray_length": -2})");
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--config", json},
              {json, "max_ray_length"});
  expectError({"plan", graph_.string(), "--map", maze_.string(), "--from", "0,0,1", "--to", "1,1,1",
               "--grid", "-1"},
              {"--grid"});
  expectError({"eval", graph_.string(), "--map", maze_.string(), "--margin", "-0.5"}, {"--margin"});
}

TEST_F(BadInputTest, ConfigThatIsADirectoryOrMissing) {
  const fs::path dir = root_ / "bad" / "dir.yaml";
  fs::create_directories(dir);
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--config", dir.string()},
              {dir.string(), "directory"});
  const std::string missing = (root_ / "bad" / "missing.yaml").string();
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--config", missing},
              {missing, "No such file"});
}

// ------------------------------------------------------------------------------ the graph

TEST_F(BadInputTest, GraphThatIsMissingADirectoryOrEmpty) {
  const std::string missing = (root_ / "bad" / "no_such_graph.json").string();
  expectGraphRefused(missing, {"No such file"});
  const fs::path dir = root_ / "bad" / "dir_graph.json";
  fs::create_directories(dir);
  expectGraphRefused(dir.string(), {"directory"});
  expectGraphRefused(corpus("empty_graph.json", ""), {"empty"});
}

TEST_F(BadInputTest, GraphThatIsNotJson) {
  expectGraphRefused(corpus("not_json.json", "this is not JSON\n"), {"invalid JSON"});
  const std::string text = validGraph().dump();
  expectGraphRefused(corpus("cut.json", text.substr(0, text.size() / 2)), {"invalid JSON"});
  expectGraphRefused(corpus("pcd_as_graph.json", readFile(maze_)), {"invalid JSON"});
  expectGraphRefused(corpus("array.json", "[1, 2, 3]"), {"JSON object"});
}

TEST_F(BadInputTest, GraphWithMissingFields) {
  nlohmann::json g = validGraph();
  g["vertices"][1].erase("position");
  expectGraphRefused(graphCorpus("no_position.json", g), {"vertex 1", "missing \"position\""});
  g = validGraph();
  g.erase("edges");
  expectGraphRefused(graphCorpus("no_edges.json", g), {"missing \"edges\""});
  g = validGraph();
  g["edges"][0].erase("target");
  expectGraphRefused(graphCorpus("no_target.json", g), {"edge 0", "missing \"target\""});
  g = validGraph();
  g.erase("format");
  expectGraphRefused(graphCorpus("no_format.json", g), {"missing \"format\""});
}

TEST_F(BadInputTest, GraphWithDanglingOrDuplicateIds) {
  nlohmann::json g = validGraph();
  g["edges"][0]["target"] = 7;
  expectGraphRefused(graphCorpus("dangling.json", g),
                     {"edge 0", "target 7 does not name a vertex"});
  g = validGraph();
  g["vertices"][1]["id"] = 0;
  expectGraphRefused(graphCorpus("duplicate_id.json", g), {"vertex 1", "duplicate id 0"});
  g = validGraph();
  g["edges"].push_back({{"source", 1}, {"target", 0}});
  expectGraphRefused(graphCorpus("duplicate_edge.json", g), {"edge 1", "duplicates edge 0"});
  g = validGraph();
  g["vertices"][0]["id"] = -1;
  expectGraphRefused(graphCorpus("negative_id.json", g), {"vertex 0", "\"id\""});
}

TEST_F(BadInputTest, GraphWithNonFinitePositions) {
  // JSON has no NaN: the literal is not JSON, null is not a number, 1e999 does not fit.
  std::string text = validGraph().dump();
  const std::string first = "[-4.5,-4.5,1.2]";
  ASSERT_NE(text.find(first), std::string::npos) << text;
  text.replace(text.find(first), first.size(), "[NaN,-4.5,1.2]");
  expectGraphRefused(corpus("nan_literal.json", text), {"invalid JSON"});
  nlohmann::json g = validGraph();
  g["vertices"][0]["position"][0] = nullptr;
  expectGraphRefused(graphCorpus("null_position.json", g),
                     {"vertex 0", "\"position\" must be an array of 3 finite numbers"});
  text = validGraph().dump();
  text.replace(text.find(first), first.size(), "[1e999,-4.5,1.2]");
  expectGraphRefused(corpus("overflow.json", text), {"invalid JSON"});
}

TEST_F(BadInputTest, GraphWithHugeOrInvertedBounds) {
  nlohmann::json g = validGraph();
  g["meta"]["bounds"]["min"] = {6, 6, 3};
  g["meta"]["bounds"]["max"] = {-6, -6, 0};
  expectGraphRefused(graphCorpus("inverted_bounds.json", g), {"meta.bounds", "inverted"});
  g = validGraph();
  g["vertices"][1]["position"] = {1e30, 0, 1};
  expectGraphRefused(graphCorpus("huge_position.json", g), {"vertex 1", "beyond"});
}

// ----------------------------------------------------------------------------- the limits

TEST_F(BadInputTest, MemoryLimitIsNamedWithBothSizes) {
  // A 5 cm grid over the 12 m maze: 3.5 million cells, 17 MB for the planner, 130 MB for
  // the evaluation.
  expectError({"plan", graph_.string(), "--map", maze_.string(), "--from", "-4.5,-4.5,1.2", "--to",
               "-3,-4.5,1.2", "--grid", "0.05", "--memory-limit", "4", "-o", outPath("P.json")},
              {"occupancy grid of 240 x 240 x", "needs", "more than the memory limit of 4 MB",
               "--memory-limit"});
  expectError(
      {"eval", graph_.string(), "--map", maze_.string(), "--grid", "0.05", "--memory-limit", "16"},
      {"needs", "memory limit of 16 MB", "--memory-limit"});
  // The build's re-seeding grid (cells of one search margin, here 5 cm: 7 million cells,
  // 70 MB) does not fit in 8 MB (the point index does); the build refuses before it starts.
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--set", "search_margin=0.05",
               "--memory-limit", "8"},
              {"re-seeding grid", "needs", "memory limit of 8 MB", "--memory-limit"});
  // Under 1 MB not even the index fits, and the message says which part did not.
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--memory-limit", "1"},
              {"needs", "memory limit of 1 MB", "--memory-limit"});
  expectError({"build", maze_.string(), "-o", outPath("G.json"), "--memory-limit", "0"},
              {"--memory-limit"});
}

TEST_F(BadInputTest, TimeLimitStopsTheBuildGracefully) {
  // --max-nodes is tested in test_cli.cpp. A microsecond has passed after the first node.
  const std::string graph = outPath("G.json");
  const CliRun r = runCli({"build", maze_.string(), "-o", graph, "--time-limit", "0.000001"});
  ASSERT_EQ(r.status, 0) << r;
  const nlohmann::json j = nlohmann::json::parse(readFile(graph));
  EXPECT_EQ(j["meta"]["complete"], false);
  EXPECT_GE(j["vertices"].size(), 1u);
  EXPECT_NE(r.err.find("INCOMPLETE"), std::string::npos) << r;
}

}  // namespace
