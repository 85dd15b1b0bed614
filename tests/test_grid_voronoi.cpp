// The grid Voronoi partition against a plain reference: a breadth-first search over
// forEachNeighbour for labels and depths, and every open neighbour pair for the meetings.

#include "map/occupancy_grid.hpp"
#include "skeleton/grid_voronoi.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <vector>

namespace skelgraph {
namespace {

using detail::GridVoronoi;
using map_detail::OccupancyGrid;

struct Fixture {
  Scene scene;
  KdTreeMap map;
  OccupancyGrid grid;
  explicit Fixture(const char* name)
      : scene(generateScene(name)),
        map(scene.cloud),
        grid(map, scene.bounds, 0.25, 0.25, 10'000'000) {}
};

// Sources every `spacing` free cells (in index order), labelled 0, 1, 2, ... but listed in
// a scrambled order, plus a repeated cell (its first label must win).
std::vector<std::pair<std::uint32_t, std::uint32_t>> spreadSources(const OccupancyGrid& grid,
                                                                   std::size_t spacing) {
  std::vector<std::uint32_t> cells;
  for (std::size_t c = 0, free_seen = 0; c < grid.cellCount(); ++c) {
    if (grid.isFree(c) && free_seen++ % spacing == 0) cells.push_back(std::uint32_t(c));
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sources;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::size_t j = (i * 7919) % cells.size();  // scrambled; a repeat is harmless
    sources.emplace_back(cells[j], std::uint32_t(sources.size()));
  }
  sources.emplace_back(sources.front().first, std::uint32_t(sources.size()));
  return sources;
}

// The reference searches' start: each source's free cell labelled, the first label winning.
std::vector<std::size_t> seedSearch(
    const OccupancyGrid& grid, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& sources,
    std::vector<std::uint32_t>& label) {
  std::vector<std::size_t> queue;
  for (const auto& [cell, l] : sources) {
    if (!grid.isFree(cell) || label[cell] != GridVoronoi::kNone) continue;
    label[cell] = l;
    queue.push_back(cell);
  }
  return queue;
}

// With `passable` (freeBits()' layout), only the free cells it holds are searched.
void checkAgainstReference(const OccupancyGrid& grid,
                           const std::vector<std::pair<std::uint32_t, std::uint32_t>>& sources,
                           const std::vector<std::uint64_t>* passable = nullptr) {
  constexpr std::uint32_t kNone = GridVoronoi::kNone;
  const auto left_out = [&](std::size_t cell) {
    return passable != nullptr && ((*passable)[cell >> 6] >> (cell & 63) & 1u) == 0;
  };
  std::vector<std::uint32_t> label(grid.cellCount(), kNone), depth(grid.cellCount(), 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> kept;
  for (const auto& source : sources)
    if (!left_out(source.first)) kept.push_back(source);
  std::vector<std::size_t> queue = seedSearch(grid, kept, label);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t cell = queue[head];
    grid.forEachNeighbour(cell, [&](std::size_t n) {
      if (label[n] != kNone || left_out(n)) return;
      label[n] = label[cell];
      depth[n] = depth[cell] + 1;
      queue.push_back(n);
    });
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> fewest;
  for (std::size_t cell = 0; cell < grid.cellCount(); ++cell) {
    if (label[cell] == kNone) continue;
    grid.forEachNeighbour(cell, [&](std::size_t n) {
      if (label[n] == label[cell] || label[n] == kNone) return;
      const auto key = std::minmax(label[cell], label[n]);
      const std::uint32_t steps = depth[cell] + depth[n] + 1;
      auto [it, added] = fewest.emplace(key, steps);
      if (!added) it->second = std::min(it->second, steps);
    });
  }
  ASSERT_GT(fewest.size(), 20u) << "too few regions touch for a meaningful test";

  const GridVoronoi voronoi(grid, sources, nullptr, passable);
  for (std::uint32_t cell = 0; cell < grid.cellCount(); ++cell) {
    ASSERT_EQ(voronoi.label(cell), label[cell]) << "cell " << cell;
    if (label[cell] != kNone) ASSERT_EQ(voronoi.depth(cell), depth[cell]) << "cell " << cell;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> got;
  const GridVoronoi::Meeting* previous = nullptr;
  for (const GridVoronoi::Meeting& m : voronoi.meetings()) {
    ASSERT_LT(m.a, m.b);
    EXPECT_TRUE(got.emplace(std::make_pair(m.a, m.b), m.steps).second) << "pair twice";
    if (previous) EXPECT_LE(previous->steps, m.steps) << "not sorted by steps";
    previous = &m;
    // The meeting cells touch, belong to the two regions, and realise the steps.
    EXPECT_EQ(label[m.cell_a], m.a);
    EXPECT_EQ(label[m.cell_b], m.b);
    EXPECT_EQ(depth[m.cell_a] + depth[m.cell_b] + 1, m.steps);
    bool touching = false;
    grid.forEachNeighbour(m.cell_a, [&](std::size_t n) { touching = touching || n == m.cell_b; });
    EXPECT_TRUE(touching);
    // Each path back is a chain of open steps through the region to its source.
    for (const std::uint32_t end : {m.cell_a, m.cell_b}) {
      const auto path = voronoi.pathToSource(end);
      ASSERT_EQ(path.size(), depth[end] + 1u);
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        bool step = false;
        grid.forEachNeighbour(path[i], [&](std::size_t n) { step = step || n == path[i + 1]; });
        EXPECT_TRUE(step);
        EXPECT_EQ(label[path[i + 1]], label[end]);
      }
      EXPECT_EQ(depth[path.back()], 0u);
    }
  }
  EXPECT_EQ(got, fewest);
}

// The meetings a search finds while it runs (as the cycle closing once did): each cell taken
// from the queue looks at its labelled neighbours of other regions; per pair the fewest
// steps, among equals the first seen. GridVoronoi finds them after the search, and must pick
// the same cells.
void checkMeetingsAsSeenDuringTheSearch(
    const OccupancyGrid& grid,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& sources) {
  constexpr std::uint32_t kNone = GridVoronoi::kNone;
  std::vector<std::uint32_t> label(grid.cellCount(), kNone), depth(grid.cellCount(), 0);
  std::vector<std::size_t> queue = seedSearch(grid, sources, label);
  std::map<std::pair<std::uint32_t, std::uint32_t>, GridVoronoi::Meeting> first;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t cell = queue[head];
    grid.forEachNeighbour(cell, [&](std::size_t n) {
      if (label[n] == kNone) {
        label[n] = label[cell];
        depth[n] = depth[cell] + 1;
        queue.push_back(n);
        return;
      }
      if (label[n] == label[cell]) return;
      const std::uint32_t steps = depth[cell] + depth[n] + 1;
      const bool low = label[cell] < label[n];
      const GridVoronoi::Meeting m{steps, std::min(label[cell], label[n]),
                                   std::max(label[cell], label[n]), std::uint32_t(low ? cell : n),
                                   std::uint32_t(low ? n : cell)};
      auto [it, added] = first.emplace(std::make_pair(m.a, m.b), m);
      if (!added && steps < it->second.steps) it->second = m;
    });
  }
  // Alone, and with workers collecting the meetings of parts of the grid in parallel.
  for (const int threads : {1, 2, 3}) {
    detail::WorkerPool pool(threads);
    const GridVoronoi voronoi(grid, sources, &pool);
    ASSERT_EQ(voronoi.meetings().size(), first.size()) << threads << " threads";
    for (const GridVoronoi::Meeting& m : voronoi.meetings()) {
      const GridVoronoi::Meeting& want = first.at({m.a, m.b});
      EXPECT_EQ(m.steps, want.steps);
      EXPECT_EQ(m.cell_a, want.cell_a) << m.a << "-" << m.b << ", " << threads << " threads";
      EXPECT_EQ(m.cell_b, want.cell_b) << m.a << "-" << m.b << ", " << threads << " threads";
    }
  }
}

TEST(GridVoronoi, PicksTheMeetingsASearchSeesFirst) {
  const Fixture office("office");
  checkMeetingsAsSeenDuringTheSearch(office.grid, spreadSources(office.grid, 2000));
  const Fixture cave("cave");
  checkMeetingsAsSeenDuringTheSearch(cave.grid, spreadSources(cave.grid, 700));
}

TEST(GridVoronoi, MatchesAPlainSearchInAnOffice) {
  const Fixture f("office");
  checkAgainstReference(f.grid, spreadSources(f.grid, 2000));
}

TEST(GridVoronoi, MatchesAPlainSearchInACave) {
  const Fixture f("cave");
  checkAgainstReference(f.grid, spreadSources(f.grid, 700));
}

// Cells left out in runs (of more than four, which the meeting scan skips at once) and
// alone; some sources fall in them.
TEST(GridVoronoi, MatchesAPlainSearchWithinAPassableMask) {
  const Fixture f("office");
  std::vector<std::uint64_t> passable = f.grid.freeBits();
  for (std::size_t c = 0; c < f.grid.cellCount(); ++c)
    if ((c / 9) % 4 == 0 || c % 13 == 0) passable[c >> 6] &= ~(std::uint64_t(1) << (c & 63));
  checkAgainstReference(f.grid, spreadSources(f.grid, 2000), &passable);
}

TEST(GridVoronoi, NoSourcesNoRegions) {
  const Fixture f("cave");
  const GridVoronoi voronoi(f.grid, {});
  EXPECT_TRUE(voronoi.meetings().empty());
  for (std::uint32_t cell = 0; cell < f.grid.cellCount(); cell += 97)
    EXPECT_EQ(voronoi.label(cell), GridVoronoi::kNone);
}

}  // namespace
}  // namespace skelgraph
