// skelgraph plan: paths on a skeleton graph (or on the grid baseline) for one query or a file
// of them, written as JSON.

#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/planner.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace skelgraph::cli {

namespace {

struct PlanArgs {
  std::string graph;
  std::string map;
  MapOptions map_options;
  std::string from;
  std::string to;
  std::string output;
  std::string queries;
  bool no_shortcut = false;
  double clearance_weight = 0;
  double grid = 0;
  double margin = -1;  // negative: the graph's search_margin
  bool quiet = false;
};

struct Query {
  Vec3 start;
  Vec3 goal;
};

// One "sx sy sz gx gy gz" per line; '#' starts a comment. Errors name file and line.
std::vector<Query> readQueryFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("--queries " + path + ": cannot open the file");
  std::vector<Query> queries;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::string text = line.substr(0, line.find('#'));
    std::vector<double> values;
    const char* p = text.data();
    const char* end = text.data() + text.size();
    bool malformed = false;
    while (p < end) {
      if (*p == ' ' || *p == '\t' || *p == '\r') {
        ++p;
        continue;
      }
      double v = 0;
      const auto [next, error] = std::from_chars(p, end, v);
      const bool separated = next == end || *next == ' ' || *next == '\t' || *next == '\r';
      if (error != std::errc() || !separated || !std::isfinite(v)) {
        malformed = true;
        break;
      }
      values.push_back(v);
      p = next;
    }
    if (values.empty() && !malformed) continue;  // blank or comment only
    if (malformed || values.size() != 6) {
      throw std::runtime_error("--queries " + path + ":" + std::to_string(number) +
                               ": expected six numbers 'sx sy sz gx gy gz', got '" + line + "'");
    }
    queries.push_back(Query{{values[0], values[1], values[2]}, {values[3], values[4], values[5]}});
  }
  return queries;
}

nlohmann::ordered_json pointJson(const Vec3& p) {
  return nlohmann::ordered_json::array({p.x(), p.y(), p.z()});
}

nlohmann::ordered_json pathJson(const Query& query, const PlanResult& result) {
  nlohmann::ordered_json path;
  path["start"] = pointJson(query.start);
  path["goal"] = pointJson(query.goal);
  path["found"] = result.found;
  if (result.found) {
    nlohmann::ordered_json waypoints = nlohmann::ordered_json::array();
    for (const Vec3& w : result.waypoints) waypoints.push_back(pointJson(w));
    path["waypoints"] = std::move(waypoints);
    path["length_m"] = result.length_m;
    path["raw_length_m"] = result.raw_length_m;
  } else {
    path["reason"] = toString(result.reason);
    path["message"] = result.message;
  }
  path["time_us"] = result.time_us;
  return path;
}

std::string summaryLine(std::size_t index, std::size_t count, const PlanResult& result) {
  char buffer[160];
  if (result.found) {
    std::snprintf(buffer, sizeof buffer, "%.2f m (raw %.2f m), %zu waypoints, %.0f us",
                  result.length_m, result.raw_length_m, result.waypoints.size(), result.time_us);
  } else {
    std::snprintf(buffer, sizeof buffer, "no path (%s)", toString(result.reason));
  }
  std::string line =
      "plan " + std::to_string(index + 1) + "/" + std::to_string(count) + ": " + buffer;
  if (!result.found) line += ": " + result.message;
  return line;
}

std::vector<Query> collectQueries(const PlanArgs& args) {
  std::vector<Query> queries;
  if (args.from.empty() != args.to.empty()) {
    throw std::invalid_argument("plan: give both --from and --to, or neither (with --queries)");
  }
  if (!args.from.empty()) {
    queries.push_back(Query{parseVec3(args.from, "--from"), parseVec3(args.to, "--to")});
  }
  if (!args.queries.empty()) {
    const std::vector<Query> more = readQueryFile(args.queries);
    queries.insert(queries.end(), more.begin(), more.end());
  }
  if (queries.empty() && args.queries.empty()) {
    throw std::invalid_argument("plan: give --from and --to, or --queries FILE");
  }
  return queries;
}

