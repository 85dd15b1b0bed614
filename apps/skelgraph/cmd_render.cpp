// skelgraph render: a static orthographic PNG of the map, the graph and a path, drawn by our
// own small rasterizer (no browser, no GPU).

#include "cli_common.hpp"
#include "commands.hpp"
#include "height_slice_option.hpp"
#include "view_inputs.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"

#include <memory>
#include <optional>
#include <string>

namespace skelgraph::cli {

namespace {

struct RenderArgs {
  std::string graph;
  std::string map;
  MapOptions map_options;
  std::string path;
  std::string output = "view.png";
  std::string view = "top";
  int width = 1600;
  HeightSliceOption slice;
};

void runRender(const RenderArgs& args) {
  render::RenderOptions options;
  options.view = render::parseView(args.view);
  options.width = args.width;
  const SkeletonGraph graph = loadGraph(args.graph);
  const PreparedMap map = loadMapForBuild(args.map, graphParams(graph), args.map_options);
  const std::optional<view::HeightSlice> slice = args.slice.resolve(map, graph);
  const PointCloud cloud = slice ? view::pointsInSlice(map.cloud, *slice) : map.cloud;
  render::RenderScene scene;
  scene.graph = &graph;
  scene.cloud = &cloud;
  if (!args.path.empty()) scene.path = view::loadPathWaypoints(args.path);
  const auto size = view::writeRenderPng(args.output, scene, options);
  note("wrote " + args.output + " (" + std::to_string(size[0]) + " x " + std::to_string(size[1]) +
       " px, " + args.view + " view)");
}

}  // namespace

void registerRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw a static orthographic PNG without a browser: map points as dots coloured by\n"
      "height, edges, nodes (squares) and gates (circles), the path, a scale bar, a legend.\n"
      "Map points over a detected ceiling are left out unless --slice all is given.\n"
      "Example: skelgraph render graph.json --map maze.pcd --path path.json -o view.png");
  cmd->add_option("GRAPH", args->graph, "graph file (.json)")->required();
  cmd->add_option("--map", args->map, "the map the graph was built from (any format build reads)")
      ->required();
  cmd->add_option("--path", args->path,
                  "output of skelgraph plan: paths[0].waypoints is drawn highlighted");
  cmd->add_option("--view", args->view, "top (looking down) or side (looking along +y)")
      ->check(CLI::IsMember({"top", "side"}))
      ->capture_default_str();
  cmd->add_option("--width", args->width, "image width in px (200 to 16384)")
      ->check(CLI::Range(200, 16384))
      ->capture_default_str();
  args->slice.addTo(*cmd, "of the map points drawn (the graph is drawn whole)");
  cmd->add_option("-o,--output", args->output, "PNG file to write")->capture_default_str();
  args->map_options.addTo(*cmd, "", false);
  cmd->callback([args] { runRender(*args); });
}

}  // namespace skelgraph::cli
