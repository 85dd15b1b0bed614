#include "cli_common.hpp"

#include "skelgraph/memory_limit.hpp"
#include "skelgraph/meta_params.hpp"
#include "skelgraph/params_file.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace skelgraph::cli {

Verbosity& verbosity() {
  static Verbosity level = Verbosity::Normal;
  return level;
}

void note(const std::string& message) {
  if (verbosity() != Verbosity::Quiet) std::cerr << message << "\n";
}

void detail(const std::string& message) {
  if (verbosity() == Verbosity::Verbose) std::cerr << message << "\n";
}

std::vector<double> parseNumbers(const std::string& text, std::size_t count,
                                 const std::string& what) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size() && item.find_first_not_of(" \t", used) != std::string::npos) {
        throw std::invalid_argument(item);
      }
    } catch (const std::exception&) {
      throw std::invalid_argument(what + ": '" + item + "' is not a number");
    }
    if (!std::isfinite(values.back()))
      throw std::invalid_argument(what + ": values must be finite");
  }
  // getline drops one trailing empty item: "1,2,3," would pass as three numbers.
  if (!text.empty() && text.back() == ',') {
    throw std::invalid_argument(what + ": '' is not a number (trailing comma in '" + text + "')");
  }
  if (values.size() != count) {
    throw std::invalid_argument(what + ": expected " + std::to_string(count) +
                                " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

Vec3 parseVec3(const std::string& text, const std::string& what) {
  const auto v = parseNumbers(text, 3, what);
  return {v[0], v[1], v[2]};
}

Aabb parseBounds(const std::string& text) {
  const auto v = parseNumbers(text, 6, "--bounds");
  Aabb box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
  if (!box.isValid()) {
    throw std::invalid_argument("--bounds: min must be below max on every axis, got '" + text +
                                "' (order: xmin,ymin,zmin,xmax,ymax,zmax)");
  }
  return box;
}

SkeletonParams ParamOptions::resolve() const {
  SkeletonParams params = preset.empty() ? SkeletonParams{} : skelgraph::preset(preset);
  if (!config.empty()) loadParamsFile(params, config);
  for (const auto& kv : overrides) applyOverride(params, kv);
  params.validate();
  return params;
}

void ParamOptions::addTo(CLI::App& cmd) {
  std::string names;
  for (const auto& n : presetNames()) names += (names.empty() ? "" : ", ") + n;
  cmd.add_option("--preset", preset, "parameter preset: " + names + " (default: maze values)");
  cmd.add_option("--config", config, "YAML or JSON file of parameters (applied after --preset)");
  cmd.add_option("--set", overrides, "override one parameter, key=value (repeatable)")
      ->type_name("KEY=VALUE");
}

void MapOptions::addTo(CLI::App& cmd, const std::string& default_backend, bool outliers) {
  if (!default_backend.empty()) {
    backend = default_backend;
    cmd.add_option("--backend", backend,
                   "distance backend: auto (the faster for the map), kdtree or grid (default " +
                       default_backend + ")")
        ->check(CLI::IsMember({"auto", "kdtree", "grid"}));
  }
  cmd.add_option("--unknown", unknown, "OctoMap unknown space: occupied (default) or free")
      ->check(CLI::IsMember({"occupied", "free"}));
  cmd.add_option("--memory-limit", memory_limit_mb,
                 "cap on the memory of grids and indices in MB (default " +
                     std::to_string(kDefaultMemoryLimitBytes >> 20) + ")")
      ->check(positiveNumber())
      ->type_name("MB");
  if (outliers)
    cmd.add_flag("--remove-outliers", remove_outliers,
                 "drop isolated points first (statistical outlier removal: mean distance to the 8 "
                 "nearest over both 2 sigma above the mean and 4 medians)");
}

std::size_t MapOptions::memoryLimitBytes() const {
  return megabytesToBytes(memory_limit_mb);
}

MapSetupOptions MapOptions::setup() const {
  MapSetupOptions setup;
  setup.unknown = parseUnknownSpace(unknown);
  setup.remove_outliers = remove_outliers;
  setup.memory_limit_bytes = memoryLimitBytes();
  return setup;
}

BackendKind MapOptions::backendKind() const {
  return parseBackend(backend);
}

std::string loadLine(const PreparedMap& map) {
  std::string line = "loaded " + std::to_string(map.cloud.size()) + " points from " + map.name +
                     " (" + map.report.format;
  if (map.report.points_skipped > 0)
    line += ", " + std::to_string(map.report.points_skipped) + " non-finite skipped";
  if (map.report.triangles > 0)
    line += ", " + std::to_string(map.report.triangles) + " triangles sampled";
  if (map.outliers_removed > 0)
    line += ", " + std::to_string(map.outliers_removed) + " outliers removed";
  return line + ")";
}

PreparedMap loadMapForBuild(const std::string& path, const SkeletonParams& params,
                            const MapOptions& options) {
  PreparedMap map = prepareMap(path, params, options.setup());
  detail(loadLine(map));
  return map;
}

SkeletonParams graphParams(const SkeletonGraph& graph) {
  MetaParams read = paramsFromMeta(graph.meta.params);
  for (const std::string& line : read.ignored) detail("graph parameters: " + line);
  return read.params;
}

std::string backendLine(const DistanceBackend& backend) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << "backend: " << backend.name << " (" << backend.reason
    << "; " << MemoryLimitError::megabytes(backend.memory_bytes) << ", " << backend.index_s
    << " s)";
  return s.str();
}

DistanceBackend makeBackend(const PreparedMap& map, const Aabb& bounds,
                            const SkeletonParams& params, const MapOptions& options) {
  DistanceBackend backend = makeDistanceBackend(map.cloud, bounds, params, options.backendKind(),
                                                options.memoryLimitBytes());
  detail(backendLine(backend));
  return backend;
}

std::string errorMessage(const std::exception& error) {
  std::string message = error.what();
  if (dynamic_cast<const MemoryLimitError*>(&error) != nullptr) message += " (--memory-limit MB)";
  return message;
}

namespace {
CLI::Validator numberCheck(const std::string& name, bool (*ok)(double), const std::string& rule) {
  return CLI::Validator(
      [ok, rule](std::string& text) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a number";
        return ok(value) ? std::string() : "must be " + rule + ", got " + text;
      },
      name);
}
}  // namespace

