// Planning queries on the generated 60 m maze: the graph planner with and
// without shortcutting, the same without its precomputed structures (clearance field and
// distance table), its set-up, and the grid A* baseline on the same map for reference.
//
// Each iteration plans one random start/goal pair (fixed seed; free points of the bounds,
// with segmentClear's 1 mm tolerance over the margin), a new pair each time. Besides Google
// Benchmark's mean time per iteration, the counters give the median and 90th percentile of
// the planner's own PlanResult::time_us (attachment and shortcutting included), which is
// what `skelgraph eval` reports.
//
//   cmake -S . -B build-bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKELGRAPH_BUILD_BENCH=ON
//   cmake --build build-bench --target skelgraph_bench_plan
//   build-bench/bench/skelgraph_bench_plan --benchmark_counters_tabular=true

#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/planner.hpp"
#include "skelgraph/scenes.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace {

using skelgraph::Vec3;

constexpr int kGraphQueries = 2000;
constexpr int kGridQueries = 60;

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
    std::mt19937_64 rng(20240603);
    const auto unit = [&] { return double(rng() >> 11) * 0x1.0p-53; };
    const auto free_point = [&] {
      for (;;) {
        const Vec3 p =
            scene.bounds.min + Vec3(unit(), unit(), unit()).cwiseProduct(scene.bounds.extent());
        if (map->distance(p) >= margin + 1e-3) return p;
      }
    };
    for (int i = 0; i < kGraphQueries; ++i) pairs.emplace_back(free_point(), free_point());
  }
};

const MazeFixture& maze() {
  static const MazeFixture fixture;
  return fixture;
}

void reportTimes(benchmark::State& state, std::vector<double>& times, std::size_t found) {
  if (times.empty()) return;
  const double planned = double(times.size());
  std::sort(times.begin(), times.end());
  state.counters["median_us"] = times[times.size() / 2];
  state.counters["p90_us"] = times[times.size() * 9 / 10];
  state.counters["found"] = double(found) / planned;
}

void graphQueries(benchmark::State& state, const skelgraph::GraphPlannerOptions& options) {
  const MazeFixture& f = maze();
  skelgraph::GraphPlanner planner(f.graph, *f.map, options);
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
  state.counters["vertices"] = double(f.graph.vertices.size());
  state.counters["edges"] = double(f.graph.edges.size());
  reportTimes(state, times, found);
}

// The planner's defaults: clearance field (filled at construction), distance table.
void BM_MazeGraphQuery(benchmark::State& state) {
  graphQueries(state, {});
}

void BM_MazeGraphQueryNoShortcut(benchmark::State& state) {
  skelgraph::GraphPlannerOptions options;
  options.shortcut = false;
  graphQueries(state, options);
}

// Without the precomputed structures: every collision check walks the k-d tree and A* has
// only the Euclidean heuristic, as before they existed (the vertex-pair memo remains).
void BM_MazeGraphQueryNoFieldNoTable(benchmark::State& state) {
  skelgraph::GraphPlannerOptions options;
  options.clearance_field_resolution = -1;
  options.distance_table_max_vertices = 0;
  graphQueries(state, options);
}

// The field filled as queries reach it: nothing up front, the first queries pay.
void BM_MazeGraphQueryLazyField(benchmark::State& state) {
  skelgraph::GraphPlannerOptions options;
  options.precompute_clearance_field = false;
  graphQueries(state, options);
}

// Set-up of the planner with the defaults (field fill, distance table, indices).
void BM_MazeGraphPlannerSetup(benchmark::State& state) {
  const MazeFixture& f = maze();
  for (auto _ : state) {
    skelgraph::GraphPlanner planner(f.graph, *f.map);
    benchmark::DoNotOptimize(planner.margin());
  }
}

void BM_MazeGridQuery(benchmark::State& state) {
  const MazeFixture& f = maze();
  skelgraph::GridPlanner planner(*f.map, f.scene.bounds, 0.2, f.margin);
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
  reportTimes(state, times, found);
}

}  // namespace

BENCHMARK(BM_MazeGraphQuery)->Unit(benchmark::kMicrosecond)->Iterations(kGraphQueries);
BENCHMARK(BM_MazeGraphQueryNoShortcut)->Unit(benchmark::kMicrosecond)->Iterations(kGraphQueries);
BENCHMARK(BM_MazeGraphQueryNoFieldNoTable)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kGraphQueries);
BENCHMARK(BM_MazeGraphQueryLazyField)->Unit(benchmark::kMicrosecond)->Iterations(kGraphQueries);
BENCHMARK(BM_MazeGraphPlannerSetup)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_MazeGridQuery)->Unit(benchmark::kMillisecond)->Iterations(kGridQueries);

BENCHMARK_MAIN();
