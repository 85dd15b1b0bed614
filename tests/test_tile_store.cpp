// A map cut into a folder of tiles (tile_store.hpp): the build from the folder is the tiled
// build of the map, byte for byte, at every worker count and tile order; the folder's index
// reads back what the cut decided; broken folders are refused with a reason.

#include "skelgraph/graph_io.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/scenes.hpp"
#include "skelgraph/tile_store.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace skelgraph;
namespace fs = std::filesystem;

// Each test runs in a process of its own, several at once (ctest -j): folders per process.
fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() /
         ("skelgraph_tile_store_" + std::to_string(::getpid()) + "_" + name);
}

class TileStoreTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SceneOptions scene_options;
    scene_options.size = 24;
    const Scene scene = generateScene("maze", scene_options);
    params_ = preset(scene.preset);
    options_.tiles.tile_size = 9;
    cloud_ = new PointCloud(scene.cloud);
    folder_ = new fs::path(scratch("test"));
    fs::remove_all(*folder_);
    const PreparedMap map = prepareMap(*cloud_, params_, {}, "maze24");
    writeTileStore(prepareTiledBuild(map, params_, options_), folder_->string());
    whole_ = new std::string(graphToJson(buildFromPrepared(map, params_, options_).graph, false));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*folder_);
    delete folder_;
    delete whole_;
    delete cloud_;
  }

  static inline SkeletonParams params_;
  static inline MapBuildOptions options_;
  static inline PointCloud* cloud_ = nullptr;
  static inline fs::path* folder_ = nullptr;
  static inline std::string* whole_ = nullptr;
};

TEST_F(TileStoreTest, BuildFromTheFolderIsTheTiledBuildOfTheMap) {
  const TileStore store = openTileStore(folder_->string());
  EXPECT_EQ(store.map, "maze24");
  EXPECT_EQ(store.map_points, cloud_->size());
  EXPECT_EQ(store.size(), 9u);  // 24 m and the bounds' margin in 3 x 3 tiles
  EXPECT_DOUBLE_EQ(*store.tiles.tile_overlap, params_.max_ray_length);
  EXPECT_TRUE(store.params.artificial_floor == params_.artificial_floor || !store.notes.empty());
  // A point near a seam is in each tile that needs it: more points written than the map has.
  std::size_t written = 0;
  for (std::size_t n : store.tile_points) written += n;
  EXPECT_GT(written, cloud_->size());

  const MapBuildResult built = buildFromTileStore(store);
  EXPECT_EQ(graphToJson(built.graph, false), *whole_);
  EXPECT_EQ(built.backend.name, "tiles");
  EXPECT_EQ(built.map.name, "maze24");
  EXPECT_TRUE(built.map.cloud.empty());

  StoreBuildOptions two;
  two.workers = 2;
  two.reverse_order = true;
  EXPECT_EQ(graphToJson(buildFromTileStore(store, two).graph, false), *whole_);

  // The tiles built one by one (as on other machines), then stitched here.
  std::vector<SkeletonGraph> tiles;
  for (std::size_t t = 0; t < store.size(); ++t) tiles.push_back(buildStoreTile(store, t));
  EXPECT_EQ(graphToJson(finishTileStore(store, tiles).graph, false), *whole_);
  tiles.pop_back();
  EXPECT_THROW(finishTileStore(store, tiles), std::invalid_argument);
  EXPECT_THROW(loadStoreTile(store, store.size()), std::invalid_argument);
}

TEST_F(TileStoreTest, ACutReplacesAnEarlierOneAndRefusesOtherFolders) {
  const fs::path again = scratch("again");
  fs::remove_all(again);
  fs::copy(*folder_, again);
  const PreparedMap map = prepareMap(*cloud_, params_, {}, "maze24");
  MapBuildOptions coarser = options_;
  coarser.tiles.tile_size = 13;
  const TileStore cut = writeTileStore(prepareTiledBuild(map, params_, coarser), again.string());
  EXPECT_EQ(cut.size(), 4u);
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(again))
    files += entry.path().extension() == ".pcd";
  EXPECT_EQ(files, 4u);  // the earlier cut's nine tiles are gone
  EXPECT_EQ(openTileStore(again.string()).size(), 4u);
  // What a cut that failed half-way leaves (tile files, no index) may be cut into again.
  fs::remove(again / kTileIndexName);
  EXPECT_EQ(writeTileStore(prepareTiledBuild(map, params_, options_), again.string()).size(), 9u);

  const fs::path other = scratch("other");
  fs::remove_all(other);
  fs::create_directories(other);
  std::ofstream(other / "notes.txt") << "mine\n";
  try {
    writeTileStore(prepareTiledBuild(map, params_, options_), other.string());
    ADD_FAILURE() << "a folder with other files was written into";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(isTileStore(other.string()));
  fs::remove_all(other);
  fs::remove_all(again);
}

TEST_F(TileStoreTest, BrokenFoldersAreRefusedWithAReason) {
  const auto refusal = [](const fs::path& folder) {
    try {
      openTileStore(folder.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(opened)");
  };
  const fs::path broken = scratch("broken");
  fs::remove_all(broken);
  fs::create_directories(broken);
  EXPECT_NE(refusal(broken).find("no tiles.json"), std::string::npos) << refusal(broken);

  fs::remove_all(broken);
  fs::copy(*folder_, broken);
  fs::remove(broken / "tile_00004.pcd");
  EXPECT_NE(refusal(broken).find("tile_00004.pcd is missing"), std::string::npos)
      << refusal(broken);

  std::ofstream(broken / kTileIndexName) << R"({"format": "skelgraph tiles", "version": 99})";
  EXPECT_NE(refusal(broken).find("version 99"), std::string::npos) << refusal(broken);
  std::ofstream(broken / kTileIndexName) << "{not json";
  EXPECT_NE(refusal(broken).find("tiles.json"), std::string::npos) << refusal(broken);
  fs::remove_all(broken);
}

}  // namespace
