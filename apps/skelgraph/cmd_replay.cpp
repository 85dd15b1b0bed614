// skelgraph replay: a folder of scans applied one by one to the online skeleton, the graph
// written after every K steps, and a report of each step (with --compare, against a batch
// build of the same accumulated map, both evaluated).

#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/eval_report_json.hpp"
#include "skelgraph/evaluate.hpp"
#include "skelgraph/file_util.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/online_skeleton.hpp"
#include "skelgraph/pipeline.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace skelgraph::cli {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct ReplayArgs {
  std::string scans_dir;
  std::string output;
  ParamOptions params;
  std::string bounds;
  std::size_t every = 1;
  bool compare = false;
  bool inside = false;
  std::size_t queries = 200;
  std::uint64_t seed = 1;
  std::string engine = "local";
  double tile_size = 0;
  double tile_overlap = 0;
  CLI::Option* tile_overlap_option = nullptr;
  double voxel_size = 0.05;
  int threads = 1;
  bool no_timings = false;
  bool no_check = false;
  bool save_maps = false;
  bool observed = false;
};

// One scan to apply: its file, and whether sequence.json says it holds no points (a sensor
// that saw nothing; the loaders refuse an empty file).
struct ScanFile {
  fs::path path;
  bool empty = false;
  std::optional<Vec3> sensor;  ///< where sequence.json gives it
};

bool isOctomap(const ScanFile& file) {
  const std::string ext = lowercaseExtension(file.path.string());
  return ext == ".bt" || ext == ".ot";
}

// The scans of the folder: those sequence.json lists, in its order, where there is one; else
// its point-cloud files in name order.
std::vector<ScanFile> scanFiles(const std::string& dir, const std::optional<Json>& sequence) {
  std::vector<ScanFile> files;
  if (sequence && sequence->contains("scans")) {
    try {
      for (const Json& scan : sequence->at("scans")) {
        ScanFile& file = files.emplace_back();
        file.path = fs::path(dir) / scan.at("file").get<std::string>();
        file.empty = scan.value("points", std::size_t(1)) == 0;
        if (scan.contains("sensor")) {
          const Json& v = scan.at("sensor");
          file.sensor = Vec3(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
        }
      }
    } catch (const Json::exception&) {
      throw std::invalid_argument((fs::path(dir) / "sequence.json").string() +
                                  ": \"scans\" must be a list of {\"file\": name, \"sensor\": "
                                  "[x,y,z] (optional), ...}");
    }
  } else {
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      const std::string ext = lowercaseExtension(entry.path().string());
      if (ext == ".pcd" || ext == ".ply" || ext == ".xyz" || ext == ".bt" || ext == ".ot")
        files.push_back({entry.path(), false, std::nullopt});
    }
    std::sort(files.begin(), files.end(),
              [](const ScanFile& a, const ScanFile& b) { return a.path < b.path; });
  }
  if (files.empty())
    throw std::invalid_argument(dir + ": no .pcd, .ply, .xyz (scans) or .bt, .ot (OctoMaps) in it");
  return files;
}

