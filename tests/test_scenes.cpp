// Procedural scenes: determinism, the layout each scene promises (cells, storeys, loops),
// free start and probes (against a k-d tree), bounds, and reachability of every probe from
// the start through free space (a voxel flood fill), which is what a complete skeleton needs.

#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <stdexcept>

using skelgraph::Scene;
using skelgraph::SceneOptions;
using skelgraph::Vec3;

namespace {

SceneOptions sized(double size, std::uint64_t seed = 1) {
  SceneOptions o;
  o.size = size;
  o.seed = seed;
  return o;
}

// The small sizes used for the quick per-scene checks.
const std::map<std::string, double> kSmall = {
    {"maze", 15}, {"office", 16}, {"multistorey", 24}, {"cave", 30}, {"forest", 12}};

void expectFree(const Scene& s) {
  const skelgraph::KdTreeMap map(s.cloud);
  EXPECT_GE(map.distance(s.start), 0.5) << s.name << " start " << s.start.transpose();
  for (const Vec3& p : s.probes)
    EXPECT_GE(map.distance(p), 0.4) << s.name << " probe " << p.transpose();
}

// Flood fill over 0.2 m voxels inside the bounds, from the start; a voxel is blocked if it
// holds a point. Returns the probes that were not reached.
std::size_t unreachedProbes(const Scene& s) {
  const double res = 0.2;
  const Vec3 lo = s.bounds.min;
  const Eigen::Vector3i n = ((s.bounds.max - lo) / res).array().ceil().cast<int>().max(1);
  auto index = [&](const Eigen::Vector3i& v) {
    return (std::size_t(v.x()) * std::size_t(n.y()) + std::size_t(v.y())) * std::size_t(n.z()) +
           std::size_t(v.z());
  };
  auto voxel = [&](const Vec3& p) {
    return Eigen::Vector3i(((p - lo) / res).array().floor().cast<int>().max(0).min(n.array() - 1));
  };
  std::vector<char> state(std::size_t(n.prod()), 0);  // 1 blocked, 2 reached
  for (const auto& p : s.cloud.points)
    if (s.bounds.contains(p.cast<double>())) state[index(voxel(p.cast<double>()))] = 1;
  std::deque<Eigen::Vector3i> queue{voxel(s.start)};
  state[index(queue.front())] = 2;
  while (!queue.empty()) {
    const Eigen::Vector3i v = queue.front();
    queue.pop_front();
    for (int axis = 0; axis < 3; ++axis)
      for (const int step : {-1, 1}) {
        Eigen::Vector3i w = v;
        w[axis] += step;
        if (w[axis] < 0 || w[axis] >= n[axis] || state[index(w)] != 0) continue;
        state[index(w)] = 2;
        queue.push_back(w);
      }
  }
  std::size_t missed = 0;
  for (const Vec3& p : s.probes) missed += state[index(voxel(p))] != 2;
  return missed;
}

void expectInsideBounds(const Scene& s, bool trunks_above = false) {
  const double tol = 1e-4;  // points are floats
  for (const auto& pf : s.cloud.points) {
    const Vec3 p = pf.cast<double>();
    const bool in = (p.array() >= s.bounds.min.array() - tol).all() &&
                    (p.array() <= s.bounds.max.array() + tol).all();
    if (!in && !(trunks_above && p.z() > s.bounds.max.z())) {
      ADD_FAILURE() << s.name << ": point " << p.transpose() << " outside the bounds";
      return;
    }
  }
}

}  // namespace

TEST(Scenes, NamesAndUnknownName) {
  const std::vector<std::string> names = skelgraph::sceneNames();
  EXPECT_EQ(names, (std::vector<std::string>{"maze", "office", "multistorey", "cave", "forest",
                                             "campus"}));
  try {
    skelgraph::generateScene("labyrinth");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    for (const std::string& n : names) EXPECT_NE(std::string(e.what()).find(n), std::string::npos);
  }
}

TEST(Scenes, RefusesBadOptions) {
  SceneOptions o;
  o.point_spacing = 0;
  EXPECT_THROW(skelgraph::generateScene("maze", o), std::invalid_argument);
  EXPECT_THROW(skelgraph::generateScene("maze", sized(-5)), std::invalid_argument);
  EXPECT_THROW(skelgraph::generateScene("multistorey", sized(10)), std::invalid_argument);
}

TEST(Scenes, DeterministicForASeed) {
  for (const auto& [name, size] : kSmall) {
    const Scene a = skelgraph::generateScene(name, sized(size, 7));
    const Scene b = skelgraph::generateScene(name, sized(size, 7));
    const Scene c = skelgraph::generateScene(name, sized(size, 8));
    EXPECT_TRUE(a.cloud.points == b.cloud.points) << name;
    EXPECT_TRUE(a.probes == b.probes) << name;
    EXPECT_FALSE(a.cloud.points == c.cloud.points) << name;
    EXPECT_EQ(a.name, name);
  }
}

TEST(Scenes, SmallScenesAreSoundForSeveralSeeds) {
  for (const auto& [name, size] : kSmall)
    for (const std::uint64_t seed : {1, 2, 3}) {
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const Scene s = skelgraph::generateScene(name, sized(size, seed));
      EXPECT_FALSE(s.cloud.empty());
      EXPECT_FALSE(s.probes.empty());
      EXPECT_TRUE(s.bounds.isValid());
      EXPECT_NO_THROW(skelgraph::preset(s.preset)) << s.preset;
      expectFree(s);
      expectInsideBounds(s, name == "forest");
      EXPECT_EQ(unreachedProbes(s), 0u);
    }
}

