// generateScene: the table of scenes, their default sizes and the checks on the options.

#include "skelgraph/scenes.hpp"
#include "scenes/scene_builders.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace skelgraph {

namespace {

using Builder = Scene (*)(const SceneOptions&);

struct SceneEntry {
  const char* name;
  Builder build;
  double default_size;  ///< m
  double min_size;      ///< m, below this the layout does not fit
};

constexpr SceneEntry kScenes[] = {
    {"maze", scenes_detail::buildMaze, 60, 6},
    {"office", scenes_detail::buildOffice, 40, 12},
    {"multistorey", scenes_detail::buildMultistorey, 30, 24},
    {"cave", scenes_detail::buildCave, 40, 30},
    {"forest", scenes_detail::buildForest, 30, 6},
    {"campus", scenes_detail::buildCampus, 240, 60},
};

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string nameList() {
  std::string out;
  for (const SceneEntry& e : kScenes) out += (out.empty() ? "" : ", ") + std::string(e.name);
  return out;
}

}  // namespace

std::vector<std::string> sceneNames() {
  std::vector<std::string> names;
  for (const SceneEntry& e : kScenes) names.emplace_back(e.name);
  return names;
}

Scene generateScene(const std::string& name, const SceneOptions& options) {
  for (const SceneEntry& e : kScenes) {
    if (name != e.name) continue;
    SceneOptions resolved = options;
    if (resolved.size == 0) resolved.size = e.default_size;
    if (!std::isfinite(resolved.size) || resolved.size < e.min_size || resolved.size > 1000)
      throw std::invalid_argument("scene " + name + ": size " + num(options.size) +
                                  " m is outside [" + num(e.min_size) + ", 1000] (0 = default " +
                                  num(e.default_size) + ")");
    // Finer than 1 cm gives billions of points for the default sizes.
    if (!std::isfinite(resolved.point_spacing) || resolved.point_spacing < 0.01 ||
        resolved.point_spacing > 1)
      throw std::invalid_argument("scene " + name + ": point_spacing " +
                                  num(options.point_spacing) + " m is outside [0.01, 1]");
    Scene scene = e.build(resolved);
    scene.name = name;
    return scene;
  }
  throw std::invalid_argument("unknown scene '" + name + "'; valid scenes: " + nameList());
}

}  // namespace skelgraph