// sequence.json, where `skelgraph gen --scans` wrote one: the scene's bounds and preset.
std::optional<Json> readSequence(const std::string& dir) {
  const fs::path path = fs::path(dir) / "sequence.json";
  if (!fs::exists(path)) return std::nullopt;
  std::ifstream in(path);
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {
    throw std::invalid_argument(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

Aabb boundsOf(const Json& sequence, const std::string& where) {
  try {
    const auto corner = [&](const char* key) {
      const Json& v = sequence.at("bounds").at(key);
      return Vec3(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
    };
    return Aabb{corner("min"), corner("max")};
  } catch (const Json::exception&) {
    throw std::invalid_argument(where +
                                ": \"bounds\" must be {\"min\": [x,y,z], \"max\": [x,y,z]}");
  }
}

// A short decimal (seconds, metres) for the progress lines.
std::string seconds(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(v < 10 ? 3 : 1) << v;
  return s.str();
}

// NaN (no samples, no queries) as null.
Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

double validFraction(const EvalReport& r) {
  const double items = double(r.nodes + r.gates + r.edges);
  if (items == 0) return 1;
  return 1 - double(r.invalid_vertices + r.invalid_edges) / items;
}

void runReplay(const ReplayArgs& args) {
  if (!fs::is_directory(args.scans_dir)) {
    throw std::invalid_argument(args.scans_dir + ": not a folder of scans");
  }
  const std::optional<Json> sequence = readSequence(args.scans_dir);
  const std::vector<ScanFile> files = scanFiles(args.scans_dir, sequence);
  for (const ScanFile& file : files) {
    if (isOctomap(file) && !args.observed)
      throw std::invalid_argument(
          file.path.filename().string() +
          " is an OctoMap: replay it with --observed (its unknown space shrinks as the map "
          "grows, which a map of points cannot follow)");
    if (args.observed && !isOctomap(file) && !file.sensor)
      throw std::invalid_argument(
          "--observed needs each scan's sensor position (sequence.json's \"sensor\", as "
          "skelgraph gen --scans writes it), or OctoMaps (.bt, .ot); " +
          file.path.filename().string() + " has none");
  }
  ParamOptions param_options = args.params;
  if (param_options.preset.empty() && sequence && sequence->contains("preset"))
    param_options.preset = sequence->at("preset").get<std::string>();
  const SkeletonParams params = param_options.resolve();

  const auto loadScan = [&](std::size_t k) {
    return files[k].empty ? PointCloud{} : loadMap(files[k].path.string());
  };
  // Read up front only when the bounds are their box; else each as its step comes.
  std::vector<PointCloud> preloaded;
  Aabb bounds;
  std::string bounds_from;
  if (!args.bounds.empty()) {
    bounds = parseBounds(args.bounds);
    bounds_from = "--bounds";
  } else if (sequence && sequence->contains("bounds")) {
    bounds = boundsOf(*sequence, (fs::path(args.scans_dir) / "sequence.json").string());
    bounds_from = "sequence.json";
  } else {
    // A robot would know its area; a replay without one takes the box of all its scans.
    bool any = false;
    for (std::size_t k = 0; k < files.size(); ++k) {
      preloaded.push_back(loadScan(k));
      if (preloaded.back().empty()) continue;
      const Aabb box = boundingBox(preloaded.back());
      bounds = any ? Aabb{bounds.min.cwiseMin(box.min), bounds.max.cwiseMax(box.max)} : box;
      any = true;
    }
    if (!any) throw std::invalid_argument(args.scans_dir + ": the scans hold no points");
    bounds_from = "the box of all scans";
  }

  OnlineOptions options;
  options.engine = parseOnlineEngine(args.engine);
  options.tile_size = args.tile_size;
  if (args.tile_overlap_option->count() > 0) options.tile_overlap = args.tile_overlap;
  options.voxel_size = args.voxel_size;
  options.setThreads(args.threads);
  options.observed_space = args.observed;
  OnlineSkeleton online(params, bounds, options);
  fs::create_directories(args.output);
  note("replaying " + std::to_string(files.size()) + " scans of " + args.scans_dir + " in bounds " +
       formatVec3(bounds.min) + " .. " + formatVec3(bounds.max) + " (" + bounds_from + "), " +
       (options.engine == OnlineEngine::Local
            ? std::string("local engine")
            : "tile engine, tiles of " + seconds(online.tileSize()) + " m") +
       (args.observed ? ", the graph kept to the space the scans' rays saw free" : ""));

  Json report;
  report["scans_dir"] = args.scans_dir;
  report["engine"] = args.engine;
  report["observed_space"] = args.observed;
  report["bounds"] = {{"min", {bounds.min.x(), bounds.min.y(), bounds.min.z()}},
                      {"max", {bounds.max.x(), bounds.max.y(), bounds.max.z()}}};
  report["tile_size_m"] = online.tileSize();
  report["tile_overlap_m"] = online.tileOverlap();
  report["steps"] = Json::array();
  const std::string report_path = (fs::path(args.output) / "report.json").string();

  EvalOptions eval_options;
  eval_options.inside = args.inside;
  eval_options.seed = args.seed;
  for (std::size_t k = 0; k < files.size(); ++k) {
    OnlineUpdate update;
    if (isOctomap(files[k])) {
      // The map as observed so far: what it adds to the last step's is new, the rest is
      // seen already.
      const OctomapObservation seen = loadOctomapObservation(files[k].path.string());
      update = online.addObserved(seen.occupied, seen.free);
    } else {
      PointCloud scan = preloaded.empty() ? loadScan(k) : std::move(preloaded[k]);
      update = args.observed ? online.addScan(scan, *files[k].sensor) : online.addPoints(scan);
    }
    const SkeletonGraph& graph = online.graph();
    Json step;
    step["step"] = k + 1;
    step["file"] = files[k].path.filename().string();
    step["points"] = update.points_total;
    step["points_added"] = update.points_added;
    step["update_s"] = args.no_timings ? Json(nullptr) : Json(update.total_s);
    if (!args.no_timings) {
      step["index_s"] = update.index_s;
      step["tiles_s"] = update.tiles_s;
      step["stitch_s"] = update.stitch_s;
    }
    step["tiles_rebuilt"] = update.tiles_rebuilt;
    step["tiles"] = update.tiles;
    step["vertices"] = graph.vertices.size();
    step["edges"] = graph.edges.size();
    const bool last = k + 1 == files.size();
    std::string line = "step " + std::to_string(k + 1) + "/" + std::to_string(files.size()) +
                       ": +" + std::to_string(update.points_added) + " points (" +
                       std::to_string(update.points_total) + "), " +
                       (update.tiles > 0 ? std::to_string(update.tiles_rebuilt) + "/" +
                                               std::to_string(update.tiles) + " tiles, "
                                         : std::string()) +
                       std::to_string(graph.vertices.size()) + " vertices";
    if (!args.no_timings) line += ", " + seconds(update.total_s) + " s";
    if (!graph.vertices.empty() && !args.no_check) {
      const KdTreeMap map(online.cloud());
      EvalOptions eval = eval_options;
      eval.map_extent = boundingBox(online.cloud());
      if (args.observed) eval.seen_free = [&online](const Vec3& p) { return online.seenFree(p); };
      if (args.compare) {
        eval.queries = args.queries;
      } else {
        eval.queries = 0;
        eval.coverage_samples = 0;
      }
      const EvalReport online_eval = evaluate(graph, map, eval);
      step["valid_fraction"] = validFraction(online_eval);
      if (args.observed) step["outside_seen"] = online.outsideSeenSpace(graph);
      if (args.compare) {
        PipelineOptions batch_options;
        batch_options.bounds = bounds;
        batch_options.build.threads = args.threads;
        if (args.observed) {
          // The same space, grown from where the online skeleton started (the robot's first
          // place): elsewhere the seen space can be a sliver a doorway let the rays into.
          batch_options.build.seen_free = eval.seen_free;
          batch_options.start = graph.meta.start;
        }
        const auto t0 = std::chrono::steady_clock::now();
        std::optional<BuildResult> batch;
        try {
          batch = buildFromCloud(online.cloud(), params, batch_options);
        } catch (const std::invalid_argument& e) {
          step["batch_error"] = e.what();  // no free start in the map so far
        }
        const double batch_s = secondsSince(t0);
        if (batch) {
          const EvalReport batch_eval = evaluate(batch->graph, map, eval);
          if (!args.no_timings) step["batch_s"] = batch_s;
          step["batch_vertices"] = batch->graph.vertices.size();
          step["batch_edges"] = batch->graph.edges.size();
          step["coverage"] = number(online_eval.coverage);
          step["batch_coverage"] = number(batch_eval.coverage);
          step["success_rate"] = number(online_eval.success_rate);
          step["batch_success_rate"] = number(batch_eval.success_rate);
          step["median_length_ratio"] = number(online_eval.median_length_ratio);
          step["batch_median_length_ratio"] = number(batch_eval.median_length_ratio);
          step["batch_valid_fraction"] = validFraction(batch_eval);
          if (!args.no_timings) line += " (batch " + seconds(batch_s) + " s)";
        }
      }
    }
    report["steps"].push_back(std::move(step));
    if (last || (k + 1) % args.every == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "graph_%04zu.json", k + 1);
      saveGraph(graph, (fs::path(args.output) / name).string(), !args.no_timings);
      if (args.save_maps) {
        std::snprintf(name, sizeof name, "map_%04zu.pcd", k + 1);
        savePcd(online.cloud(), (fs::path(args.output) / name).string());
      }
    }
    writeFileAtomically(report_path, report.dump(2) + "\n");
    note(line);
  }
  // The accumulated map, for a batch build of it (or another replay's comparison).
  savePcd(online.cloud(), (fs::path(args.output) / "map.pcd").string());
  note("wrote " + args.output + ": the graphs, report.json and map.pcd (the map as accumulated)");
}

}  // namespace

void registerReplayCommand(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Apply a folder of scans (one cloud per step in the map frame, name order) to the online "
      "skeleton; write the graph every K steps, OUT/report.json and OUT/map.pcd (the accumulated "
      "map).\n"
      "Example: skelgraph gen maze -o scans --scans 30 && skelgraph replay scans -o replay "
      "--compare");
  cmd->add_option("SCANS_DIR", args->scans_dir,
                  "folder of .pcd/.ply/.xyz scans (with --observed also .bt/.ot OctoMap snapshots)")
      ->required();
  cmd->add_option("-o,--output", args->output, "folder for the graphs and report.json")->required();
  args->params.addTo(*cmd);
  cmd->add_option("--bounds", args->bounds,
                  "xmin,ymin,zmin,xmax,ymax,zmax (default: sequence.json's, else the box of "
                  "all scans)");
  cmd->add_option("--every", args->every, "write the graph every K steps (and after the last)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--compare", args->compare,
                "also build the accumulated map in one batch at every step and evaluate both");
  cmd->add_flag("--no-check", args->no_check,
                "do not evaluate each step's graph (no valid_fraction in the report): the time "
                "and memory of the updates alone (--inside and --seed then do nothing)")
      ->excludes("--compare");
  cmd->add_flag("--inside", args->inside,
                "evaluate only inside the scanned structure (as eval --inside)");
  cmd->add_option("--queries", args->queries, "planning queries of each --compare evaluation");
  cmd->add_option("--seed", args->seed, "seed of the evaluations' samples");
  cmd->add_option("--engine", args->engine,
                  "how an update changes the graph: local (the default: where the new points "
                  "change it, a fraction of a batch build) or tiles (rebuilds the tiles they "
                  "reach: the graph of one update with all points)")
      ->check(CLI::IsMember({"local", "tiles"}));
  cmd->add_option("--tile-size", args->tile_size,
                  "m, with --engine tiles, side of the tiles an update rebuilds (0: twice the sum "
                  "of the ray length and the overlap, at least 8 m)")
      ->check(nonNegativeNumber());
  args->tile_overlap_option =
      cmd->add_option("--tile-overlap", args->tile_overlap,
                      "m, with --engine tiles, how far a tile's build reaches into its neighbours "
                      "(default: 1.5 max_ray_length)")
          ->check(nonNegativeNumber());
  cmd->add_option("--voxel-size", args->voxel_size,
                  "m, points within one cell of this grid of a point already in the map add "
                  "nothing (0: keep every point)")
      ->check(nonNegativeNumber());
  cmd->add_option("--threads", args->threads,
                  "the skeleton's threads; with --engine tiles, tiles rebuilt at once (the graphs "
                  "are the same for every count)")
      ->check(CLI::Range(1, kMaxBuildThreads));
  cmd->add_flag("--observed", args->observed,
                "keep the graph to the space the scans' rays saw free (each scan's sensor "
                "position from sequence.json; an OctoMap snapshot's free leaves), not the space "
                "the points enclose; with --compare the batch build keeps to the same space "
                "(local engine only)");
  cmd->add_flag("--save-maps", args->save_maps,
                "with each graph, the map as accumulated then (map_NNNN.pcd), to view or "
                "render the graph on it");
  cmd->add_flag("--no-timings", args->no_timings,
                "leave the timings out of the graphs and the report (byte-stable output)");
  cmd->callback([args] { runReplay(*args); });
}

}  // namespace skelgraph::cli
