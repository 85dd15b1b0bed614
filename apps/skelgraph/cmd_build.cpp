#include "build_report.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/pipeline.hpp"

#include <cctype>
#include <chrono>
#include <filesystem>
#include <memory>
#include <stdexcept>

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
  std::size_t memory_limit_mb = 0;
  // Set when given, so that a given value is always applied and range-checked (0 or -3 used
  // to be ignored silently).
  CLI::Option* max_nodes_option = nullptr;
  CLI::Option* time_limit_option = nullptr;
};

namespace fs = std::filesystem;

// The same file, also through links or different spellings ("./m.pcd", "dir/../m.pcd").
bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec_a, ec_b;
  if (fs::equivalent(a, b, ec_a)) return true;
  const fs::path pa = fs::weakly_canonical(a, ec_a), pb = fs::weakly_canonical(b, ec_b);
  return !ec_a && !ec_b && pa == pb;
}

// Refuses outputs that would overwrite the map or each other, before any work is done.
void checkOutputs(const BuildArgs& args) {
  std::string ext = fs::path(args.output).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".pcd" || ext == ".ply") {
    throw std::invalid_argument("-o " + args.output +
                                ": the graph is written as JSON; give a .json file name");
  }
  if (sameFile(args.output, args.map)) {
    throw std::invalid_argument("-o " + args.output + " is the map file; it would be overwritten");
  }
  if (!args.stats_json.empty() &&
      (sameFile(args.stats_json, args.map) || sameFile(args.stats_json, args.output))) {
    throw std::invalid_argument("--stats-json " + args.stats_json +
                                " is the map or the graph file; give another file name");
  }
}

void runBuild(const BuildArgs& args) {
  checkOutputs(args);
  SkeletonParams params = args.params.resolve();
  if (args.max_nodes_option->count() > 0) params.max_nodes = args.max_nodes;
  if (args.time_limit_option->count() > 0) params.time_limit_s = args.time_limit;
  params.validate();

  PipelineOptions options;
  if (!args.bounds.empty()) options.bounds = parseBounds(args.bounds);
  if (!args.start.empty()) options.start = parseVec3(args.start, "--start");
  options.map_name = args.map;
  options.build.on_progress = progressPrinter();
  options.build.memory_limit_bytes = memoryLimitBytes(args.memory_limit_mb);

  const auto t0 = std::chrono::steady_clock::now();
  LoadReport load;
  const PointCloud cloud = loadPointCloud(args.map, &load);
  const double load_s = secondsSince(t0);
  detail("loaded " + std::to_string(cloud.size()) + " points from " + args.map + " (" +
         load.format + ", " + std::to_string(load.points_skipped) + " non-finite skipped)");

  // The library would refuse this too, but without naming the file.
  if (!options.bounds && !boundingBox(cloud).isValid()) {
    const Aabb box = boundingBox(cloud);
    throw std::invalid_argument(args.map + ": the points span no volume (bounding box " +
                                formatVec3(box.min) + " to " + formatVec3(box.max) +
                                "); give --bounds with some extent on every axis");
  }
  BuildResult result = buildFromCloud(cloud, params, options);
  addLoadTiming(result.graph.meta, load_s);
  // On an error exit no output file may be left: the stats first, and removed again if the
  // graph cannot be written (each write is atomic on its own).
  if (!args.stats_json.empty()) writeFileAtomically(args.stats_json, statsJson(result.graph));
  try {
    saveGraph(result.graph, args.output, !args.no_timings);
  } catch (...) {
    if (!args.stats_json.empty()) {
      std::error_code ignored;
      std::filesystem::remove(args.stats_json, ignored);
    }
    throw;
  }
  printSummary(result.graph, args.output);
  note("next: skelgraph view " + args.output + " --map " + args.map +
       " -o view.html, or skelgraph eval " + args.output + " --map " + args.map);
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
  args->max_nodes_option = cmd->add_option("--max-nodes", args->max_nodes,
                                           "stop after N nodes (graph marked incomplete)");
  args->time_limit_option = cmd->add_option("--time-limit", args->time_limit,
                                            "stop after S seconds (graph marked incomplete)");
  addMemoryLimitOption(*cmd, args->memory_limit_mb);
  cmd->add_flag("--no-timings", args->no_timings,
                "leave timings out of the graph file (byte-identical files for equal inputs)");
  cmd->callback([args] { runBuild(*args); });
}

}  // namespace skelgraph::cli
