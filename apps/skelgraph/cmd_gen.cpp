#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/file_util.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/scenes.hpp"

#include <memory>

namespace skelgraph::cli {

namespace {

struct GenArgs {
  std::string scene;
  std::string output;
  std::uint64_t seed = 1;
  double size = 0;
  bool no_floor = false;
};

void runGen(const GenArgs& args) {
  SceneOptions options;
  options.seed = args.seed;
  options.size = args.size;
  options.with_floor = !args.no_floor;
  const Scene scene = generateScene(args.scene, options);
  const std::string ext = lowercaseExtension(args.output);
  if (ext == ".ply") {
    savePly(scene.cloud, args.output);
  } else if (ext == ".pcd") {
    savePcd(scene.cloud, args.output);
  } else {
    throw std::invalid_argument("-o " + args.output + ": use a .pcd or .ply file name");
  }
  const Aabb& b = scene.bounds;
  note("wrote " + args.output + ": " + scene.name + ", " + std::to_string(scene.cloud.size()) +
       " points\n  suggested: skelgraph build " + args.output + " -o graph.json --preset " +
       scene.preset + " --bounds " + formatVec3(b.min) + "," + formatVec3(b.max));
}

}  // namespace

void registerGenCommand(CLI::App& app) {
  auto args = std::make_shared<GenArgs>();
  std::string names;
  for (const auto& n : sceneNames()) names += (names.empty() ? "" : ", ") + n;
  CLI::App* cmd = app.add_subcommand("gen",
                                     "Generate a procedural test scene as a point cloud.\n"
                                     "Example: skelgraph gen maze -o maze.pcd --seed 3 --size 60");
  cmd->add_option("SCENE", args->scene, "scene: " + names)->required();
  cmd->add_option("-o,--output", args->output, "map file to write (.pcd or .ply)")->required();
  cmd->add_option("--seed", args->seed, "random seed (same seed, same scene)");
  cmd->add_option("--size", args->size, "horizontal size in metres (0: the scene's default)");
  cmd->add_flag("--no-floor", args->no_floor, "do not sample the ground as points");
  cmd->callback([args] { runGen(*args); });
}

}  // namespace skelgraph::cli
