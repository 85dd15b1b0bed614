// End-to-end tests of the skelgraph command line: each test runs the real binary (SKELGRAPH_CLI)
// through the shell with stdout and stderr redirected to files, then checks the exit status,
// the messages and the files it wrote (or, for errors, that it wrote nothing at all).

#include "skelgraph/graph.hpp"
#include "skelgraph/graph_formats.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/scenes.hpp"

#include "shell_test_utils.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using skelgraph::testing::readFile;

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

using skelgraph::testing::nonEmptyLines;

std::vector<std::string> listDir(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  return names;
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

using skelgraph::testing::CliRun;

class CliTest : public ::testing::Test {
 protected:
  static constexpr double kMazeSize = 12;

  // One temporary root for the whole suite, holding the shared input maze (size 12, seed 2).
  static void SetUpTestSuite() {
    std::string pattern = (fs::path(::testing::TempDir()) / "skelgraph_cli_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << "mkdtemp " << pattern;
    root_ = pattern;
    fs::create_directories(root_ / "inputs");
    fs::create_directories(root_ / "logs");
    maze_ = root_ / "inputs" / "maze.pcd";
    const CliRun r = runCli({"gen", "maze", "-o", maze_.string(), "--size", "12", "--seed", "2"});
    ASSERT_EQ(r.status, 0) << r;
  }

  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  // A fresh, empty output directory per test.
  void SetUp() override {
    ASSERT_FALSE(root_.empty());
    ASSERT_TRUE(fs::exists(maze_)) << "the shared maze was not generated";
    out_ = skelgraph::testing::freshTestDirectory(root_);
  }

  static CliRun runCli(const std::vector<std::string>& args) {
    return skelgraph::testing::runCliLogged(SKELGRAPH_CLI, args, root_ / "logs");
  }

  std::string outPath(const std::string& name) const { return (out_ / name).string(); }

  // Runs `build` on the shared maze into out_/G.json with the extra arguments.
  CliRun build(std::initializer_list<std::string> extra, const std::string& map = "") const {
    std::vector<std::string> args{"build", map.empty() ? maze_.string() : map, "-o",
                                  outPath("G.json")};
    args.insert(args.end(), extra.begin(), extra.end());
    return runCli(args);
  }

  // An error: status 2, exactly one line on stderr, "skelgraph: error: ..." containing every
  // one of `parts`, and nothing at all left in the output directory.
  void expectError(const CliRun& r, std::initializer_list<std::string> parts) const {
    EXPECT_EQ(r.status, 2) << r;
    const auto lines = nonEmptyLines(r.err);
    ASSERT_EQ(lines.size(), 1u) << "expected one line on stderr\n" << r;
    EXPECT_EQ(lines[0].rfind("skelgraph: error: ", 0), 0u) << r;
    for (const auto& part : parts)
      EXPECT_TRUE(contains(lines[0], part)) << "message lacks '" << part << "'\n" << r;
    EXPECT_FALSE(fs::exists(out_ / "G.json")) << r;
    EXPECT_TRUE(fs::is_empty(out_))
        << "left in the output directory: " << joined(listDir(out_)) << "\n"
        << r;
  }

  static inline fs::path root_;
  static inline fs::path maze_;
  fs::path out_;
};

nlohmann::json loadJson(const fs::path& path) {
  return nlohmann::json::parse(readFile(path));
}

bool hasTiming(const skelgraph::GraphMeta& meta, const std::string& name) {
  for (const auto& [key, value] : meta.timings_s)
    if (key == name) return value >= 0;
  return false;
}

// ------------------------------------------------------------------------------------ gen

TEST_F(CliTest, GenWritesLoadablePcdAndPly) {
  const CliRun pcd = runCli({"gen", "maze", "-o", outPath("X.pcd"), "--size", "12", "--seed", "2"});
  ASSERT_EQ(pcd.status, 0) << pcd;
  const CliRun ply = runCli({"gen", "maze", "-o", outPath("X.ply"), "--size", "12", "--seed", "2"});
  ASSERT_EQ(ply.status, 0) << ply;

  skelgraph::LoadReport pcd_report, ply_report;
  const skelgraph::PointCloud from_pcd = skelgraph::loadPointCloud(outPath("X.pcd"), &pcd_report);
  const skelgraph::PointCloud from_ply = skelgraph::loadPointCloud(outPath("X.ply"), &ply_report);
  EXPECT_GT(from_pcd.size(), 1000u);
  EXPECT_EQ(from_ply.size(), from_pcd.size()) << "same scene, same seed, two formats";
  EXPECT_EQ(pcd_report.format, "pcd-binary");
  EXPECT_EQ(ply_report.format, "ply");
  // Same seed, same bytes: the suite's input was made with the same arguments.
  EXPECT_EQ(readFile(outPath("X.pcd")), readFile(maze_));
  // Nothing but the two maps (no temporary files left).
  EXPECT_EQ(listDir(out_).size(), 2u) << joined(listDir(out_));
}

TEST_F(CliTest, GenUnknownSceneListsValidScenes) {
  const CliRun r = runCli({"gen", "labyrinth", "-o", outPath("X.pcd")});
  EXPECT_EQ(r.status, 2) << r;
  EXPECT_TRUE(contains(r.err, "skelgraph: error: ")) << r;
  EXPECT_TRUE(contains(r.err, "labyrinth")) << r;
  for (const auto& scene : skelgraph::sceneNames())
    EXPECT_TRUE(contains(r.err, scene)) << "valid scene '" << scene << "' not named\n" << r;
  EXPECT_TRUE(fs::is_empty(out_)) << joined(listDir(out_));
}

TEST_F(CliTest, GenBadExtensionFails) {
  const CliRun r = runCli({"gen", "maze", "-o", outPath("X.xyz"), "--size", "6"});
  EXPECT_EQ(r.status, 2) << r;
  EXPECT_TRUE(contains(r.err, "skelgraph: error: ")) << r;
  EXPECT_TRUE(contains(r.err, "X.xyz")) << r;
  EXPECT_TRUE(contains(r.err, ".pcd")) << r;
  EXPECT_TRUE(fs::is_empty(out_)) << joined(listDir(out_));
}

// ---------------------------------------------------------------------------------- build

TEST_F(CliTest, BuildWritesGraphAndStats) {
  const CliRun r = build({"--preset", "maze", "--stats-json", outPath("S.json")});
  ASSERT_EQ(r.status, 0) << r;
  EXPECT_TRUE(contains(r.err, "nodes")) << r;

  const skelgraph::SkeletonGraph graph = skelgraph::loadGraph(outPath("G.json"));
  EXPECT_GT(graph.vertices.size(), 5u);
  EXPECT_TRUE(graph.meta.complete);
  EXPECT_EQ(graph.meta.map, maze_.string());
  for (const char* phase : {"load", "index", "expansion", "total"})
    EXPECT_TRUE(hasTiming(graph.meta, phase)) << "meta.timings_s lacks " << phase;
  EXPECT_EQ(graph.connectedComponents(), 1u);

  const nlohmann::json meta = loadJson(outPath("G.json"))["meta"];
  EXPECT_EQ(meta["complete"], true);

  const nlohmann::json stats = loadJson(outPath("S.json"));
  const skelgraph::GraphCounts counts = graph.counts();
  EXPECT_EQ(stats["counts"]["nodes"], counts.nodes);
  EXPECT_EQ(stats["counts"]["gates"], counts.gates);
  EXPECT_EQ(stats["counts"]["edges"], counts.edges);
  EXPECT_EQ(counts.nodes + counts.gates, graph.vertices.size());
  EXPECT_EQ(counts.edges, graph.edges.size());
  for (const char* phase : {"load", "index", "expansion", "total"}) {
    ASSERT_TRUE(stats["timings_s"].contains(phase)) << "S.json timings_s lacks " << phase;
    EXPECT_TRUE(stats["timings_s"][phase].is_number());
    EXPECT_GE(stats["timings_s"][phase].get<double>(), 0.0);
  }
  // The total covers the load.
  EXPECT_GE(stats["timings_s"]["total"].get<double>(), stats["timings_s"]["load"].get<double>());
  // Only the two files, no temporaries.
  EXPECT_EQ(listDir(out_).size(), 2u) << joined(listDir(out_));
}

TEST_F(CliTest, BuildWithoutTimingsIsByteIdentical) {
  const CliRun a = runCli(
      {"build", maze_.string(), "-o", outPath("A.json"), "--preset", "maze", "--no-timings"});
  ASSERT_EQ(a.status, 0) << a;
  const CliRun b = runCli(
      {"build", maze_.string(), "-o", outPath("B.json"), "--preset", "maze", "--no-timings"});
  ASSERT_EQ(b.status, 0) << b;
  const std::string first = readFile(outPath("A.json"));
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first, readFile(outPath("B.json")));
  EXPECT_FALSE(contains(first, "timings_s"));
}

TEST_F(CliTest, BuildInTilesWritesAGraphThatEvalReads) {
  const CliRun r = build({"--preset", "maze", "--tile-size", "7", "--tile-overlap", "3",
                          "--threads", "2", "--no-timings"});
  ASSERT_EQ(r.status, 0) << r;
  const nlohmann::json stats = loadJson(outPath("G.json"))["meta"]["stats"];
  EXPECT_EQ(stats["tile_size_m"], 7.0);
  EXPECT_EQ(stats["tile_overlap_m"], 3.0);
  EXPECT_EQ(stats["tiles"], 4.0);  // the 12 m maze (and the bounds' margin) in 2 x 2 tiles
  const skelgraph::SkeletonGraph graph = skelgraph::loadGraph(outPath("G.json"));
  EXPECT_EQ(graph.connectedComponents(), 1u);

  const CliRun eval =
      runCli({"eval", outPath("G.json"), "--map", maze_.string(), "--queries", "20", "--json"});
  ASSERT_EQ(eval.status, 0) << eval;
  const nlohmann::json report = nlohmann::json::parse(eval.out);
  EXPECT_EQ(report["validity"]["invalid_vertices"], 0) << eval.out;
  EXPECT_EQ(report["validity"]["invalid_edges"], 0) << eval.out;

  const CliRun polyhedra = runCli({"build", maze_.string(), "-o", outPath("H.json"), "--tile-size",
                                   "6", "--polyhedra", outPath("P.obj")});
  EXPECT_EQ(polyhedra.status, 2) << polyhedra;
  EXPECT_TRUE(contains(polyhedra.err, "--polyhedra")) << polyhedra;
  EXPECT_FALSE(fs::exists(out_ / "H.json"));
}

TEST_F(CliTest, BuildFromAFolderOfTilesIsTheTiledBuild) {
  const std::string tiles = outPath("tiles");
  const CliRun cut = runCli({"tile", maze_.string(), "-o", tiles, "--tile-size", "7", "--preset",
                             "maze", "--tile-overlap", "3"});
  ASSERT_EQ(cut.status, 0) << cut;
  EXPECT_TRUE(contains(cut.err, "wrote 4 tiles")) << cut;
  EXPECT_TRUE(fs::exists(fs::path(tiles) / "tiles.json"));
  const CliRun from_tiles =
      runCli({"build", tiles, "-o", outPath("T.json"), "--threads", "2", "--no-timings"});
  ASSERT_EQ(from_tiles.status, 0) << from_tiles;
  const CliRun in_memory =
      build({"--preset", "maze", "--tile-size", "7", "--tile-overlap", "3", "--no-timings"});
  ASSERT_EQ(in_memory.status, 0) << in_memory;
  EXPECT_EQ(readFile(outPath("T.json")), readFile(outPath("G.json")));
  // The next step names the map the tiles came from, not the folder.
  EXPECT_TRUE(contains(from_tiles.err, "--map " + maze_.string())) << from_tiles;

  // What the cut fixed cannot be changed at build time, and a folder is not overwritten
  // unless it holds an earlier cut.
  const CliRun preset = runCli({"build", tiles, "-o", outPath("U.json"), "--preset", "cave"});
  EXPECT_EQ(preset.status, 2) << preset;
  EXPECT_TRUE(contains(preset.err, "--preset: a folder of tiles was cut")) << preset;
  EXPECT_FALSE(fs::exists(out_ / "U.json"));
  fs::create_directories(out_ / "mine");
  std::ofstream(out_ / "mine" / "a.txt") << "x";
  const CliRun refused =
      runCli({"tile", maze_.string(), "-o", outPath("mine"), "--tile-size", "7"});
  EXPECT_EQ(refused.status, 2) << refused;
  EXPECT_TRUE(contains(refused.err, "not empty")) << refused;
  const CliRun recut = runCli({"tile", maze_.string(), "-o", tiles, "--tile-size", "20"});
  ASSERT_EQ(recut.status, 0) << recut;
  EXPECT_TRUE(contains(recut.err, "wrote 1 tile of")) << recut;
}

TEST_F(CliTest, BuildHonoursBoundsAndStart) {
  // The cloud's own box reaches down to the floor's underside (z = -0.2); these bounds start
  // at z = 0 and stop short of the outer walls, so they cannot be the default.
  const CliRun r = build(
      {"--preset", "maze", "--bounds", "-5.5,-5.5,0,5.5,5.5,2.5", "--start", "-4.5,-4.5,1.2"});
  ASSERT_EQ(r.status, 0) << r;
  const skelgraph::SkeletonGraph graph = skelgraph::loadGraph(outPath("G.json"));
  EXPECT_DOUBLE_EQ(graph.meta.bounds.min.x(), -5.5);
  EXPECT_DOUBLE_EQ(graph.meta.bounds.min.y(), -5.5);
  EXPECT_DOUBLE_EQ(graph.meta.bounds.min.z(), 0.0);
  EXPECT_DOUBLE_EQ(graph.meta.bounds.max.x(), 5.5);
  EXPECT_DOUBLE_EQ(graph.meta.bounds.max.y(), 5.5);
  EXPECT_DOUBLE_EQ(graph.meta.bounds.max.z(), 2.5);
  EXPECT_DOUBLE_EQ(graph.meta.start.x(), -4.5);
  EXPECT_DOUBLE_EQ(graph.meta.start.y(), -4.5);
  EXPECT_DOUBLE_EQ(graph.meta.start.z(), 1.2);
  EXPECT_GT(graph.vertices.size(), 5u);
  for (const auto& v : graph.vertices) {
    EXPECT_TRUE(graph.meta.bounds.contains(v.position))
        << "vertex at " << v.position.transpose() << " is outside the given bounds";
  }
}

TEST_F(CliTest, BuildMaxNodesGivesIncompleteGraph) {
  const CliRun r = build({"--preset", "maze", "--max-nodes", "3"});
  ASSERT_EQ(r.status, 0) << r;
  const skelgraph::SkeletonGraph graph = skelgraph::loadGraph(outPath("G.json"));
  EXPECT_FALSE(graph.meta.complete);
  EXPECT_LE(graph.counts().nodes, 3u);
  EXPECT_EQ(loadJson(outPath("G.json"))["meta"]["complete"], false);
  EXPECT_TRUE(contains(r.err, "INCOMPLETE")) << r;
}

// --------------------------------------------------------------------------- build errors

TEST_F(CliTest, BuildMissingMap) {
  const std::string map = (root_ / "inputs" / "no_such_map.pcd").string();
  expectError(build({}, map), {map, "not found"});
}

TEST_F(CliTest, BuildDirectoryAsMap) {
  const fs::path dir = root_ / "inputs" / "folder.pcd";
  fs::create_directories(dir);
  expectError(build({}, dir.string()), {dir.string(), "directory"});
}

TEST_F(CliTest, BuildEmptyMapFile) {
  const fs::path empty = root_ / "inputs" / "empty.pcd";
  writeFile(empty, "");
  expectError(build({}, empty.string()), {empty.string(), "empty"});
}

TEST_F(CliTest, BuildTruncatedBinaryPcd) {
  const fs::path cut = root_ / "inputs" / "truncated.pcd";
  fs::copy_file(maze_, cut, fs::copy_options::overwrite_existing);
  ASSERT_NE(readFile(cut).find("DATA binary\n"), std::string::npos)
      << "gen should write a binary PCD";
  fs::resize_file(cut, fs::file_size(cut) / 2);
  expectError(build({}, cut.string()), {cut.string(), "truncated"});
}

TEST_F(CliTest, BuildUnknownPresetListsPresets) {
  const CliRun r = build({"--preset", "mazy"});
  expectError(r, {"mazy"});
  for (const auto& name : skelgraph::presetNames())
    EXPECT_TRUE(contains(r.err, name)) << "valid preset '" << name << "' not listed\n" << r;
}

TEST_F(CliTest, BuildMisspelledParameterSuggestsName) {
  expectError(build({"--set", "serch_margin=0.3"}), {"serch_margin", "search_margin"});
}

TEST_F(CliTest, BuildOutOfRangeParameterNamesRange) {
  std::string range;
  for (const auto& info : skelgraph::paramTable())
    if (info.name == "search_margin") range = skelgraph::formatRange(info);
  ASSERT_FALSE(range.empty());
  expectError(build({"--set", "search_margin=-1"}), {"search_margin", range});
}

TEST_F(CliTest, BuildInvertedBounds) {
  expectError(build({"--bounds", "1,1,1,0,0,0"}), {"--bounds", "1,1,1,0,0,0"});
}

TEST_F(CliTest, BuildMalformedBounds) {
  expectError(build({"--bounds", "1,2,3"}), {"--bounds", "6", "1,2,3"});
}

TEST_F(CliTest, BuildStartOutsideBounds) {
  expectError(build({"--start", "100,0,1"}), {"start", "outside"});
}

TEST_F(CliTest, BuildStartInsideWall) {
  // The outer wall of the 12 m maze occupies x in [-6, -5.9]; y = -4.5 is a cell centre.
  const double x = -kMazeSize / 2 + 0.05;
  expectError(build({"--start", std::to_string(x) + ",-4.5,1.2"}), {"start", "obstacle"});
}

TEST_F(CliTest, BuildMaxNodesOutOfRange) {
  // A given limit is range-checked, not ignored (0 and negatives used to build everything).
  expectError(build({"--max-nodes", "0"}), {"max_nodes"});
  expectError(build({"--max-nodes", "-3"}), {"max_nodes"});
  expectError(build({"--time-limit", "-1"}), {"time_limit_s"});
}

TEST_F(CliTest, BuildUnwritableStatsLeavesNoGraph) {
  const std::string stats = (out_ / "missing_dir" / "S.json").string();
  expectError(build({"--stats-json", stats}), {stats});
}

TEST_F(CliTest, BuildTrailingCommaInStart) {
  expectError(build({"--start", "-4.5,-4.5,1.2,"}), {"--start"});
}

TEST_F(CliTest, BuildRefusesToOverwriteTheMap) {
  // -o naming the map itself used to replace the map with the graph's JSON.
  const fs::path copy = out_ / "copy.pcd";
  fs::copy_file(maze_, copy);
  const CliRun same = runCli({"build", copy.string(), "-o", copy.string()});
  EXPECT_EQ(same.status, 2) << same;
  EXPECT_EQ(same.err.rfind("skelgraph: error: ", 0), 0u) << same;
  EXPECT_TRUE(contains(same.err, copy.string())) << same;
  EXPECT_EQ(readFile(copy), readFile(maze_)) << "the map was modified";
  EXPECT_EQ(listDir(out_), std::vector<std::string>{"copy.pcd"});

  const CliRun dotted = runCli({"build", copy.string(), "-o", (out_ / "." / "copy.pcd").string(),
                                "--stats-json", outPath("S.json")});
  EXPECT_EQ(dotted.status, 2) << dotted;
  EXPECT_EQ(readFile(copy), readFile(maze_)) << "the map was modified";
  EXPECT_EQ(listDir(out_), std::vector<std::string>{"copy.pcd"});
  fs::remove(copy);

  // A map extension for the graph is refused too: it would clobber some other map.
  expectError(runCli({"build", maze_.string(), "-o", outPath("G.pcd")}),
              {"G.pcd", "json, graphml, ply, obj", "--format"});
}

// ------------------------------------------------------------- graph formats and export

TEST_F(CliTest, BuildWritesEveryFormatPolyhedraAndCorridors) {
  const CliRun json = build({"--no-timings"});
  ASSERT_EQ(json.status, 0) << json;
  const skelgraph::SkeletonGraph graph = skelgraph::loadGraph(outPath("G.json"));
  for (const std::string format : {"graphml", "ply", "obj"}) {
    SCOPED_TRACE(format);
    // By extension, and by --format for a file name that tells nothing.
    const CliRun by_ext =
        runCli({"build", maze_.string(), "-o", outPath("B." + format), "--no-timings"});
    ASSERT_EQ(by_ext.status, 0) << by_ext;
    const CliRun by_name = runCli(
        {"build", maze_.string(), "-o", outPath("B.txt"), "--format", format, "--no-timings"});
    ASSERT_EQ(by_name.status, 0) << by_name;
    EXPECT_EQ(readFile(outPath("B.txt")), readFile(outPath("B." + format)));
    // export converts the JSON graph to the same bytes.
    const CliRun exported =
        runCli({"export", outPath("G.json"), "-o", outPath("E." + format), "--no-timings"});
    ASSERT_EQ(exported.status, 0) << exported;
    EXPECT_EQ(readFile(outPath("E." + format)), readFile(outPath("B." + format)));
    EXPECT_EQ(readFile(outPath("E." + format)),
              skelgraph::graphToText(graph, skelgraph::chooseGraphFormat("x." + format), false));
  }

  const CliRun extras = runCli({"build", maze_.string(), "-o", outPath("P.json"), "--polyhedra",
                                outPath("P.obj"), "--corridors", outPath("C.json")});
  ASSERT_EQ(extras.status, 0) << extras;
  const std::string obj = readFile(outPath("P.obj"));
  std::size_t groups = 0;
  for (std::size_t at = obj.find("\ng node_"); at != std::string::npos;
       at = obj.find("\ng node_", at + 1)) {
    ++groups;
  }
  EXPECT_EQ(groups, graph.counts().nodes);
  const nlohmann::json corridors = loadJson(outPath("C.json"));
  EXPECT_EQ(corridors["corridors"].size(), graph.counts().nodes);

  // export rebuilds the same polyhedra and computes the same corridors from the map.
  const CliRun again = runCli({"export", outPath("P.json"), "--map", maze_.string(), "--polyhedra",
                               outPath("Q.obj"), "--corridors", outPath("D.json")});
  ASSERT_EQ(again.status, 0) << again;
  EXPECT_EQ(readFile(outPath("Q.obj")), obj);
  EXPECT_EQ(readFile(outPath("D.json")), readFile(outPath("C.json")));
}

TEST_F(CliTest, ExportReadsEveryMapFormatBuildReads) {
  // A mesh (room 10 x 6 x 3 m around a pillar): export must sample it as build did, or the
  // rebuilt polyhedra would differ (it once accepted only point clouds).
  const std::string room = outPath("room.obj");
  {
    std::ofstream obj(room);
    const auto box = [&](double x0, double y0, double x1, double y1, int base) {
      for (double x : {x0, x1})
        for (double y : {y0, y1})
          for (double z : {0.0, 3.0}) obj << "v " << x << " " << y << " " << z << "\n";
      const int faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                                {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
      for (const auto& f : faces)
        obj << "f " << f[0] + base << " " << f[1] + base << " " << f[2] + base << "\n";
    };
    box(0, 0, 10, 6, 1);
    box(4.5, 2.5, 5.5, 3.5, 9);
  }
  const CliRun built = runCli({"build", room, "-o", outPath("R.json"), "--preset", "machine_hall",
                               "--polyhedra", outPath("P.obj")});
  ASSERT_EQ(built.status, 0) << built;
  const CliRun exported =
      runCli({"export", outPath("R.json"), "--map", room, "--polyhedra", outPath("Q.obj")});
  ASSERT_EQ(exported.status, 0) << exported;
  EXPECT_EQ(readFile(outPath("Q.obj")), readFile(outPath("P.obj")));
  EXPECT_NE(readFile(outPath("Q.obj")).find("g node_"), std::string::npos);
}

TEST_F(CliTest, ExportErrorsLeaveNoFile) {
  ASSERT_EQ(build({}).status, 0);
  const std::string graph = (out_ / "G.json").string();
  const fs::path graph_copy = root_ / "inputs" / "export_G.json";
  fs::create_directories(graph_copy.parent_path());
  fs::copy_file(graph, graph_copy, fs::copy_options::overwrite_existing);
  fs::remove(graph);
  const std::string g = graph_copy.string();
  expectError(runCli({"export", g, "-o", outPath("E.dot")}), {"E.dot", "json, graphml, ply, obj"});
  expectError(runCli({"export", g, "-o", outPath("E.json"), "--format", "dot"}), {"dot"});
  expectError(runCli({"export", g, "--corridors", outPath("C.json")}), {"--map"});
  expectError(runCli({"export", g}), {"-o"});
  expectError(runCli({"export", g, "-o", g}), {g});
  expectError(runCli({"export", g, "--map", maze_.string(), "--polyhedra", outPath("P.stl")}),
              {"P.stl", ".ply or .obj"});
  // A later output that cannot be written removes the ones already written.
  expectError(runCli({"export", g, "-o", outPath("E.graphml"), "--map", maze_.string(),
                      "--corridors", (out_ / "missing" / "C.json").string()}),
              {"C.json"});
  expectError(build({"--corridors", (out_ / "missing" / "C.json").string(), "--polyhedra",
                     outPath("P.ply")}),
              {"C.json"});
  expectError(build({"--polyhedra", outPath("G.json")}), {"--polyhedra", "-o"});
}

TEST_F(CliTest, BuildConfigWithUnknownKeyYaml) {
  const fs::path config = root_ / "inputs" / "bad.yaml";
  writeFile(config, "search_margin: 0.3\nserch_radius: 2\n");
  expectError(build({"--config", config.string()}), {config.string(), "serch_radius"});
}

TEST_F(CliTest, BuildConfigWithUnknownKeyJson) {
  const fs::path config = root_ / "inputs" / "bad.json";
  writeFile(config, "{\"search_margin\": 0.3, \"serch_margin\": 0.4}\n");
  expectError(build({"--config", config.string()}),
              {config.string(), "serch_margin", "search_margin"});
}

// ----------------------------------------------------------------------- demo, params, help

TEST_F(CliTest, DemoWritesMapAndGraph) {
  const fs::path dir = out_ / "demo";
  const CliRun r = runCli({"demo", "--out", dir.string()});
  ASSERT_EQ(r.status, 0) << r;
  ASSERT_TRUE(fs::exists(dir / "maze.pcd"));
  ASSERT_TRUE(fs::exists(dir / "graph.json"));
  EXPECT_TRUE(contains(r.out + r.err, "nodes")) << r;
  EXPECT_GT(skelgraph::loadPointCloud((dir / "maze.pcd").string()).size(), 1000u);
  const skelgraph::SkeletonGraph graph = skelgraph::loadGraph((dir / "graph.json").string());
  EXPECT_GT(graph.vertices.size(), 5u);
  EXPECT_TRUE(graph.meta.complete);
}

// Lines strictly between the marker lines, or an explanation of what is missing.
std::string readmeBlock(const std::string& readme, bool& found, std::string& problem) {
  found = false;
  std::istringstream in(readme);
  std::string block, line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line == "<!-- params:begin -->") {
      inside = true;
    } else if (inside && line == "<!-- params:end -->") {
      found = true;
      return block;
    } else if (inside) {
      block += line + "\n";
    }
  }
  problem = inside ? "has '<!-- params:begin -->' but no '<!-- params:end -->' line"
                   : "has no '<!-- params:begin -->' line";
  return "";
}

