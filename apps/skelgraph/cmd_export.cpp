// skelgraph export: converts a graph file to another format, and writes the node polyhedra
// (rebuilt from the map) and convex corridors (computed from the map) of an existing graph.

#include "build_report.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "graph_outputs.hpp"
#include "view_inputs.hpp"

#include "skelgraph/convex_corridor.hpp"
#include "skelgraph/graph_formats.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/polyhedron_mesh.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

namespace skelgraph::cli {

namespace {

struct ExportArgs {
  std::string graph;
  std::string output;
  std::string map;
  GraphOutputOptions outputs;
  MapOptions map_options;
  bool no_timings = false;
};

void checkArgs(const ExportArgs& args) {
  const bool needs_map = !args.outputs.polyhedra.empty() || !args.outputs.corridors.empty();
  if (args.output.empty() && !needs_map) {
    throw std::invalid_argument("nothing to write: give -o, --polyhedra or --corridors");
  }
  if (needs_map && args.map.empty()) {
    throw std::invalid_argument(
        "--polyhedra and --corridors need --map (the map the graph was built from)");
  }
  if (!args.output.empty()) outputGraphFormat(args.output, args.outputs.format);
  if (!args.outputs.format.empty() && args.output.empty()) {
    throw std::invalid_argument("--format names the format of -o; give -o too");
  }
  if (!args.outputs.polyhedra.empty()) chooseMeshFormat(args.outputs.polyhedra);
  checkDistinctFiles({{"GRAPH", args.graph}, {"--map", args.map}},
                     {{"-o", args.output},
                      {"--polyhedra", args.outputs.polyhedra},
                      {"--corridors", args.outputs.corridors}});
}

void runExport(const ExportArgs& args) {
  checkArgs(args);
  const SkeletonGraph graph = loadGraph(args.graph);
  PointCloud cloud;
  // Read as build, view and render read it: every map format, meshes sampled at the
  // graph's resolution, OctoMap unknown space as asked.
  if (!args.map.empty())
    cloud = loadMapForBuild(args.map, graphParams(graph), args.map_options).cloud;

  view::RebuiltPolyhedra rebuilt;
  if (!args.outputs.polyhedra.empty()) {
    rebuilt = rebuildPolyhedraReported(graph, cloud);
  }
  std::vector<ConvexCorridor> corridors;
  if (!args.outputs.corridors.empty()) {
    CorridorOptions options;
    options.radius_m = args.outputs.corridor_radius;
    const auto t0 = std::chrono::steady_clock::now();
    corridors = convexCorridors(cloud, graph, options);
    char buf[200];
    std::snprintf(buf, sizeof buf, "corridors: %zu nodes in %.2f s", corridors.size(),
                  secondsSince(t0));
    detail(buf);
  }

  std::vector<PendingOutput> outputs;
  if (!args.output.empty()) {
    const GraphFormat format = outputGraphFormat(args.output, args.outputs.format);
    outputs.push_back({args.output, [&, format](const std::string& path) {
                         saveGraphAs(graph, path, format, !args.no_timings);
                       }});
  }
  if (!args.outputs.polyhedra.empty()) {
    outputs.push_back({args.outputs.polyhedra,
                       [&](const std::string& path) { savePolyhedra(rebuilt.polyhedra, path); }});
  }
  if (!args.outputs.corridors.empty()) {
    outputs.push_back(
        {args.outputs.corridors, [&](const std::string& path) { saveCorridors(corridors, path); }});
  }
  writeAllOrNone(outputs);
  for (const PendingOutput& out : outputs) note("wrote " + out.path);
}

}  // namespace

void registerExportCommand(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Convert a graph file to GraphML, PLY or OBJ, and write its nodes' polyhedra (a mesh)\n"
      "or convex corridors (half-spaces A x <= b, JSON) computed from the map.\n"
      "Example: skelgraph export graph.json -o graph.graphml\n"
      "         skelgraph export graph.json --map maze.pcd --corridors corridors.json");
  cmd->add_option("GRAPH", args->graph, "graph file (.json)")->required();
  cmd->add_option("-o,--output", args->output,
                  "graph file to write: .json, .graphml, .ply or .obj (or see --format)");
  cmd->add_option("--map", args->map,
                  "the map the graph was built from (for --polyhedra and --corridors)");
  args->outputs.addTo(*cmd, true);
  cmd->add_flag("--no-timings", args->no_timings, "leave timings out of a JSON or GraphML output");
  args->map_options.addTo(*cmd, "", false);
  cmd->callback([args] { runExport(*args); });
}

}  // namespace skelgraph::cli