CLI::Validator positiveNumber() {
  return numberCheck(
      "POSITIVE", [](double v) { return v > 0 && std::isfinite(v); }, "> 0");
}

CLI::Validator nonNegativeNumber() {
  return numberCheck(
      "NONNEGATIVE", [](double v) { return v >= 0 && std::isfinite(v); }, ">= 0");
}

std::string parseErrorMessage(const CLI::App& app, const CLI::ParseError& error) {
  std::string message = error.what();
  // The innermost command that was named (its options are the ones meant).
  const CLI::App* command = &app;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : command->get_subcommands()) {
      command = sub;
      deeper = true;
      break;
    }
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&error) != nullptr) {
    std::vector<std::string> names;
    for (const CLI::Option* option : command->get_options()) {
      for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    }
    for (const std::string& extra : command->remaining()) {
      if (extra.rfind("--", 0) != 0) continue;
      const std::string word = extra.substr(0, extra.find('='));
      const std::string nearest = nearestName(word, names);
      if (!nearest.empty()) {
        message += " (did you mean " + nearest + "?)";
        break;
      }
    }
  }
  const std::string path = command == &app ? "skelgraph" : "skelgraph " + command->get_name();
  return message + "; see " + path + " --help";
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string formatVec3(const Vec3& p, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << p.x() << "," << p.y() << "," << p.z();
  return s.str();
}

}  // namespace skelgraph::cli
