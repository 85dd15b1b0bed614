// End to end on the shared sample maps (tests/sample_maps.hpp says where they are found):
// each one builds with `skelgraph build MAP --preset P` and nothing else, one preset per
// map family, and `skelgraph eval --inside` (coverage and queries drawn from the space the
// scan encloses) finds every vertex and edge valid, the vertices inside the structure, nearly
// all of the graph in one piece, and most of the enclosed free space covered and joined; the
// open scans in tiles too. Floors sit
// a little under what was measured (BENCHMARK.md); skipped where the maps are absent.

#include "sample_maps.hpp"
#include "shell_test_utils.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using skelgraph::testing::readFile;
using skelgraph::testing::runShell;
using skelgraph::testing::shellQuote;

namespace {

struct RealMap {
  const char* file;
  const char* preset;
  double min_coverage;   ///< fraction of sampled enclosed free points that see a vertex
  double min_success;    ///< fraction of random queries between them that the graph answers
  int max_vertices;      ///< sparse: no pile-up of vertices (an open scan's outside would add
                         ///< thousands)
  bool slow;             ///< over 10 s on one core: runs only with SKELGRAPH_SLOW_TESTS=1
  double tile_size = 0;  ///< m, built in tiles of this side (--tile-size); 0: one build
};

class RealMapTest : public ::testing::TestWithParam<RealMap> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skelgraph_test_real_" + std::to_string(::getpid()) + "_" + GetParam().preset);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_P(RealMapTest, BuildsAValidConnectedGraphWithThePresetAlone) {
  SKIP_WITHOUT_SAMPLE_MAP(GetParam().file);
  const fs::path map = skelgraph::testing::sampleMap(GetParam().file);
  if (GetParam().slow && std::getenv("SKELGRAPH_SLOW_TESTS") == nullptr)
    GTEST_SKIP() << GetParam().file << " takes over 10 s; set SKELGRAPH_SLOW_TESTS=1";
  const fs::path graph = dir_ / (std::string(GetParam().file) + ".json");
  const fs::path log = dir_ / "log.txt";
  const std::string cli = shellQuote(SKELGRAPH_CLI);
  const std::string tiles =
      GetParam().tile_size > 0 ? " --tile-size " + std::to_string(GetParam().tile_size) : "";
  ASSERT_EQ(runShell(cli + " build " + shellQuote(map.string()) + " -o " +
                         shellQuote(graph.string()) + " --preset " + GetParam().preset + tiles,
                     log),
            0)
      << readFile(log);
  const auto built = nlohmann::json::parse(readFile(graph));
  const std::string backend = built["meta"]["backend"];
  EXPECT_TRUE(backend == "kdtree" || backend == "grid") << backend;
  // A small eval keeps the test to seconds; validity is checked on every vertex and edge.
  const fs::path report = dir_ / "eval.json";
  // In a subshell: runShell sends the subshell's own output to the log.
  ASSERT_EQ(
      runShell("(" + cli + " eval " + shellQuote(graph.string()) + " --map " +
                   shellQuote(map.string()) + " --inside --queries 30 --samples 500 --json > " +
                   shellQuote(report.string()) + ")",
               log),
      0)
      << readFile(log);
  const auto r = nlohmann::json::parse(readFile(report));
  EXPECT_EQ(r["validity"]["valid_vertex_fraction"], 1.0);
  EXPECT_EQ(r["validity"]["valid_edge_fraction"], 1.0);
  const auto& counts = r["counts"];
  const int vertices = counts["nodes"].get<int>() + counts["gates"].get<int>();
  EXPECT_GE(counts["nodes"].get<int>(), 10);
  EXPECT_LE(vertices, GetParam().max_vertices);
  EXPECT_GE(counts["largest_component"].get<double>(), 0.95 * vertices) << counts.dump();
  EXPECT_LE(r["free_space"]["outside_vertex_fraction"].get<double>(), 0.01)
      << r["free_space"].dump();
  EXPECT_GE(r["coverage"]["fraction"].get<double>(), GetParam().min_coverage);
  EXPECT_GE(r["queries"]["success_rate"].get<double>(), GetParam().min_success)
      << r["queries"].dump();
}

// One preset per family: buildings machine_hall, halls multi_floor_hall, caves and mines
// cave.
INSTANTIATE_TEST_SUITE_P(
    SharedMaps, RealMapTest,
    ::testing::Values(RealMap{"geb079.pcd", "machine_hall", 0.96, 0.93, 400, false},
                      RealMap{"geb079.bt", "machine_hall", 0.94, 0.85, 250, false},
                      RealMap{"fr_078_tidyup.bt", "machine_hall", 0.96, 0.93, 150, false},
                      RealMap{"hku_hall.pcd", "multi_floor_hall", 0.96, 0.93, 1200, false},
                      RealMap{"mine_ramp_crop.pcd", "cave", 0.96, 0.93, 1500, false},
                      RealMap{"willow_office.stl", "machine_hall", 0.96, 0.93, 1500, false},
                      RealMap{"espeleo_cave.ply", "cave", 0.96, 0.93, 1000, false},
                      // In tiles: the open scans' empty boxes cut by the tiles' sides (which
                      // must not close them in) and the seams.
                      RealMap{"mine_ramp_crop.pcd", "cave", 0.96, 0.93, 1500, false, 30},
                      RealMap{"espeleo_cave.ply", "cave", 0.96, 0.93, 1000, false, 20}),
    [](const ::testing::TestParamInfo<RealMap>& info) {
      std::string name = info.param.file;
      if (info.param.tile_size > 0) name += "_tiles_" + std::to_string(int(info.param.tile_size));
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });
