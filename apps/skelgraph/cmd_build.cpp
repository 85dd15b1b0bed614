#include "build_report.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/pipeline.hpp"

#include <chrono>
#include <memory>

namespace skelgraph::cli {

namespace {

struct BuildArgs {
  std::string map;
  std::string output;
  ParamOptions params;
  std::string bounds;
  std::string start;
  std::string stats_json;
  bool no_timings = false;
  int max_nodes = 0;
  double time_limit = 0;
};

void runBuild(const BuildArgs& args) {
  SkeletonParams params = args.params.resolve();
  if (args.max_nodes > 0) params.max_nodes = args.max_nodes;
  if (args.time_limit > 0) params.time_limit_s = args.time_limit;
  params.validate();

  PipelineOptions options;
  if (!args.bounds.empty()) options.bounds = parseBounds(args.bounds);
  if (!args.start.empty()) options.start = parseVec3(args.start, "--start");
  options.map_name = args.map;
  options.build.on_progress = progressPrinter();

  const auto t0 = std::chrono::steady_clock::now();
  LoadReport load;
  const PointCloud cloud = loadPointCloud(args.map, &load);
  const double load_s = secondsSince(t0);
  detail("loaded " + std::to_string(cloud.size()) + " points from " + args.map + " (" +
         load.format + ", " + std::to_string(load.points_skipped) + " non-finite skipped)");

  BuildResult result = buildFromCloud(cloud, params, options);
  addLoadTiming(result.graph.meta, load_s);
  saveGraph(result.graph, args.output, !args.no_timings);
  if (!args.stats_json.empty()) writeFileAtomically(args.stats_json, statsJson(result.graph));
  printSummary(result.graph, args.output);
}

}  // namespace

void registerBuildCommand(CLI::App& app) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* cmd = app.add_subcommand(
      "build",
      "Build the skeleton graph of a map's free space.\n"
      "Without --bounds the map's bounding box is used; without --start the start is the\n"
      "point of largest clearance on a 0.5 m lattice over the bounds that has a floor below\n"
      "it (when floor_check is on).\n"
      "Example: skelgraph build maze.pcd -o graph.json --preset maze");
  cmd->add_option("MAP", args->map, "map file: .pcd (ascii, binary, binary_compressed) or .ply")
      ->required();
  cmd->add_option("-o,--output", args->output, "graph file to write (.json)")->required();
  args->params.addTo(*cmd);
  cmd->add_option("--bounds", args->bounds, "xmin,ymin,zmin,xmax,ymax,zmax in metres");
  cmd->add_option("--start", args->start, "x,y,z of the first node");
  cmd->add_option("--stats-json", args->stats_json, "also write counts and timings to FILE");
  cmd->add_option("--max-nodes", args->max_nodes, "stop after N nodes (graph marked incomplete)");
  cmd->add_option("--time-limit", args->time_limit, "stop after S seconds (graph marked incomplete)");
  cmd->add_flag("--no-timings", args->no_timings,
                "leave timings out of the graph file (byte-identical files for equal inputs)");
  cmd->callback([args] { runBuild(*args); });
}

}  // namespace skelgraph::cli
