#include "build_report.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "view_inputs.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/scenes.hpp"

#include <filesystem>
#include <memory>

namespace skelgraph::cli {

namespace {

struct DemoArgs {
  std::string out = "demo_out";
  std::uint64_t seed = 1;
};

void runDemo(const DemoArgs& args) {
  std::filesystem::create_directories(args.out);
  SceneOptions options;
  options.seed = args.seed;
  const Scene scene = generateScene("maze", options);
  const std::string map_path = args.out + "/maze.pcd";
  savePcd(scene.cloud, map_path);
  note("generated a 60 m maze (" + std::to_string(scene.cloud.size()) + " points) -> " + map_path);

  // Built from the file just written, as `skelgraph build` builds it, in the scene's bounds.
  MapBuildOptions build;
  build.bounds = scene.bounds;
  build.build.on_progress = progressPrinter();
  build.build.keep_polyhedra = true;  // for view.html
  const MapBuildResult result = buildFromFile(map_path, preset(scene.preset), build);
  const std::string graph_path = args.out + "/graph.json";
  saveGraph(result.graph, graph_path);
  printSummary(result.graph, graph_path);

  // Pictures: a 3D page (polyhedra off until toggled) and a top-view PNG, with a path
  // across the maze.
  const std::vector<Vec3> path = view::demoPath(result.graph, scene.cloud);
  view::ViewInput page;
  page.graph = &result.graph;
  page.cloud = &scene.cloud;
  page.path = path;
  page.polyhedra = &result.polyhedra;
  page.show_polyhedra = false;
  page.title = "skelgraph demo: 60 m maze";
  const std::string html_path = args.out + "/view.html";
  view::writeViewHtml(html_path, page);
  render::RenderScene picture;
  picture.graph = &result.graph;
  picture.cloud = &scene.cloud;
  picture.path = path;
  const std::string png_path = args.out + "/view.png";
  view::writeRenderPng(png_path, picture, render::RenderOptions{});
  note("wrote " + html_path + " (open it in a browser) and " + png_path);
  note("next: skelgraph plan " + graph_path + " --map " + map_path + " --from x,y,z --to x,y,z");
}

}  // namespace

void registerDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd =
      app.add_subcommand("demo",
                         "Generate the built-in 60 m maze, build its skeleton, write the files.\n"
                         "Example: skelgraph demo --out demo_out");
  cmd->add_option("--out", args->out, "output directory (created if missing)");
  cmd->add_option("--seed", args->seed, "maze seed");
  cmd->callback([args] { runDemo(*args); });
}

}  // namespace skelgraph::cli