// Without the blank lines that separate the table from the markers.
std::string trimBlankLines(const std::string& text) {
  const auto lines = nonEmptyLines(text);
  if (lines.empty()) return "";
  const std::size_t first = text.find(lines.front());
  const std::size_t last = text.rfind(lines.back()) + lines.back().size();
  return text.substr(first, last - first) + "\n";
}

TEST_F(CliTest, ParamsMarkdownMatchesReadme) {
  const CliRun r = runCli({"params", "--markdown"});
  ASSERT_EQ(r.status, 0) << r;
  EXPECT_TRUE(contains(r.out, "| `search_margin` |")) << r;

  const fs::path readme_path = fs::path(SKELGRAPH_SOURCE_DIR) / "README.md";
  const std::string regenerate =
      "regenerate it: put the output of `build/skelgraph params --markdown` between the lines "
      "<!-- params:begin --> and <!-- params:end --> in " +
      readme_path.string();
  ASSERT_TRUE(fs::exists(readme_path)) << readme_path << " does not exist; " << regenerate;
  bool found = false;
  std::string problem;
  const std::string block = readmeBlock(readFile(readme_path), found, problem);
  ASSERT_TRUE(found) << readme_path << " " << problem << "; " << regenerate;
  EXPECT_EQ(trimBlankLines(block), trimBlankLines(r.out))
      << "README.md's parameter table is out of date; " << regenerate;
}

