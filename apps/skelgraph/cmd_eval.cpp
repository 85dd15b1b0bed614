// skelgraph eval: the quality report of a graph against its map, as text or JSON.

#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/eval_report_json.hpp"
#include "skelgraph/evaluate.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

namespace skelgraph::cli {

namespace {

struct EvalArgs {
  std::string graph;
  std::string map;
  MapOptions map_options;
  double margin = -1;  // negative: the graph's search_margin
  std::size_t queries = 100;
  std::uint64_t seed = 1;
  std::size_t samples = 2000;
  double grid = 0;
  double clearance_weight = 0;
  bool json = false;
  bool inside = false;
  double seam_tile_size = 0;
  CLI::Option* seam_tile_size_option = nullptr;
};

std::string format(const char* pattern, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* pattern, ...) {
  char buffer[512];
  va_list list;
  va_start(list, pattern);
  std::vsnprintf(buffer, sizeof buffer, pattern, list);
  va_end(list);
  return buffer;
}

std::string percent(double fraction) {
  return std::isfinite(fraction) ? format("%.1f%%", 100 * fraction) : "n/a";
}

std::string fixed(double v, int digits) {
  return std::isfinite(v) ? format("%.*f", digits, v) : "n/a";
}

std::string reportText(const EvalReport& r, double max_segment) {
  std::string s;
  s += format(
      "graph: %zu vertices (%zu nodes, %zu gates), %zu edges, %zu components "
      "(largest %zu vertices)\n",
      r.nodes + r.gates, r.nodes, r.gates, r.edges, r.components, r.largest_component);
  s += format(
      "margin %.3f m; grid %.3f m, %zu x %zu x %zu cells, %zu free, %zu in the graph's "
      "free component\n",
      r.margin, r.grid_resolution, r.grid_dims[0], r.grid_dims[1], r.grid_dims[2],
      r.grid_free_cells, r.component_cells);
  s += format(
      "inside: %zu free cells enclosed (%.0f%% of 26 directions meet an obstacle)%s; "
      "%zu vertices outside (%s)\n",
      r.grid_inside_cells, 100 * r.inside_fraction, r.inside ? ", the only ones sampled" : "",
      r.vertices_outside, percent(r.outside_vertex_fraction).c_str());
  s += "validity: " + percent(r.valid_vertex_fraction) + " of vertices (" +
       std::to_string(r.invalid_vertices) + " below the margin), " +
       percent(r.valid_edge_fraction) + " of edges (" + std::to_string(r.invalid_edges) +
       " below)\n";
  for (const Offender& o : r.worst_vertices) {
    s += format("  vertex %u at (%.2f, %.2f, %.2f): clearance %.3f m\n", o.id, o.position.x(),
                o.position.y(), o.position.z(), o.clearance);
  }
  for (const Offender& o : r.worst_edges) {
    s += format("  edge %u {%u, %u}: clearance %.3f m at (%.2f, %.2f, %.2f)\n", o.id, o.source,
                o.target, o.clearance, o.position.x(), o.position.y(), o.position.z());
  }
  s += "coverage: " + percent(r.coverage) + " of " + std::to_string(r.coverage_samples) +
       " free points see a vertex within " + fixed(max_segment, 1) + " m\n";
  s += "queries: " + std::to_string(r.queries_found) + "/" + std::to_string(r.queries) +
       " found (" + percent(r.success_rate) + "); length graph/grid median " +
       fixed(r.median_length_ratio, 3) + ", max " + fixed(r.max_length_ratio, 3) + "\n";
  if (r.seam_tile_size > 0) {
    s += "  across seams of " + fixed(r.seam_tile_size, 1) +
         " m tiles: " + std::to_string(r.seam_queries_found) + "/" +
         std::to_string(r.seam_queries) + " found (" + percent(r.seam_success_rate) +
         "), length median " + fixed(r.seam_median_length_ratio, 3) + "; within one tile " +
         percent(r.within_tile_success_rate) + "\n";
  }
  s += "  median time: graph " + fixed(r.median_query_time_us, 1) + " us, grid " +
       fixed(r.median_grid_query_time_us, 1) + " us\n";
  for (std::size_t i = 0; i < r.worst_queries.size() && i < 3; ++i) {
    const auto& w = r.worst_queries[i];
    s += format("  ratio %.3f: %.2f,%.2f,%.2f -> %.2f,%.2f,%.2f (graph %.1f m, grid %.1f m)\n",
                w.ratio, w.start.x(), w.start.y(), w.start.z(), w.goal.x(), w.goal.y(), w.goal.z(),
                w.graph_length_m, w.grid_length_m);
  }
  if (!r.failures.empty()) {
    s += "  failures:";
    for (const auto& [reason, count] : r.failures) s += " " + reason + " " + std::to_string(count);
    s += "\n";
  }
  s += "timings:";
  for (const auto& [phase, seconds] : r.timings_s)
    s += format(" %s %.2f s", phase.c_str(), seconds);
  s += "\n";
  return s;
}

void runEval(const EvalArgs& args) {
  // A malformed graph throws here; main reports it and exits with 2.
  const SkeletonGraph graph = loadGraph(args.graph);
  const SkeletonParams params = graphParams(graph);
  const PreparedMap loaded = loadMapForBuild(args.map, params, args.map_options);
  const Aabb bounds = graph.meta.bounds.isValid() ? graph.meta.bounds : loaded.suggested_bounds;
  const DistanceBackend backend = makeBackend(loaded, bounds, params, args.map_options);
  const DistanceMap& map = *backend.map;
  EvalOptions options;
  if (args.margin >= 0) options.margin = args.margin;
  options.queries = args.queries;
  options.seed = args.seed;
  options.coverage_samples = args.samples;
  options.grid_resolution = args.grid;
  options.clearance_weight = args.clearance_weight;
  options.inside = args.inside;
  if (args.seam_tile_size_option->count() > 0) options.seam_tile_size = args.seam_tile_size;
  options.map_extent = boundingBox(loaded.cloud);
  options.memory_limit_bytes = args.map_options.memoryLimitBytes();
  const EvalReport report = evaluate(graph, map, options);
  if (args.json) {
    std::cout << evalReportToJson(report) << "\n";
  } else {
    std::cout << reportText(report, options.max_segment);
  }
}

}  // namespace

void registerEvalCommand(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Evaluate a graph against its map: validity of vertices and edges, coverage of the\n"
      "free space, and random queries planned on the graph and on a 26-connected grid.\n"
      "Example: skelgraph eval graph.json --map maze.pcd --queries 200 --json");
  cmd->add_option("GRAPH", args->graph, "graph file (.json)")->required();
  cmd->add_option("--map", args->map, "the map the graph was built from (any format build reads)")
      ->required();
  cmd->add_option("--margin", args->margin,
                  "required clearance in m (default: the graph's search_margin)")
      ->check(nonNegativeNumber());
  cmd->add_option("--queries", args->queries, "random start/goal pairs (default 100)");
  cmd->add_option("--seed", args->seed, "random seed (same seed, same samples; default 1)");
  cmd->add_option("--samples", args->samples, "free points tested for coverage (default 2000)");
  cmd->add_option("--grid", args->grid,
                  "grid resolution in m (default: the graph's resolution, else 0.2)")
      ->check(nonNegativeNumber())
      ->type_name("RES");
  cmd->add_option("--clearance-weight", args->clearance_weight,
                  "clearance weight of the graph planner (see plan)")
      ->check(nonNegativeNumber());
  args->seam_tile_size_option =
      cmd->add_option("--seam-tile-size", args->seam_tile_size,
                      "also count the queries whose shortest path crosses a seam of tiles of "
                      "M m (default: a tiled graph's own tile size; 0: not)")
          ->check(nonNegativeNumber());
  cmd->add_flag("--json", args->json, "print the report as JSON");
  cmd->add_flag("--inside", args->inside,
                "draw coverage and query points only from the free space the map encloses "
                "(the inside of an open scan)");
  // kdtree by default: validity is judged on exact distances to the map's points.
  args->map_options.addTo(*cmd, "kdtree", false);
  cmd->callback([args] { runEval(*args); });
}

}  // namespace skelgraph::cli
