// Automatic set-up against brute force and constructed clouds: floor and ceiling from the
// height histogram, downsampling, outlier removal, resolution estimate; and `skelgraph info`.

#include "shell_test_utils.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/map_setup.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

using skelgraph::PointCloud;
using skelgraph::Vec3;
using skelgraph::Vec3f;

namespace {

// A 10 x 8 m room 3 m high: floor at z = 0, ceiling at 3, walls, sampled every 0.1 m; plus
// a few stray points far below and above (reflections).
PointCloud room() {
  PointCloud c;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 80; ++j) {
      c.points.emplace_back(0.1f * i, 0.1f * j, 0.0f);
      c.points.emplace_back(0.1f * i, 0.1f * j, 3.0f);
    }
  for (int i = 0; i <= 100; ++i)
    for (int k = 1; k < 30; ++k) {
      c.points.emplace_back(0.1f * i, 0.0f, 0.1f * k);
      c.points.emplace_back(0.1f * i, 8.0f, 0.1f * k);
    }
  for (int s = 0; s < 10; ++s) {
    c.points.emplace_back(5.0f, 4.0f, -4.0f - s);
    c.points.emplace_back(5.0f, 4.0f, 9.0f + s);
  }
  return c;
}

}  // namespace

TEST(MapSetup, FloorAndCeilingFromTheHeightHistogram) {
  const auto layers = skelgraph::detectFloorCeiling(room());
  ASSERT_TRUE(layers.floor && layers.ceiling);
  EXPECT_NEAR(*layers.floor, 0.0, 0.1);
  EXPECT_NEAR(*layers.ceiling, 3.0, 0.1);
  const auto bounds = skelgraph::suggestBounds(room(), layers, 0.2);
  EXPECT_NEAR(bounds.min.z(), *layers.floor - 0.2, 1e-9);
  EXPECT_NEAR(bounds.max.z(), *layers.ceiling + 0.2, 1e-9);
  EXPECT_NEAR(bounds.min.x(), -0.2, 1e-6);
  EXPECT_NEAR(bounds.max.y(), 8.2, 1e-6);
}

TEST(MapSetup, NoLayersInASlopingTunnel) {
  // A tube rising 5 m over 50 m: no height holds a plane.
  PointCloud c;
  for (int i = 0; i < 500; ++i)
    for (int a = 0; a < 40; ++a) {
      const double t = 2 * M_PI * a / 40;
      c.points.emplace_back(0.1f * i, float(std::cos(t)), float(0.01 * i + std::sin(t)));
    }
  const auto layers = skelgraph::detectFloorCeiling(c);
  EXPECT_FALSE(layers.floor);
  EXPECT_FALSE(layers.ceiling);
}

// Few points, but not strays: a cave's deepest pocket and a roof rising at one end are
// structure, and the automatic bounds keep them; a lone reflection is not.
TEST(MapSetup, SparseStructureAtTheExtremesIsKeptStraysAreNot) {
  PointCloud c;
  // A flat-roofed chamber 20 x 10 m, floor at 0 and roof at 4, sampled every 0.1 m...
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 100; ++j) {
      c.points.emplace_back(0.1f * i, 0.1f * j, 0.0f);
      if (i < 180) c.points.emplace_back(0.1f * i, 0.1f * j, 4.0f);
    }
  // ...whose roof rises to 6 m over its last 2 m (1.6 % of the points)...
  for (int i = 180; i <= 200; ++i)
    for (int j = 0; j <= 100; ++j)
      c.points.emplace_back(0.1f * i, 0.1f * j, 4.0f + 0.1f * (i - 180));
  // ...a pocket 1.5 m deep in its floor, a few sparse points...
  for (int s = 0; s < 6; ++s) c.points.emplace_back(10.0f + 0.2f * s, 5.0f, -1.5f);
  // ...and one reflection far below.
  c.points.emplace_back(3.0f, 3.0f, -8.0f);
  const auto layers = skelgraph::detectFloorCeiling(c);
  EXPECT_NEAR(layers.z_low, -1.5, 1e-6);
  EXPECT_NEAR(layers.z_high, 6.0, 1e-6);
  EXPECT_FALSE(layers.ceiling);  // 1.6 % of the points lie above the flat part
  const auto bounds = skelgraph::suggestBounds(c, layers, 0.2);
  EXPECT_NEAR(bounds.max.z(), 6.2, 1e-6);
  EXPECT_NEAR(bounds.min.z(), layers.floor ? *layers.floor - 0.2 : -1.7, 1e-6);
}

