// Queries: the graph planner against the grid A* baseline on random pairs.

#include "plan/evaluate_internal.hpp"
#include "plan/grid_plan.hpp"
#include "skelgraph/planner.hpp"
#include "tiles/tile_grid.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <optional>

namespace skelgraph::plan {
namespace {

// Landmarks for the grid baseline: each costs one Dijkstra over the free component and 4
// bytes per grid cell.
constexpr std::size_t kGridLandmarks = 4;
static_assert(kEvalBytesPerCell >=
                  OccupancyGrid::kOwnBytesPerCell + 1 + 4 + 4 * kGridLandmarks + 2 * 8,
              "the evaluation's memory estimate must cover the landmark table");

// The tile size the queries are split by: the option, else the graph's own (0: none).
double seamTileSize(const SkeletonGraph& graph, const EvalOptions& options) {
  if (options.seam_tile_size) return std::max(0.0, *options.seam_tile_size);
  for (const auto& [name, value] : graph.meta.stats)
    if (name == "tile_size_m" && value > 0) return value;
  return 0;
}

// Whether a path through `waypoints` (straight between them) leaves the tile it starts in.
bool crossesSeam(const detail::TileGrid& tiles, const std::vector<Vec3>& waypoints) {
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    if (tiles.owner(waypoints[i]) != tiles.owner(waypoints[0])) return true;
  return false;
}

}  // namespace

void evaluateQueries(const EvalContext& context, const FreeComponent& free_space,
                     EvalReport& report) {
  const EvalOptions& options = *context.options;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  report.success_rate = report.median_length_ratio = report.max_length_ratio = nan;
  report.median_query_time_us = report.median_grid_query_time_us = nan;
  report.seam_success_rate = report.within_tile_success_rate = nan;
  report.seam_median_length_ratio = nan;
  report.seam_tile_size = seamTileSize(*context.graph, options);
  std::optional<detail::TileGrid> tiles;
  if (report.seam_tile_size > 0) tiles.emplace(context.graph->meta.bounds, report.seam_tile_size);

  GraphPlannerOptions planner_options;
  planner_options.margin = context.margin;
  planner_options.clearance_weight = options.clearance_weight;
  planner_options.memory_limit_bytes = options.memory_limit_bytes;
  GraphPlanner planner(*context.graph, *context.map, planner_options);
  GridAStar grid_search(free_space.grid);
  // Inside mode: the baseline's paths stay in the enclosed space too (through a gap in a
  // tunnel's wall and around the outside is not a way a robot in the tunnel has).
  if (options.inside) grid_search.restrictTo(&free_space.member);
  // All queries run in the free component: landmarks there make the baseline's A* visit a
  // fraction of the cells, for the same (exact) shortest paths.
  if (options.queries > 0 && !free_space.cells.empty()) {
    grid_search.addLandmarks(free_space.cells.front(), kGridLandmarks);
  }
  // Its own stream, so that the pairs do not change with the number of coverage samples.
  FreePointSampler sampler(free_space, context, options.seed ^ 0x9e3779b97f4a7c15ull);

  // The pairs, and the grid baseline on each; then the graph planner on the pairs the grid
  // solved, one after the other, so that neither planner's queries run in caches the
  // other's just filled with its own data.
  struct Pair {
    Vec3 start;
    Vec3 goal;
    double grid_length;
    bool crosses_seam;
  };
  std::vector<Pair> pairs;
  std::vector<double> grid_times;
  for (std::size_t q = 0; q < options.queries; ++q) {
    const auto start = sampler.next();
    auto goal = sampler.next();
    // Pairs in one cell say nothing about either planner; draw the goal again.
    for (int retry = 0; start && goal && retry < 100 &&
                        free_space.grid.cellOf(*start) == free_space.grid.cellOf(*goal);
         ++retry) {
      goal = sampler.next();
    }
    if (!start || !goal) break;

    PlanResult grid_result;
    const auto t0 = std::chrono::steady_clock::now();
    planOnGrid(free_space.grid, grid_search, *context.map, *start, *goal, grid_result);
    const auto t1 = std::chrono::steady_clock::now();
    // Both ends are in one free component, so the grid finds a path; skip the pair if not.
    if (!grid_result.found || !(grid_result.length_m > 0)) continue;
    grid_times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    pairs.push_back(Pair{*start, *goal, grid_result.length_m,
                         tiles && crossesSeam(*tiles, grid_result.waypoints)});
  }

  std::vector<double> ratios;
  std::vector<double> seam_ratios;
  std::size_t within_queries = 0, within_found = 0;
  std::vector<double> times;
  std::array<std::size_t, 16> failures{};
  PlanResult graph_result;
  for (const Pair& pair : pairs) {
    ++report.queries;
    planner.plan(pair.start, pair.goal, graph_result);
    times.push_back(graph_result.time_us);
    if (pair.crosses_seam) {
      ++report.seam_queries;
    } else {
      ++within_queries;
    }
    if (graph_result.found) {
      ++report.queries_found;
      ratios.push_back(graph_result.length_m / pair.grid_length);
      if (pair.crosses_seam) {
        ++report.seam_queries_found;
        seam_ratios.push_back(ratios.back());
      } else {
        ++within_found;
      }
      report.worst_queries.push_back(
          {pair.start, pair.goal, graph_result.length_m, pair.grid_length, ratios.back()});
    } else {
      ++failures[std::size_t(graph_result.reason)];
      if (report.failed_queries.size() < options.max_offenders)
        report.failed_queries.push_back({pair.start, pair.goal, toString(graph_result.reason)});
    }
  }
  for (std::size_t s = 0; s < failures.size(); ++s) {
    if (failures[s] > 0) {
      report.failures.emplace_back(toString(static_cast<PlanStatus>(s)), failures[s]);
    }
  }
  if (report.queries > 0) {
    report.success_rate = double(report.queries_found) / double(report.queries);
  }
  if (tiles && report.seam_queries > 0) {
    report.seam_success_rate = double(report.seam_queries_found) / double(report.seam_queries);
    report.seam_median_length_ratio = median(seam_ratios);
  }
  if (tiles && within_queries > 0)
    report.within_tile_success_rate = double(within_found) / double(within_queries);
  // Worst first; ties keep the query order (stable), so the list is deterministic.
  std::stable_sort(report.worst_queries.begin(), report.worst_queries.end(),
                   [](const auto& a, const auto& b) { return a.ratio > b.ratio; });
  if (report.worst_queries.size() > options.max_offenders) {
    report.worst_queries.resize(options.max_offenders);
  }
  if (!ratios.empty()) report.max_length_ratio = *std::max_element(ratios.begin(), ratios.end());
  report.median_length_ratio = median(ratios);
  report.median_query_time_us = median(times);
  report.median_grid_query_time_us = median(grid_times);
}

}  // namespace skelgraph::plan
