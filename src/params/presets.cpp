// The paper's parameter sets (docs/algorithm.md "Parameters used for the paper's scenes")
// and two variants of the maze set for other kinds of maps.

#include "skelgraph/params.hpp"

#include <stdexcept>

namespace skelgraph {
namespace {

// The fields the paper lists per scene; everything else keeps its default.
struct PaperValues {
  bool artificial_floor;
  double frontier_creation_threshold;
  double frontier_jump_threshold;
  double frontier_split_threshold;
  int min_loop_creation_threshold;
  double min_flowback_creation_radius_threshold;
  double min_node_radius;
  double search_margin;
  double max_ray_length;
  double max_expansion_ray_length;
  double max_height_diff;
  int sampling_density;
  int max_facets_grouped;
  double resolution;
};

SkeletonParams fromPaper(const PaperValues& v) {
  SkeletonParams p;
  p.artificial_floor = v.artificial_floor;
  p.frontier_creation_threshold = v.frontier_creation_threshold;
  p.frontier_jump_threshold = v.frontier_jump_threshold;
  p.frontier_split_threshold = v.frontier_split_threshold;
  p.min_loop_creation_threshold = v.min_loop_creation_threshold;
  p.min_flowback_creation_radius_threshold = v.min_flowback_creation_radius_threshold;
  p.min_node_radius = v.min_node_radius;
  p.search_margin = v.search_margin;
  p.max_ray_length = v.max_ray_length;
  p.max_expansion_ray_length = v.max_expansion_ray_length;
  p.max_height_diff = v.max_height_diff;
  p.sampling_density = v.sampling_density;
  p.max_facets_grouped = v.max_facets_grouped;
  p.resolution = v.resolution;
  return p;
}

// Same order as PaperValues.
SkeletonParams maze() {
  return fromPaper({true, 1.0, 3.0, 3.0, 1, 0.3, 1.0, 0.25, 4.5, 5.0, 3.0, 100, 10, 0.2});
}
SkeletonParams machineHall() {
  return fromPaper({false, 1.0, 3.0, 3.0, 1, 0.75, 1.0, 0.2, 3.0, 5.0, 1.25, 100, 10, 0.2});
}
SkeletonParams indoorCorridor() {
  return fromPaper({false, 0.3, 3.0, 2.0, 1, 0.5, 0.5, 0.2, 2.0, 2.0, 1.5, 50, 10, 0.1});
}
SkeletonParams multiFloorHall() {
  return fromPaper({false, 0.3, 2.0, 2.0, 1, 0.5, 1.0, 0.3, 5.0, 4.0, 2.5, 100, 10, 0.2});
}

// Caves have no usable floor plane and narrow squeezes, so fly freely with less margin.
SkeletonParams cave() {
  SkeletonParams p = maze();
  p.floor_check = false;
  p.artificial_floor = false;
  p.search_margin = 0.2;
  p.min_node_radius = 0.8;
  return p;
}

// Outdoor scans have real ground; ground robots only manage gentle slopes.
SkeletonParams outdoor() {
  SkeletonParams p = maze();
  p.artificial_floor = false;
  p.max_height_diff = 1.5;
  // Open ground has nothing around it: every free point in the bounds is usable.
  p.inside_fraction = 0;
  return p;
}

struct Preset {
  const char* name;
  const char* description;
  SkeletonParams (*make)();
};

constexpr Preset kPresets[] = {
    {"maze", "Paper's maze: narrow walled corridors without a scanned floor (artificial floor).",
     maze},
    {"machine_hall", "Paper's EuRoC machine hall: a large cluttered hall with a scanned floor.",
     machineHall},
    {"indoor_corridor", "Paper's indoor corridor: narrow office corridors at 0.1 m resolution.",
     indoorCorridor},
    {"multi_floor_hall", "Paper's multi-floor hall: several levels joined by stairs.",
     multiFloorHall},
    {"cave", "Maze values for free flight in caves: no floor checks, tighter margin.", cave},
    {"outdoor", "Maze values for ground robots outdoors: scanned ground, gentle slopes only.",
     outdoor},
};

const Preset& findPreset(std::string_view name) {
  for (const Preset& p : kPresets) {
    if (name == p.name) return p;
  }
  std::string names;
  for (const Preset& p : kPresets) names += (names.empty() ? "" : ", ") + std::string(p.name);
  throw std::invalid_argument("unknown preset '" + std::string(name) +
                              "' (valid presets: " + names + ")");
}

}  // namespace

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const Preset& p : kPresets) names.emplace_back(p.name);
  return names;
}

SkeletonParams preset(std::string_view name) {
  return findPreset(name).make();
}

std::string presetDescription(std::string_view name) {
  return findPreset(name).description;
}

}  // namespace skelgraph
