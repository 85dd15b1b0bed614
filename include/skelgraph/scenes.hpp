#pragma once
// Procedural test scenes. Deterministic for a given seed on every platform (our own
// integer RNG arithmetic, no std:: distributions, whose output differs between libraries).

#include "skelgraph/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace skelgraph {

struct SceneOptions {
  std::uint64_t seed = 1;
  double size = 0;             ///< m, horizontal extent; 0 = the scene's default
  double point_spacing = 0.1;  ///< m, spacing of surface points
  bool with_floor = true;      ///< sample the ground (and storey floors) as points
};

struct Scene {
  std::string name;
  PointCloud cloud;
  Aabb bounds;                ///< sensible planning bounds
  std::string preset;         ///< parameter preset that suits it
  Vec3 start = Vec3::Zero();  ///< a free start point with good clearance
  /// Free points that a complete skeleton must reach (maze cell centres, room centres, one
  /// per storey, ...). Tests check that a vertex sees each of them.
  std::vector<Vec3> probes;
  /// Free points in corridors that lie on loops of the scene (tests expect graph cycles).
  std::size_t loops = 0;  ///< number of independent loops built into the scene
  /// Height of each storey's floor (multi-storey scenes); single-floor scenes hold one entry.
  std::vector<double> storey_floors;
};

/// Names accepted by generateScene: maze, office, multistorey, cave, forest, campus.
std::vector<std::string> sceneNames();

/// Builds the named scene; throws std::invalid_argument for an unknown name (listing valid ones).
Scene generateScene(const std::string& name, const SceneOptions& options = {});

}  // namespace skelgraph
