// The automatic start computes only some clearances; it must choose exactly the point that
// sorting every lattice point's clearance would.

#include "map/enclosure.hpp"
#include "map/occupancy_grid.hpp"
#include "skeleton/floor_check.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/scenes.hpp"
#include "skelgraph/skeleton.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph {
namespace {

// The plain definition: every clearance, sorted (stable: lattice order among equals), the
// first that lies in the largest enclosed piece (with the inside restriction) and passes
// the floor and enclosure tests.
std::optional<Vec3> startBySortingEverything(const DistanceMap& map, const Aabb& bounds,
                                             const SkeletonParams& params) {
  const detail::ObstacleField field(map, bounds, params);
  const int min_hits = map_detail::enclosureHitsFor(params.inside_fraction);
  const map_detail::OccupancyGrid grid(field, bounds, params.search_margin, params.search_margin,
                                       std::size_t(1) << 31);
  const auto largest = grid.largestComponent(map_detail::enclosedCells(
      grid, min_hits, map_detail::EnclosureFaces::ofBuild(bounds, params.artificial_floor, {}, 0)));
  const double spacing = std::max(0.5, 2 * params.resolution);
  const Vec3 size = bounds.extent();
  const int nx = std::max(1, int(size.x() / spacing));
  const int ny = std::max(1, int(size.y() / spacing));
  const int nz = std::max(1, int(size.z() / spacing));
  std::vector<std::pair<double, Vec3>> candidates;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const Vec3 p = bounds.min + Vec3((ix + 0.5) * size.x() / nx, (iy + 0.5) * size.y() / ny,
                                         (iz + 0.5) * size.z() / nz);
        const double clearance = field.distance(p);
        if (clearance > 1.1 * params.search_margin && clearance < params.max_ray_length &&
            (min_hits == 0 || map_detail::testPointBit(grid, largest, p)))
          candidates.emplace_back(clearance, p);
      }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [clearance, p] : candidates) {
    if (params.floor_check && !detail::floorHeightBelow(field, p, params.max_ray_length)) continue;
    if (min_hits == 0 || detail::enclosedByMap(field, p, params.max_ray_length, min_hits)) return p;
  }
  return std::nullopt;
}

struct Case {
  std::string scene;
  double size;
  bool artificial_floor;
};

// Each case's scene, its map and its preset's parameters (with the case's floor).
class FindStartTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const Case& c = GetParam();
    SceneOptions options;
    options.size = c.size;
    scene_ = generateScene(c.scene, options);
    map_.emplace(scene_.cloud);
    params_ = preset(scene_.preset);
    params_.artificial_floor = c.artificial_floor;
  }

  Scene scene_;
  std::optional<KdTreeMap> map_;
  SkeletonParams params_;
};

TEST_P(FindStartTest, ChoosesThePointThatSortingAllClearancesChooses) {
  const Case& c = GetParam();
  const Scene& scene = scene_;
  const KdTreeMap& map = *map_;
  const SkeletonParams& params = params_;
  const auto expected = startBySortingEverything(map, scene.bounds, params);
  const auto found = findStart(map, scene.bounds, params);
  ASSERT_EQ(found.has_value(), expected.has_value());
  if (expected) EXPECT_EQ(*found, *expected) << c.scene;
}

// A test asked only of the candidates taken in clearance order chooses what the same test
// asked of every lattice point first does: the candidate of largest clearance that passes.
TEST_P(FindStartTest, ALateTestChoosesWhatAnEarlyOneDoes) {
  const Case& c = GetParam();
  const Scene& scene = scene_;
  const KdTreeMap& map = *map_;
  const SkeletonParams& params = params_;
  const detail::ObstacleField field(map, scene.bounds, params);
  // A test that refuses the best candidates: those with fewer than 20 of 26 directions
  // meeting the map within the ray, and those in the lower half of the bounds in x.
  const double middle = scene.bounds.center().x();
  const auto test = [&](const Vec3& p) {
    return p.x() > middle && detail::enclosedByMap(field, p, params.max_ray_length, 20);
  };
  const auto early = detail::findStartWhere(map, scene.bounds, params, test);
  const auto late = detail::findStartWhere(map, scene.bounds, params, {}, test);
  const auto split = detail::findStartWhere(
      map, scene.bounds, params, [&](const Vec3& p) { return p.x() > middle; },
      [&](const Vec3& p) { return detail::enclosedByMap(field, p, params.max_ray_length, 20); });
  ASSERT_EQ(late.has_value(), early.has_value());
  ASSERT_EQ(split.has_value(), early.has_value());
  if (early) {
    EXPECT_EQ(*late, *early) << c.scene;
    EXPECT_EQ(*split, *early) << c.scene;
    EXPECT_GT(early->x(), middle);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, FindStartTest,
                         ::testing::Values(Case{"maze", 20, true}, Case{"maze", 20, false},
                                           Case{"office", 0, false}, Case{"cave", 0, false},
                                           Case{"forest", 0, false}, Case{"multistorey", 0, false}),
                         [](const auto& info) {
                           return info.param.scene + (info.param.artificial_floor ? "_floor" : "");
                         });

// A start that cannot grow names the parameter that would let it.
TEST(StartErrors, EachReasonNamesTheParameterThatHelps) {
  // A single wall 8 m from the start, the bounds' planes farther: its rays (4.5 m) hit nothing.
  PointCloud cloud;
  for (double y = -5; y <= 5; y += 0.1)
    for (double z = 0; z <= 3; z += 0.1) cloud.points.emplace_back(8.0f, float(y), float(z));
  const KdTreeMap map(cloud);
  SkeletonParams params = preset("cave");
  params.inside_fraction = 0;
  const Aabb bounds{Vec3(-2, -6, -10), Vec3(9, 6, 20)};  // planes far beyond the rays
  const auto message = [&](const SkeletonParams& p) {
    try {
      buildSkeleton(map, bounds, Vec3(0, 0, 1.5), p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(params).find("raise max_ray_length"), std::string::npos) << message(params);
  SkeletonParams walking = params;
  walking.floor_check = true;
  walking.artificial_floor = false;
  const std::string no_floor = message(walking);
  EXPECT_NE(no_floor.find("floor_check=false"), std::string::npos) << no_floor;
  EXPECT_NE(no_floor.find("artificial_floor=true"), std::string::npos) << no_floor;
}

}  // namespace
}  // namespace skelgraph