TEST_F(CliTest, HelpMentionsExamples) {
  const CliRun top = runCli({"--help"});
  EXPECT_EQ(top.status, 0) << top;
  EXPECT_TRUE(contains(top.out, "Example")) << top;
  for (const char* command : {"build", "gen", "demo", "params"})
    EXPECT_TRUE(contains(top.out, command)) << "top-level help lacks " << command << "\n" << top;

  const CliRun sub = runCli({"build", "--help"});
  EXPECT_EQ(sub.status, 0) << sub;
  EXPECT_TRUE(contains(sub.out, "Example")) << sub;
  EXPECT_TRUE(contains(sub.out, "--bounds")) << sub;
  EXPECT_TRUE(contains(sub.out, "--stats-json")) << sub;
}

}  // namespace

// --------------------------------------------------------------------------------- replay

TEST_F(CliTest, GenScansAndReplayWriteGraphsAndAReport) {
  const std::string scans = outPath("scans");
  const CliRun gen =
      runCli({"gen", "maze", "--size", "16", "--scans", "4", "--sensor-range", "5", "-o", scans});
  ASSERT_EQ(gen.status, 0) << gen;
  const nlohmann::json sequence = loadJson(fs::path(scans) / "sequence.json");
  EXPECT_EQ(sequence["preset"], "maze");
  ASSERT_EQ(sequence["scans"].size(), 4u);
  for (const auto& scan : sequence["scans"]) {
    EXPECT_TRUE(fs::exists(fs::path(scans) / scan["file"].get<std::string>()));
    EXPECT_GT(scan["points"].get<int>(), 0);
  }

  const auto replay = [&](const std::string& out, const std::string& threads) {
    return runCli({"replay", scans, "-o", out, "--engine", "tiles", "--compare", "--queries", "10",
                   "--no-timings", "--tile-size", "8", "--every", "2", "--threads", threads});
  };
  const CliRun r = replay(outPath("rep"), "1");
  ASSERT_EQ(r.status, 0) << r;
  EXPECT_TRUE(contains(r.err + r.out, "step 4/4")) << r;
  const nlohmann::json report = loadJson(out_ / "rep" / "report.json");
  EXPECT_EQ(report["engine"], "tiles");
  ASSERT_EQ(report["steps"].size(), 4u);
  std::size_t points = 0;
  for (const auto& step : report["steps"]) {
    EXPECT_GE(step["points"].get<std::size_t>(), points);
    points = step["points"];
    EXPECT_TRUE(step["update_s"].is_null());  // --no-timings
    EXPECT_GT(step["vertices"].get<int>(), 0) << step;
    EXPECT_EQ(step["valid_fraction"], 1.0) << step;
    EXPECT_EQ(step["batch_valid_fraction"], 1.0) << step;
    for (const char* key : {"edges", "batch_vertices", "coverage", "batch_coverage", "success_rate",
                            "batch_success_rate", "tiles_rebuilt", "tiles"})
      EXPECT_TRUE(step.contains(key)) << key << " missing in " << step;
  }
  std::vector<std::string> written = listDir(out_ / "rep");
  std::sort(written.begin(), written.end());
  EXPECT_EQ(written, (std::vector<std::string>{"graph_0002.json", "graph_0004.json", "map.pcd",
                                               "report.json"}));
  EXPECT_EQ(skelgraph::loadPointCloud((out_ / "rep" / "map.pcd").string()).size(),
            report["steps"][3]["points"].get<std::size_t>());
  const skelgraph::SkeletonGraph last = skelgraph::loadGraph((out_ / "rep" / "graph_0004.json"));
  EXPECT_EQ(last.vertices.size(), report["steps"][3]["vertices"].get<std::size_t>());

  // The same replay with tiles rebuilt two at a time: the same bytes.
  const CliRun parallel = replay(outPath("rep2"), "2");
  ASSERT_EQ(parallel.status, 0) << parallel;
  EXPECT_EQ(readFile(out_ / "rep2" / "graph_0004.json"),
            readFile(out_ / "rep" / "graph_0004.json"));
  EXPECT_EQ(readFile(out_ / "rep2" / "report.json"), readFile(out_ / "rep" / "report.json"));

  // Without the check of each step: the same graphs, no validity in the report.
  const CliRun unchecked =
      runCli({"replay", scans, "-o", outPath("rep3"), "--engine", "tiles", "--no-check",
              "--no-timings", "--tile-size", "8", "--every", "2"});
  ASSERT_EQ(unchecked.status, 0) << unchecked;
  EXPECT_EQ(readFile(out_ / "rep3" / "graph_0004.json"),
            readFile(out_ / "rep" / "graph_0004.json"));
  // Parsed into a variable: a range-for over a member of the parsed temporary would outlive it.
  const nlohmann::json unchecked_report = loadJson(out_ / "rep3" / "report.json");
  for (const auto& step : unchecked_report["steps"])
    EXPECT_FALSE(step.contains("valid_fraction")) << step;
  const CliRun both = runCli({"replay", scans, "-o", outPath("rep4"), "--no-check", "--compare"});
  EXPECT_NE(both.status, 0) << both;
  EXPECT_TRUE(contains(both.err, "excludes")) << both;

  // The local engine (the default): valid at every step, the same bytes at every thread count.
  const auto local = [&](const std::string& out, const std::string& threads) {
    return runCli(
        {"replay", scans, "-o", out, "--no-timings", "--every", "1", "--threads", threads});
  };
  const CliRun l1 = local(outPath("loc1"), "1");
  ASSERT_EQ(l1.status, 0) << l1;
  const nlohmann::json local_report = loadJson(out_ / "loc1" / "report.json");
  EXPECT_EQ(local_report["engine"], "local");
  for (const auto& step : local_report["steps"]) {
    EXPECT_EQ(step["valid_fraction"], 1.0) << step;
    EXPECT_EQ(step["tiles"], 0) << step;
  }
  const CliRun l2 = local(outPath("loc2"), "2");
  ASSERT_EQ(l2.status, 0) << l2;
  for (const char* file : {"graph_0001.json", "graph_0004.json", "report.json"})
    EXPECT_EQ(readFile(out_ / "loc2" / file), readFile(out_ / "loc1" / file)) << file;
  const CliRun bad = runCli({"replay", scans, "-o", outPath("rep5"), "--engine", "fast"});
  EXPECT_NE(bad.status, 0) << bad;
  EXPECT_TRUE(contains(bad.err, "--engine")) << bad;
}

