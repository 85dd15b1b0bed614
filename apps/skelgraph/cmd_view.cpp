// skelgraph view: one self-contained HTML file (three.js inlined) showing the map, the
// skeleton graph, a planned path and optionally the node polyhedra, in 3D.

#include "build_report.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "height_slice_option.hpp"
#include "view_inputs.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"

#include <algorithm>
#include <memory>
#include <string>

namespace skelgraph::cli {

namespace {

struct ViewArgs {
  std::string graph;
  std::string map;
  MapOptions map_options;
  std::string path;
  std::string output = "view.html";
  bool polyhedra = false;
  std::size_t max_points = 200000;
  std::string title;
  HeightSliceOption slice;
};

void runView(const ViewArgs& args) {
  const SkeletonGraph graph = loadGraph(args.graph);
  const PreparedMap map = loadMapForBuild(args.map, graphParams(graph), args.map_options);
  const PointCloud& cloud = map.cloud;
  view::ViewInput input;
  input.graph = &graph;
  input.cloud = &cloud;
  input.slice = args.slice.resolve(map, graph);
  input.max_points = args.max_points;
  input.title = args.title.empty() ? "skelgraph view: " + args.graph : args.title;
  if (!args.path.empty()) input.path = view::loadPathWaypoints(args.path);
  view::RebuiltPolyhedra rebuilt;
  if (args.polyhedra) {
    rebuilt = rebuildPolyhedraReported(graph, cloud);
    input.polyhedra = &rebuilt.polyhedra;
  }
  view::writeViewHtml(args.output, input);
  note("wrote " + args.output + " (" + std::to_string(graph.vertices.size()) + " vertices, " +
       std::to_string(std::min(cloud.size(), args.max_points)) + " of " +
       std::to_string(cloud.size()) + " map points" + (input.path.empty() ? "" : ", path") +
       (args.polyhedra ? ", polyhedra" : "") + "); open it in a browser");
}

}  // namespace

void registerViewCommand(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write one self-contained HTML file (three.js inlined, opens from disk, no network)\n"
      "showing the map's points coloured by height, nodes, gates, edges, a planned path and\n"
      "optionally the node polyhedra: orbit, pan, zoom, layer toggles, a height slice.\n"
      "The height slice opens under a detected ceiling (--slice; view.html#slice=all shows\n"
      "everything). view.html#view=top&show=polyhedra&hide=points opens with that view and\n"
      "those layers.\n"
      "Example: skelgraph view graph.json --map maze.pcd --path path.json -o view.html");
  cmd->add_option("GRAPH", args->graph, "graph file (.json)")->required();
  cmd->add_option("--map", args->map, "the map the graph was built from (any format build reads)")
      ->required();
  cmd->add_option("--path", args->path,
                  "output of skelgraph plan: paths[0].waypoints is drawn highlighted");
  cmd->add_flag("--polyhedra", args->polyhedra,
                "also show each node's free-space polyhedron as a wireframe (rebuilds the "
                "skeleton from the map with the graph's recorded parameters)");
  cmd->add_option("--max-points", args->max_points,
                  "map points kept in the page (a fixed random subset)")
      ->check(positiveNumber())
      ->capture_default_str();
  cmd->add_option("--title", args->title, "page title");
  args->slice.addTo(*cmd, "the page's height slice opens on (its sliders change them)");
  cmd->add_option("-o,--output", args->output, "HTML file to write")->capture_default_str();
  args->map_options.addTo(*cmd, "", false);
  cmd->callback([args] { runView(*args); });
}

}  // namespace skelgraph::cli