TEST(Scenes, MazeAtDefaultSize) {
  const Scene s = skelgraph::generateScene("maze");
  EXPECT_EQ(s.probes.size(), 400u);  // 20 x 20 cells of 3 m
  EXPECT_GE(s.loops, 30u);           // about 10% of the perfect maze's 361 walls
  EXPECT_LE(s.loops, 40u);
  EXPECT_GT(s.cloud.size(), 800000u);
  EXPECT_LT(s.cloud.size(), 1200000u);
  EXPECT_EQ(s.bounds.min, Vec3(-30, -30, 0));
  EXPECT_EQ(s.bounds.max, Vec3(30, 30, 2.5));
  EXPECT_EQ(s.preset, "maze");
  EXPECT_EQ(s.storey_floors, std::vector<double>{0.0});
  expectFree(s);
  expectInsideBounds(s);
  EXPECT_EQ(unreachedProbes(s), 0u);
}

TEST(Scenes, MazeOptions) {
  SceneOptions coarse = sized(15);
  coarse.point_spacing = 0.2;
  SceneOptions bare = sized(15);
  bare.with_floor = false;
  const std::size_t full = skelgraph::generateScene("maze", sized(15)).cloud.size();
  const std::size_t sparse = skelgraph::generateScene("maze", coarse).cloud.size();
  const Scene no_floor = skelgraph::generateScene("maze", bare);
  EXPECT_NEAR(double(sparse) / double(full), 0.25, 0.06);
  EXPECT_LT(no_floor.cloud.size(), full - 150 * 150 / 2);
  // Without the floor nothing lies on the ground away from the walls.
  const skelgraph::KdTreeMap map(no_floor.cloud);
  EXPECT_GT(map.distance(Vec3(no_floor.start.x(), no_floor.start.y(), 0)), 1.0);
  EXPECT_EQ(skelgraph::generateScene("maze", sized(15)).probes.size(), 25u);
}

TEST(Scenes, OfficeHasRoomsDoorsAndLoops) {
  const Scene s = skelgraph::generateScene("office", sized(20));
  EXPECT_GE(s.loops, 2u);
  EXPECT_EQ(s.bounds.max.z(), 2.7);
  EXPECT_EQ(s.storey_floors, std::vector<double>{0.0});
  // Ceiling sampled: straight above the start there is a point at 2.7 m.
  const skelgraph::KdTreeMap map(s.cloud);
  EXPECT_NEAR(map.distance(Vec3(s.start.x(), s.start.y(), 2.6)), 0.1, 0.02);
  EXPECT_NEAR(map.distance(Vec3(s.start.x(), s.start.y(), 0.1)), 0.1, 0.02);
  // Two rows of rooms on each side of the corridor, plus corridor probes.
  EXPECT_EQ(s.probes.size() % 4, 1u);
}

TEST(Scenes, MultistoreyHasThreeStoreysJoinedByRamps) {
  const Scene s = skelgraph::generateScene("multistorey", sized(24));
  EXPECT_EQ(s.storey_floors, (std::vector<double>{0, 3, 6}));
  EXPECT_EQ(s.bounds.min.z(), 0);
  EXPECT_EQ(s.bounds.max.z(), 9);
  EXPECT_EQ(s.preset, "multi_floor_hall");
  std::set<double> probe_heights;
  for (const Vec3& p : s.probes) probe_heights.insert(p.z());
  EXPECT_EQ(probe_heights, (std::set<double>{1.2, 4.2, 7.2}));
  EXPECT_GE(s.loops, 1u);
}

TEST(Scenes, CaveHasLoopsAndSlopes) {
  const Scene s = skelgraph::generateScene("cave", sized(30));
  EXPECT_GE(s.loops, 1u);
  EXPECT_TRUE(s.storey_floors.empty());
  EXPECT_GT(s.bounds.extent().z(), 5.0);  // tunnels climb and fall
  EXPECT_EQ(s.preset, "cave");
}

TEST(Scenes, ForestTrunksAreApart) {
  const Scene s = skelgraph::generateScene("forest", sized(20));
  EXPECT_EQ(s.preset, "outdoor");
  EXPECT_EQ(s.bounds.max.z(), 3.0);
  std::size_t tall = 0;
  for (const auto& p : s.cloud.points) tall += p.z() > 3.9f;
  EXPECT_GT(tall, 1000u);  // trunks of 4-8 m rise above the bounds
}

TEST(Scenes, CampusHasBuildingsTreesAndGroundAndIsDeterministic) {
  const Scene s = skelgraph::generateScene("campus", sized(120, 3));
  EXPECT_EQ(s.preset, "outdoor");
  EXPECT_DOUBLE_EQ(s.bounds.extent().x(), 120);
  EXPECT_DOUBLE_EQ(s.bounds.extent().y(), 120);
  std::size_t ground = 0, raised = 0;
  for (const auto& p : s.cloud.points) {
    ground += std::fabs(p.z()) < 1e-4;
    raised += p.z() > 2.0;
  }
  EXPECT_GT(ground, 120u * 120u * 50u);  // most of the ground, at 0.1 m
  EXPECT_GT(raised, 10000u);             // walls, roofs, crowns
  EXPECT_FALSE(s.probes.empty());        // rooms and storeys of its buildings
  expectFree(s);
  expectInsideBounds(s, true);
  const Scene again = skelgraph::generateScene("campus", sized(120, 3));
  EXPECT_TRUE(again.cloud.points == s.cloud.points);
  EXPECT_THROW(skelgraph::generateScene("campus", sized(30)), std::invalid_argument);
}