// --observed: the sensor positions of sequence.json; the graph, and the batch build it is
// compared with, keep to the space the rays saw.
TEST_F(CliTest, ReplayObservedKeepsToTheSeenSpaceAndNeedsTheSensors) {
  const std::string scans = outPath("scans");
  ASSERT_EQ(
      runCli({"gen", "maze", "--size", "16", "--scans", "4", "--sensor-range", "5", "-o", scans})
          .status,
      0);
  const CliRun r = runCli({"replay", scans, "-o", outPath("obs"), "--observed", "--compare",
                           "--inside", "--queries", "10", "--no-timings"});
  ASSERT_EQ(r.status, 0) << r;
  EXPECT_TRUE(contains(r.err, "saw free")) << r;
  const nlohmann::json report = loadJson(out_ / "obs" / "report.json");
  EXPECT_EQ(report["observed_space"], true);
  for (const auto& step : report["steps"]) {
    EXPECT_GT(step["vertices"].get<int>(), 0) << step;
    EXPECT_EQ(step["outside_seen"], 0) << step;
    EXPECT_EQ(step["valid_fraction"], 1.0) << step;
    EXPECT_EQ(step["batch_valid_fraction"], 1.0) << step;
    EXPECT_GT(step["batch_vertices"].get<int>(), 1) << step;
  }
  // Without the sensor positions (a folder of scans alone) it says what is missing.
  fs::create_directories(out_ / "bare");
  fs::copy_file(fs::path(scans) / "scan_0000.pcd", out_ / "bare" / "scan_0000.pcd");
  const CliRun bare =
      runCli({"replay", (out_ / "bare").string(), "-o", outPath("obs2"), "--observed"});
  EXPECT_EQ(bare.status, 2) << bare;
  EXPECT_TRUE(contains(bare.err, "sensor position")) << bare;
  const CliRun tiles =
      runCli({"replay", scans, "-o", outPath("obs3"), "--observed", "--engine", "tiles"});
  EXPECT_NE(tiles.status, 0) << tiles;
  EXPECT_TRUE(contains(tiles.err, "local engine")) << tiles;
}

