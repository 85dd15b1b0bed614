#include "cli_common.hpp"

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

namespace {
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
}  // namespace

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

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string formatVec3(const Vec3& p, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << p.x() << "," << p.y() << "," << p.z();
  return s.str();
}

}  // namespace skelgraph::cli
