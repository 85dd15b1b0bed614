#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/file_util.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/scan_sequence.hpp"
#include "skelgraph/scenes.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace skelgraph::cli {

namespace {

struct GenArgs {
  std::string scene;
  std::string output;
  std::uint64_t seed = 1;
  double size = 0;
  bool no_floor = false;
  std::size_t scans = 0;
  double sensor_range = 8;
  double step = 0;
};

nlohmann::ordered_json vec3Json(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

// The scans as DIR/scan_NNNN.pcd and DIR/sequence.json (the scene, its bounds and preset,
// each scan's file, sensor position and size): what `skelgraph replay DIR` reads.
void writeScans(const Scene& scene, const GenArgs& args) {
  ScanOptions options;
  options.scans = args.scans;
  options.sensor_range = args.sensor_range;
  options.step = args.step;
  options.seed = args.seed;
  const std::vector<Scan> scans = simulateScans(scene, options);
  std::filesystem::create_directories(args.output);
  nlohmann::ordered_json sequence;
  sequence["scene"] = scene.name;
  sequence["preset"] = scene.preset;
  sequence["bounds"] = {{"min", vec3Json(scene.bounds.min)}, {"max", vec3Json(scene.bounds.max)}};
  sequence["sensor_range_m"] = args.sensor_range;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  std::size_t total = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "scan_%04zu.pcd", k);
    savePcd(scans[k].cloud, (std::filesystem::path(args.output) / name).string());
    list.push_back(
        {{"file", name}, {"sensor", vec3Json(scans[k].sensor)}, {"points", scans[k].cloud.size()}});
    total += scans[k].cloud.size();
  }
  sequence["scans"] = std::move(list);
  writeFileAtomically((std::filesystem::path(args.output) / "sequence.json").string(),
                      sequence.dump(2) + "\n");
  note("wrote " + std::to_string(scans.size()) + " scans of " + scene.name + " to " + args.output +
       " (" + std::to_string(total) + " points in all)\n  suggested: skelgraph replay " +
       args.output + " -o replay --compare");
}

void runGen(const GenArgs& args) {
  SceneOptions options;
  options.seed = args.seed;
  options.size = args.size;
  options.with_floor = !args.no_floor;
  const Scene scene = generateScene(args.scene, options);
  if (args.scans > 0) {
    writeScans(scene, args);
    return;
  }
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
                                     "Example: skelgraph gen maze -o maze.pcd --seed 3 --size 60\n"
                                     "         skelgraph gen maze -o scans --scans 30");
  cmd->add_option("SCENE", args->scene, "scene: " + names)->required();
  cmd->add_option("-o,--output", args->output,
                  "map file to write (.pcd or .ply); with --scans, the folder of the scans")
      ->required();
  cmd->add_option("--seed", args->seed, "random seed (same seed, same scene)");
  cmd->add_option("--size", args->size, "horizontal size in metres (0: the scene's default)");
  cmd->add_flag("--no-floor", args->no_floor, "do not sample the ground as points");
  cmd->add_option("--scans", args->scans,
                  "write this many scans of a range sensor driven through the scene instead "
                  "(scan_NNNN.pcd and sequence.json in the -o folder, for `skelgraph replay`)");
  cmd->add_option("--sensor-range", args->sensor_range, "m, range of the scans' sensor")
      ->check(positiveNumber());
  cmd->add_option("--step", args->step,
                  "m, how far the sensor moves between scans (0: a fifth of the range)")
      ->check(nonNegativeNumber());
  cmd->callback([args] { runGen(*args); });
}

}  // namespace skelgraph::cli