// A forest scanned with and without its ground: the ground check tells them apart, and a
// ground robot's parameters get the artificial floor (said in one line) only without it.
TEST(MapSetup, AForestWithoutGroundGetsAnArtificialFloor) {
  skelgraph::SceneOptions options;
  const auto with_ground = skelgraph::generateScene("forest", options);
  options.with_floor = false;
  const auto without = skelgraph::generateScene("forest", options);
  EXPECT_GT(skelgraph::groundCoverage(with_ground.cloud), 0.8);
  // Under the canopy (whose underside looks like a surface in some columns).
  const auto canopy = skelgraph::detectFloorCeiling(without.cloud).canopy;
  ASSERT_TRUE(canopy);
  EXPECT_GT(skelgraph::groundCoverage(with_ground.cloud, *canopy), 0.8);
  EXPECT_LT(skelgraph::groundCoverage(without.cloud, *canopy), 0.15);

  skelgraph::SkeletonParams params = skelgraph::preset("outdoor");
  ASSERT_TRUE(params.floor_check && !params.artificial_floor);
  EXPECT_FALSE(skelgraph::addFloorWhereNoGround(params, with_ground.cloud));
  EXPECT_FALSE(params.artificial_floor);
  const auto note = skelgraph::addFloorWhereNoGround(params, without.cloud);
  ASSERT_TRUE(note);
  EXPECT_TRUE(params.artificial_floor);
  EXPECT_NE(note->find("floor_check=false"), std::string::npos) << *note;
  // Free flight needs no floor: nothing changes.
  skelgraph::SkeletonParams flying = skelgraph::preset("cave");
  EXPECT_FALSE(skelgraph::addFloorWhereNoGround(flying, without.cloud));
  // The pipeline applies it and passes the line on; the start then stands within a ray of
  // the floor (the floor checks), not in the canopy.
  const auto result = skelgraph::buildFromCloud(without.cloud, skelgraph::preset("outdoor"));
  ASSERT_EQ(result.notes.size(), 1u);
  EXPECT_LT(result.graph.meta.start.z() - without.bounds.min.z(),
            skelgraph::preset("outdoor").max_ray_length);
}

// The forest's crowns are a canopy (with and without its ground), found between the lowest
// crown's underside (2.5 m) and the trunks' tops (8 m); the automatic bounds stop under it,
// and so does the skeleton. Roofs and ceilings are surfaces, not foliage: no other scene has
// a canopy, and a room's ceiling stays its ceiling.
TEST(MapSetup, TheForestsCanopyCapsTheBoundsAndNoRoofIsOne) {
  for (const bool with_floor : {true, false}) {
    skelgraph::SceneOptions options;
    options.with_floor = with_floor;
    const auto forest = skelgraph::generateScene("forest", options);
    const auto layers = skelgraph::detectFloorCeiling(forest.cloud);
    ASSERT_TRUE(layers.canopy) << "with_floor " << with_floor;
    EXPECT_GT(*layers.canopy, 2.5);
    EXPECT_LT(*layers.canopy, 6.0);
    const auto bounds = skelgraph::suggestBounds(forest.cloud, layers, 0.2);
    EXPECT_NEAR(bounds.max.z(), *layers.canopy - 0.2, 1e-9);
    skelgraph::PipelineOptions pipeline;
    pipeline.bounds = bounds;
    const auto result =
        skelgraph::buildFromCloud(forest.cloud, skelgraph::preset("outdoor"), pipeline);
    ASSERT_GT(result.graph.vertices.size(), 20u);
    for (const auto& v : result.graph.vertices) ASSERT_LT(v.position.z(), *layers.canopy);
    // The build with the automatic bounds says so in one line.
    const auto automatic = skelgraph::buildFromPoints(forest.cloud, skelgraph::preset("outdoor"));
    EXPECT_EQ(automatic.graph.meta.bounds.max.z(), bounds.max.z());
    EXPECT_TRUE(std::any_of(automatic.notes.begin(), automatic.notes.end(),
                            [](const std::string& n) { return n.find("canopy") != n.npos; }));
  }
  for (const auto& name : skelgraph::sceneNames()) {
    if (name == "forest") continue;
    const auto scene = skelgraph::generateScene(name, {});
    EXPECT_FALSE(skelgraph::detectFloorCeiling(scene.cloud).canopy) << name;
  }
  // A flat roof 6 m up over ground and a few pillars: dense and open below, but one surface
  // per column, not foliage.
  PointCloud roof;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 200; ++j) {
      roof.points.emplace_back(0.1f * i, 0.1f * j, 0.0f);
      roof.points.emplace_back(0.1f * i, 0.1f * j, 6.0f);
    }
  for (float x : {5.0f, 15.0f})
    for (float y : {5.0f, 15.0f})
      for (int k = 0; k <= 60; ++k) roof.points.emplace_back(x, y, 0.1f * k);
  EXPECT_FALSE(skelgraph::canopyBase(roof, 0, 6));
  // The same roof as a slab of scattered foliage from 6 to 7 m is a canopy, at its underside.
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0, 1);
  PointCloud crowns;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 200; ++j) crowns.points.emplace_back(0.1f * i, 0.1f * j, 0.0f);
  for (int k = 0; k < 20000; ++k) crowns.points.emplace_back(20 * u(rng), 20 * u(rng), 6 + u(rng));
  for (float x : {5.0f, 15.0f})
    for (float y : {5.0f, 15.0f})
      for (int k = 0; k <= 60; ++k) crowns.points.emplace_back(x, y, 0.1f * k);
  const auto base = skelgraph::canopyBase(crowns, 0, 7);
  ASSERT_TRUE(base);
  EXPECT_NEAR(*base, 6.0, 0.26);
}

