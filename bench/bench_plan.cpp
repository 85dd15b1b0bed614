// Planning queries on the generated 60 m maze (project issue 3): the graph planner with and
// without shortcutting, and the grid A* baseline on the same map for reference.
//
// Each iteration plans one random start/goal pair (fixed seed, cycling through the pairs);
// besides Google Benchmark's mean time per iteration, the counters report the median and
// 90th percentile of the planner's own time_us (attachment and shortcutting included).
//
//   build-bench/bench/skelgraph_bench_plan --benchmark_counters_tabular=true

#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/planner.hpp"
#include "skelgraph/scenes.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace {

using skelgraph::Vec3;

// Counts the map queries a planner makes (the k-d tree dominates a query's time).
class CountingMap final : public skelgraph::DistanceMap {
 public:
  explicit CountingMap(const skelgraph::DistanceMap& map) : map_(&map) {}
  skelgraph::NearestObstacle nearest(const Vec3& p) const override {
    ++count;
    return map_->nearest(p);
  }
  double distance(const Vec3& p) const override {
    ++count;
    return map_->distance(p);
  }
  mutable std::size_t count = 0;

 private:
  const skelgraph::DistanceMap* map_;
};

struct MazeFixture {
  skelgraph::Scene scene;
  std::unique_ptr<skelgraph::KdTreeMap> map;
  skelgraph::SkeletonGraph graph;
  double margin = 0;
  std::vector<std::pair<Vec3, Vec3>> pairs;

  MazeFixture() : scene(skelgraph::generateScene("maze")) {
    map = std::make_unique<skelgraph::KdTreeMap>(scene.cloud);
    skelgraph::PipelineOptions options;
    options.bounds = scene.bounds;
    graph = skelgraph::buildFromCloud(scene.cloud, skelgraph::preset("maze"), options).graph;
    margin = skelgraph::graphSearchMargin(graph);
    // Uniform free points of the bounds (with segmentClear's 1 mm tolerance over the margin).
    std::mt19937_64 rng(20240603);
    const auto unit = [&] { return double(rng() >> 11) * 0x1.0p-53; };
    const auto free_point = [&] {
      for (;;) {
        const Vec3 p = scene.bounds.min + Vec3(unit(), unit(), unit()).cwiseProduct(
                                              scene.bounds.extent());
        if (map->distance(p) >= margin + 1e-3) return p;
      }
    };
    for (int i = 0; i < 200; ++i) pairs.emplace_back(free_point(), free_point());
  }
};

const MazeFixture& maze() {
  static const MazeFixture fixture;
  return fixture;
}

void reportTimes(benchmark::State& state, std::vector<double>& times, std::size_t found,
                 std::size_t planned) {
  if (times.empty()) return;
  std::sort(times.begin(), times.end());
  state.counters["median_us"] = times[times.size() / 2];
  state.counters["p90_us"] = times[times.size() * 9 / 10];
  state.counters["found"] = double(found) / double(std::max<std::size_t>(1, planned));
}

void graphQueries(benchmark::State& state, bool shortcut) {
  const MazeFixture& f = maze();
  skelgraph::GraphPlannerOptions options;
  options.shortcut = shortcut;
  CountingMap counting(*f.map);
  skelgraph::GraphPlanner planner(f.graph, counting, options);
  counting.count = 0;
  skelgraph::PlanResult result;
  std::vector<double> times;
  std::size_t found = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [start, goal] = f.pairs[i++ % f.pairs.size()];
    planner.plan(start, goal, result);
    benchmark::DoNotOptimize(result.length_m);
    times.push_back(result.time_us);
    found += result.found ? 1 : 0;
  }
  state.counters["map_queries"] = double(counting.count) / double(std::max<std::size_t>(1, i));
  state.counters["vertices"] = double(f.graph.vertices.size());
  state.counters["edges"] = double(f.graph.edges.size());
  reportTimes(state, times, found, i);
}

void BM_MazeGraphQuery(benchmark::State& state) {
  graphQueries(state, true);
}
void BM_MazeGraphQueryNoShortcut(benchmark::State& state) {
  graphQueries(state, false);
}

// Set-up cost of the planner (whatever it precomputes from the map).
void BM_MazeGraphPlannerSetup(benchmark::State& state) {
  const MazeFixture& f = maze();
  for (auto _ : state) {
    skelgraph::GraphPlanner planner(f.graph, *f.map);
    benchmark::DoNotOptimize(planner.margin());
  }
}

void BM_MazeGridQuery(benchmark::State& state) {
  const MazeFixture& f = maze();
  static const skelgraph::GridPlanner grid(*f.map, f.scene.bounds, 0.2, f.margin);
  auto& planner = const_cast<skelgraph::GridPlanner&>(grid);
  std::vector<double> times;
  std::size_t found = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [start, goal] = f.pairs[i++ % f.pairs.size()];
    const skelgraph::PlanResult result = planner.plan(start, goal);
    benchmark::DoNotOptimize(result.length_m);
    times.push_back(result.time_us);
    found += result.found ? 1 : 0;
  }
  reportTimes(state, times, found, i);
}

}  // namespace

BENCHMARK(BM_MazeGraphQuery)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_MazeGraphQueryNoShortcut)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_MazeGraphPlannerSetup)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_MazeGridQuery)->Unit(benchmark::kMillisecond)->Iterations(60);

BENCHMARK_MAIN();