// A folder of OctoMap snapshots of a room 6 x 4 x 2.5 m (0.1 m voxels, every wall observed):
// the first has observed the free space of x < 3 only, the second all of it. With --observed
// the graph keeps to the first half, then grows into the second; without, it is refused.
TEST_F(CliTest, ReplayOfOctomapSnapshotsFollowsTheirObservedSpace) {
  fs::create_directories(out_ / "octo");
  octomap::OcTree tree(0.1);
  const auto centre = [](int i) { return float(0.05 + 0.1 * i); };
  for (int i = -1; i <= 60; ++i)
    for (int j = -1; j <= 40; ++j)
      for (int k = -1; k <= 25; ++k) {
        const bool wall = i < 0 || i == 60 || j < 0 || j == 40 || k < 0 || k == 25;
        if (wall) tree.updateNode(octomap::point3d(centre(i), centre(j), centre(k)), true);
      }
  const auto observe = [&](int from, int to) {
    for (int i = from; i < to; ++i)
      for (int j = 0; j < 40; ++j)
        for (int k = 0; k < 25; ++k)
          tree.updateNode(octomap::point3d(centre(i), centre(j), centre(k)), false);
    tree.updateInnerOccupancy();
  };
  observe(0, 30);
  ASSERT_TRUE(tree.writeBinary(outPath("octo/step_0.bt")));
  observe(30, 60);
  ASSERT_TRUE(tree.writeBinary(outPath("octo/step_1.bt")));

  const CliRun r =
      runCli({"replay", outPath("octo"), "-o", outPath("octo-out"), "--observed", "--preset",
              "machine_hall", "--bounds", "-0.2,-0.2,-0.2,6.2,4.2,2.7", "--no-timings"});
  ASSERT_EQ(r.status, 0) << r;
  const nlohmann::json report = loadJson(out_ / "octo-out" / "report.json");
  ASSERT_EQ(report["steps"].size(), 2u);
  const auto farthest_x = [&](const char* file) {
    double x = -1;
    for (const auto& v : skelgraph::loadGraph((out_ / "octo-out" / file).string()).vertices)
      x = std::max(x, v.position.x());
    return x;
  };
  for (const auto& step : report["steps"]) {
    EXPECT_GT(step["vertices"].get<int>(), 0) << step;
    EXPECT_EQ(step["outside_seen"], 0) << step;
    EXPECT_EQ(step["valid_fraction"], 1.0) << step;
  }
  EXPECT_LT(farthest_x("graph_0001.json"), 3.5);
  EXPECT_GT(farthest_x("graph_0002.json"), 4.5);

  const CliRun plain = runCli({"replay", outPath("octo"), "-o", outPath("octo-out2")});
  EXPECT_EQ(plain.status, 2) << plain;
  EXPECT_TRUE(contains(plain.err, "--observed")) << plain;
}

TEST_F(CliTest, ReplayOfAFolderWithoutScansFails) {
  fs::create_directories(out_ / "empty");
  const CliRun r = runCli({"replay", (out_ / "empty").string(), "-o", outPath("rep")});
  EXPECT_EQ(r.status, 2) << r;
  EXPECT_TRUE(contains(r.err, "no .pcd, .ply, .xyz (scans) or .bt, .ot (OctoMaps)")) << r;
  EXPECT_FALSE(fs::exists(out_ / "rep"));
}