TEST(MapSetup, DownsampleKeepsOnePointPerVoxelWithinTheDiagonal) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0, 2);
  PointCloud c;
  for (int i = 0; i < 3000; ++i) c.points.emplace_back(u(rng), u(rng), u(rng) * 0.2f);
  const PointCloud d = skelgraph::voxelDownsample(c, 0.25);
  EXPECT_LT(d.size(), c.size());
  for (const Vec3f& p : c.points) {
    double best = 1e9;
    for (const Vec3f& q : d.points) best = std::min(best, double((p - q).norm()));
    ASSERT_LE(best, 0.25 * std::sqrt(3.0) + 1e-6);
  }
  // Kept points are real points, in cloud order.
  std::size_t at = 0;
  for (const Vec3f& q : d.points) {
    while (at < c.size() && c.points[at] != q) ++at;
    ASSERT_LT(at, c.size());
  }
}

TEST(MapSetup, OutlierRemovalDropsIsolatedPointsOnly) {
  PointCloud c = room();
  const std::size_t surface = c.size() - 20;
  c.points.emplace_back(5.0f, 4.0f, 1.5f);  // a lone point in the middle of the room
  const PointCloud kept = skelgraph::removeOutliers(c);
  EXPECT_EQ(std::count(kept.points.begin(), kept.points.end(), Vec3f(5.0f, 4.0f, 1.5f)), 0);
  EXPECT_GE(kept.size(), surface - surface / 100);  // the surfaces stay
}

// A pole in the room: its points have half the near neighbours a wall's have, and mean + 2
// stddev alone (the spacing varies little) would take it for outliers.
TEST(MapSetup, OutlierRemovalKeepsThinStructure) {
  PointCloud c = room();
  c.points.resize(c.size() - 20);  // not its far strays, which alone widen the spread
  std::vector<Vec3f> pole;
  for (float z = 0.05f; z < 2.9f; z += 0.1f) pole.emplace_back(3.0f, 3.0f, z);
  c.points.insert(c.points.end(), pole.begin(), pole.end());
  c.points.emplace_back(6.0f, 5.0f, 1.5f);  // a lone point
  const PointCloud kept = skelgraph::removeOutliers(c);
  for (const Vec3f& p : pole)
    EXPECT_EQ(std::count(kept.points.begin(), kept.points.end(), p), 1) << p.transpose();
  EXPECT_EQ(std::count(kept.points.begin(), kept.points.end(), Vec3f(6.0f, 5.0f, 1.5f)), 0);
}

TEST(MapSetup, ResolutionIsTheMedianSpacing) {
  EXPECT_NEAR(skelgraph::estimateResolution(room()), 0.1, 1e-3);
}

TEST(InfoCommand, DescribesAMapAsJsonAndText) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("skelgraph_test_info_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path map = dir / "room.pcd";
  skelgraph::savePcd(room(), map.string());
  const fs::path out = dir / "info.json", log = dir / "log.txt";
  const std::string cli = skelgraph::testing::shellQuote(SKELGRAPH_CLI);
  ASSERT_EQ(skelgraph::testing::runShell(
                "(" + cli + " info " + map.string() + " --json > " + out.string() + ")", log),
            0)
      << skelgraph::testing::readFile(log);
  const auto j = nlohmann::json::parse(skelgraph::testing::readFile(out));
  EXPECT_EQ(j["format"], "pcd-binary");
  EXPECT_EQ(j["points"], room().size());
  EXPECT_EQ(j["points_skipped"], 0);
  EXPECT_NEAR(j["resolution_m"].get<double>(), 0.1, 1e-3);
  EXPECT_NEAR(j["floor_z"].get<double>(), 0.0, 0.1);
  EXPECT_NEAR(j["ceiling_z"].get<double>(), 3.0, 0.1);
  EXPECT_NEAR(j["extent"]["min"][2].get<double>(), -13.0, 1e-5);  // strays count in the extent
  EXPECT_LT(j["suggested_bounds"]["min"][2].get<double>(), 0.0);
  EXPECT_GT(j["suggested_bounds"]["min"][2].get<double>(), -0.5);  // but not in the bounds
  ASSERT_EQ(skelgraph::testing::runShell(cli + " info " + map.string(), log), 0);
  const std::string text = skelgraph::testing::readFile(log);
  EXPECT_NE(text.find("format:     pcd-binary"), std::string::npos) << text;
  EXPECT_NE(text.find("ceiling:    3."), std::string::npos) << text;
  EXPECT_NE(skelgraph::testing::runShell(cli + " info " + (dir / "missing.pcd").string(), log), 0);
  EXPECT_NE(skelgraph::testing::readFile(log).find("skelgraph: error: "), std::string::npos);
  fs::remove_all(dir);
}