void runPlan(const PlanArgs& args) {
  const std::vector<Query> queries = collectQueries(args);
  const SkeletonGraph graph = loadGraph(args.graph);
  const SkeletonParams params = graphParams(graph);
  const PreparedMap loaded = loadMapForBuild(args.map, params, args.map_options);
  const Aabb map_bounds = graph.meta.bounds.isValid() ? graph.meta.bounds : loaded.suggested_bounds;
  const DistanceBackend backend = makeBackend(loaded, map_bounds, params, args.map_options);
  const DistanceMap& map = *backend.map;
  const double margin = args.margin >= 0 ? args.margin : graphSearchMargin(graph);

  nlohmann::ordered_json out;
  std::vector<PlanResult> results;
  results.reserve(queries.size());
  if (args.grid > 0) {
    const Aabb bounds = map_bounds;
    GridPlannerOptions grid_options;
    grid_options.memory_limit_bytes = args.map_options.memoryLimitBytes();
    GridPlanner planner(map, bounds, args.grid, margin, grid_options);
    for (const Query& q : queries) results.push_back(planner.plan(q.start, q.goal));
    out["planner"] = "grid";
    out["resolution_m"] = args.grid;
  } else {
    GraphPlannerOptions options;
    options.margin = margin;
    options.clearance_weight = args.clearance_weight;
    options.shortcut = !args.no_shortcut;
    options.memory_limit_bytes = args.map_options.memoryLimitBytes();
    GraphPlanner planner(graph, map, options);
    for (const Query& q : queries) results.push_back(planner.plan(q.start, q.goal));
    out["planner"] = "graph";
  }
  out["margin_m"] = margin;

  nlohmann::ordered_json paths = nlohmann::ordered_json::array();
  const bool quiet = args.quiet || verbosity() == Verbosity::Quiet;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    paths.push_back(pathJson(queries[i], results[i]));
    if (!quiet) std::cerr << summaryLine(i, queries.size(), results[i]) << "\n";
  }
  out["paths"] = std::move(paths);
  const std::string text = out.dump(2) + "\n";
  if (args.output.empty()) {
    std::cout << text;
  } else {
    writeFileAtomically(args.output, text);
  }
}

}  // namespace

void registerPlanCommand(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan paths on a skeleton graph: start and goal join the graph by a collision-free\n"
      "segment, A* finds the shortest graph path, string pulling straightens it.\n"
      "A query with no path is reported (\"found\": false, \"reason\") and does not fail.\n"
      "Example: skelgraph plan graph.json --map maze.pcd --from 1,1,1 --to 20,15,1");
  cmd->add_option("GRAPH", args->graph, "graph file (.json)")->required();
  cmd->add_option("--map", args->map, "the map the graph was built from (any format build reads)")
      ->required();
  cmd->add_option("--from", args->from, "start x,y,z")->type_name("X,Y,Z");
  cmd->add_option("--to", args->to, "goal x,y,z")->type_name("X,Y,Z");
  cmd->add_option("--queries", args->queries,
                  "file of queries, one 'sx sy sz gx gy gz' per line ('#' comments)");
  cmd->add_option("-o,--output", args->output, "write the paths here (JSON) instead of stdout");
  cmd->add_flag("--no-shortcut", args->no_shortcut, "keep the graph path, no string pulling");
  cmd->add_option("--clearance-weight", args->clearance_weight,
                  "W >= 0: edges cost length * (1 + W / clearance), favouring wide passages")
      ->check(nonNegativeNumber());
  cmd->add_option("--grid", args->grid,
                  "plan with A* on a 26-connected occupancy grid of this resolution (m) instead")
      ->check(positiveNumber())
      ->type_name("RES");
  cmd->add_option("--margin", args->margin,
                  "required clearance in m (default: the graph's search_margin)")
      ->check(nonNegativeNumber());
  cmd->add_flag("--quiet", args->quiet, "no per-query summary on stderr");
  args->map_options.addTo(*cmd, "kdtree", false);
  cmd->callback([args] { runPlan(*args); });
}

}  // namespace skelgraph::cli
