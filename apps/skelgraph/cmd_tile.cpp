// skelgraph tile: a map cut into tiles once, for tiled builds that hold only the tiles at work.

#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/tile_store.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

namespace skelgraph::cli {

namespace {

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

struct TileArgs {
  std::string map;
  std::string output;
  ParamOptions params;
  MapOptions map_options;
  std::string bounds;
  double tile_size = 0;
  double tile_overlap = 0;
  CLI::Option* tile_overlap_option = nullptr;
};

void runTile(const TileArgs& args) {
  const SkeletonParams params = args.params.resolve();
  MapBuildOptions options;
  options.setup = args.map_options.setup();
  if (!args.bounds.empty()) options.bounds = parseBounds(args.bounds);
  options.tiles.tile_size = args.tile_size;
  if (args.tile_overlap_option->count() > 0) options.tiles.tile_overlap = args.tile_overlap;
  const auto t0 = std::chrono::steady_clock::now();
  TiledBuildJob job =
      prepareTiledBuild(loadMapForBuild(args.map, params, args.map_options), params, options);
  for (const std::string& line : job.notes) note(line);
  const TileStore store = writeTileStore(job, args.output);
  std::size_t largest = 0, written = 0;
  for (std::size_t n : store.tile_points) {
    largest = std::max(largest, n);
    written += n;
  }
  note("wrote " + std::to_string(store.size()) + (store.size() == 1 ? " tile of " : " tiles of ") +
       fixed(args.tile_size, 1) + " m (" + std::to_string(written) + " points, the largest tile " +
       std::to_string(largest) + ") and " + kTileIndexName + " to " + args.output + " in " +
       fixed(secondsSince(t0), 2) + " s");
  note("next: skelgraph build " + args.output + " -o graph.json [--threads N]");
}

}  // namespace

void registerTileCommand(CLI::App& app) {
  auto args = std::make_shared<TileArgs>();
  CLI::App* cmd = app.add_subcommand(
      "tile",
      "Cut a map into tiles once, for tiled builds of maps too large to hold whole.\n"
      "Writes one PCD per tile (the points its build and its seams need) and tiles.json (the\n"
      "parameters, bounds and grid); `skelgraph build FOLDER` then builds the graph that\n"
      "`skelgraph build MAP --tile-size T` would, holding only the tiles at work.\n"
      "Example: skelgraph tile campus.pcd -o campus_tiles --tile-size 100 --preset outdoor");
  cmd->add_option("MAP", args->map,
                  "map file: .pcd, .ply, .obj, .stl, .xyz/.txt, .bt/.ot (OctoMap)")
      ->required();
  cmd->add_option("-o,--output", args->output, "folder to write the tiles into")->required();
  args->params.addTo(*cmd);
  args->map_options.addTo(*cmd, "", true);
  cmd->add_option("--bounds", args->bounds, "xmin,ymin,zmin,xmax,ymax,zmax in metres");
  cmd->add_option("--tile-size", args->tile_size, "metres, side of the tiles in x and y")
      ->required()
      ->check(CLI::PositiveNumber);
  args->tile_overlap_option =
      cmd->add_option("--tile-overlap", args->tile_overlap,
                      "metres each tile's build reaches into its neighbours "
                      "(default: max_ray_length)")
          ->check(CLI::NonNegativeNumber);
  cmd->callback([args] { runTile(*args); });
}

}  // namespace skelgraph::cli
