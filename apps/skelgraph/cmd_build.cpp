#include "build_report.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "graph_outputs.hpp"

#include "skelgraph/convex_corridor.hpp"
#include "skelgraph/graph_formats.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/polyhedron_mesh.hpp"
#include "skelgraph/tile_store.hpp"

#include <chrono>
#include <memory>
#include <stdexcept>

namespace skelgraph::cli {

namespace {

struct BuildArgs {
  std::string map;
  std::string output;
  ParamOptions params;
  MapOptions map_options;
  std::string bounds;
  std::string start;
  std::string stats_json;
  GraphOutputOptions outputs;
  bool no_timings = false;
  int max_nodes = 0;
  double time_limit = 0;
  int threads = 1;
  double tile_size = 0;
  double tile_overlap = 0;
  CLI::Option* tile_overlap_option = nullptr;
  // Set when given, so that a given value is always applied and range-checked (0 or -3 used
  // to be ignored silently).
  CLI::Option* max_nodes_option = nullptr;
  CLI::Option* time_limit_option = nullptr;
};

// Refuses outputs that would overwrite the map or each other, or whose format is unknown,
// before any work is done.
void checkOutputs(const BuildArgs& args) {
  checkDistinctFiles({{"map", args.map}}, {{"-o", args.output},
                                           {"--stats-json", args.stats_json},
                                           {"--polyhedra", args.outputs.polyhedra},
                                           {"--corridors", args.outputs.corridors}});
  outputGraphFormat(args.output, args.outputs.format);
  if (!args.outputs.polyhedra.empty()) chooseMeshFormat(args.outputs.polyhedra);
  if (args.tile_size > 0 && !args.outputs.polyhedra.empty()) {
    throw std::invalid_argument("--polyhedra: a tiled build (--tile-size) keeps no polyhedra");
  }
}

// Writes the outputs (all or none) and says what was built.
void reportBuild(const BuildArgs& args, const MapBuildResult& result,
                 const std::vector<ConvexCorridor>& corridors) {
  // On an error exit no output file may be left: each write is atomic, and the files
  // already written are removed again if a later one fails.
  const GraphFormat format = outputGraphFormat(args.output, args.outputs.format);
  std::vector<PendingOutput> outputs;
  if (!args.stats_json.empty()) {
    outputs.push_back({args.stats_json, [&](const std::string& path) {
                         writeFileAtomically(path, statsJson(result.graph));
                       }});
  }
  outputs.push_back({args.output, [&](const std::string& path) {
                       saveGraphAs(result.graph, path, format, !args.no_timings);
                     }});
  if (!args.outputs.polyhedra.empty()) {
    outputs.push_back({args.outputs.polyhedra,
                       [&](const std::string& path) { savePolyhedra(result.polyhedra, path); }});
  }
  if (!args.outputs.corridors.empty()) {
    outputs.push_back(
        {args.outputs.corridors, [&](const std::string& path) { saveCorridors(corridors, path); }});
  }
  writeAllOrNone(outputs);
  // After the build: on an error the one stderr line is the error.
  if (result.map.report.format != "tiles") detail(loadLine(result.map));
  const FloorCeiling& layers = result.map.layers;
  const Aabb& bounds = result.graph.meta.bounds;
  detail("bounds " + formatVec3(bounds.min) + " .. " + formatVec3(bounds.max) +
         (layers.floor ? "" : " (no floor layer found)") +
         (layers.ceiling ? "" : " (no ceiling layer found)"));
  for (const std::string& line : result.notes) note(line);
  note(backendLine(result.backend));
  printSummary(result.graph, args.output);
  if (!args.outputs.polyhedra.empty()) {
    note("wrote " + args.outputs.polyhedra + " (" + std::to_string(result.polyhedra.size()) +
         " polyhedra)");
  }
  if (!args.outputs.corridors.empty()) {
    note("wrote " + args.outputs.corridors + " (" + std::to_string(corridors.size()) +
         " corridors)");
  }
  note("next: skelgraph view " + args.output + " --map " + result.map.name +
       " -o view.html, or skelgraph eval " + args.output + " --map " + result.map.name);
}

// A folder of tiles (skelgraph tile) was cut with its parameters, bounds and tiles: options
// that would change them are refused rather than ignored.
void checkStoreOptions(const BuildArgs& args) {
  const auto refuse = [](const std::string& what) {
    throw std::invalid_argument(what +
                                ": a folder of tiles was cut with its parameters, bounds and "
                                "tiles (see its tiles.json); cut the map again to change them");
  };
  if (!args.params.preset.empty()) refuse("--preset");
  if (!args.params.config.empty()) refuse("--config");
  if (!args.params.overrides.empty()) refuse("--set");
  if (args.max_nodes_option->count() > 0) refuse("--max-nodes");
  if (args.time_limit_option->count() > 0) refuse("--time-limit");
  if (!args.bounds.empty()) refuse("--bounds");
  if (!args.start.empty()) refuse("--start");
  if (args.tile_size > 0 || args.tile_overlap_option->count() > 0)
    refuse("--tile-size/--tile-overlap");
  if (args.map_options.remove_outliers) refuse("--remove-outliers");
  if (args.map_options.unknown != "occupied") refuse("--unknown");
  if (!args.outputs.corridors.empty())
    throw std::invalid_argument("--corridors: a build from a folder of tiles holds no whole map");
  if (!args.outputs.polyhedra.empty())
    throw std::invalid_argument("--polyhedra: a tiled build keeps no polyhedra");
}

MapBuildResult buildFromStore(const BuildArgs& args) {
  checkStoreOptions(args);
  const TileStore store = openTileStore(args.map);
  StoreBuildOptions options;
  // Tiles side by side use the threads better than rays cast in parallel within each.
  options.workers = args.threads;
  options.backend = args.map_options.backendKind();
  options.memory_limit_bytes = args.map_options.memoryLimitBytes();
  detail("building " + std::to_string(store.size()) + " tiles from " + args.map + " (" +
         std::to_string(store.map_points) + " points of " + store.map + ")");
  return buildFromTileStore(store, options);
}

void runBuild(const BuildArgs& args) {
  checkOutputs(args);
  if (isTileStore(args.map)) {
    reportBuild(args, buildFromStore(args), {});
    return;
  }
  SkeletonParams params = args.params.resolve();
  if (args.max_nodes_option->count() > 0) params.max_nodes = args.max_nodes;
  if (args.time_limit_option->count() > 0) params.time_limit_s = args.time_limit;
  params.validate();

  MapBuildOptions options;
  options.setup = args.map_options.setup();
  options.backend = args.map_options.backendKind();
  if (!args.bounds.empty()) options.bounds = parseBounds(args.bounds);
  if (!args.start.empty()) options.start = parseVec3(args.start, "--start");
  options.build.on_progress = progressPrinter();
  options.build.threads = args.threads;
  if (args.tile_size > 0) {
    // Tiles side by side use the threads better than rays cast in parallel within each.
    options.tiles.tile_size = args.tile_size;
    if (args.tile_overlap_option->count() > 0) options.tiles.tile_overlap = args.tile_overlap;
    options.tiles.workers = args.threads;
    options.build.threads = 1;
  }
  options.build.keep_polyhedra = !args.outputs.polyhedra.empty();
  const MapBuildResult result = buildFromFile(args.map, params, options);
  std::vector<ConvexCorridor> corridors;
  if (!args.outputs.corridors.empty()) {
    CorridorOptions corridor_options;
    corridor_options.radius_m = args.outputs.corridor_radius;
    const auto t1 = std::chrono::steady_clock::now();
    corridors = convexCorridors(result.map.cloud, result.graph, corridor_options);
    detail("corridors: " + std::to_string(corridors.size()) + " in " +
           std::to_string(secondsSince(t1)) + " s");
  }
  reportBuild(args, result, corridors);
}

}  // namespace

void registerBuildCommand(CLI::App& app) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* cmd = app.add_subcommand(
      "build",
      "Build the skeleton graph of a map's free space.\n"
      "Without --bounds the map's box is used, in z from the floor to the ceiling found in\n"
      "its height histogram (or below a canopy); without --start the start is the point of\n"
      "largest clearance on a lattice over the bounds (0.5 m, or two resolutions) that has a\n"
      "floor below it (when floor_check is on) and lies in the space the map encloses (when\n"
      "inside_fraction is above 0).\n"
      "Example: skelgraph build maze.pcd -o graph.json --preset maze");
  cmd->add_option("MAP", args->map,
                  "map file: .pcd, .ply, .obj, .stl, .xyz/.txt, .bt/.ot (OctoMap), or a "
                  "folder of tiles written by skelgraph tile")
      ->required();
  cmd->add_option("-o,--output", args->output,
                  "graph file to write: .json, .graphml, .ply or .obj (or see --format)")
      ->required();
  args->outputs.addTo(*cmd, false);
  args->params.addTo(*cmd);
  args->map_options.addTo(*cmd, "auto", true);
  cmd->add_option("--bounds", args->bounds, "xmin,ymin,zmin,xmax,ymax,zmax in metres");
  cmd->add_option("--start", args->start, "x,y,z of the first node");
  cmd->add_option("--stats-json", args->stats_json, "also write counts and timings to FILE");
  args->max_nodes_option = cmd->add_option("--max-nodes", args->max_nodes,
                                           "stop after N nodes (graph marked incomplete)");
  args->time_limit_option = cmd->add_option("--time-limit", args->time_limit,
                                            "stop after S seconds (graph marked incomplete)");
  cmd->add_option("--threads", args->threads,
                  "threads for casting rays (the graph is the same for every count)")
      ->check(CLI::Range(1, kMaxBuildThreads));
  cmd->add_option("--tile-size", args->tile_size,
                  "build in tiles of at most M metres in x and y, stitched into one graph "
                  "(--threads: tiles built at once)")
      ->check(CLI::NonNegativeNumber);
  args->tile_overlap_option =
      cmd->add_option("--tile-overlap", args->tile_overlap,
                      "metres each tile's build reaches into its neighbours "
                      "(default: max_ray_length)")
          ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-timings", args->no_timings,
                "leave timings out of the graph file (byte-identical files for equal inputs)");
  cmd->callback([args] { runBuild(*args); });
}

}  // namespace skelgraph::cli
