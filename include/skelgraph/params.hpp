#pragma once
// All parameters of the skeleton algorithm in one struct. Defaults are the paper's maze
// parameter set (docs/algorithm.md "Parameters used for the paper's scenes"). Every field
// is described once, in the table returned by paramTable(): that table drives validation,
// JSON/YAML loading, `--set key=value`, the CLI help and the README parameter table.

#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace skelgraph {

struct SkeletonParams {
  // --- geometry of the map ---
  double resolution = 0.2;  ///< m, map resolution: spacing of artificial planes, floor tolerance
  double search_margin =
      0.25;  ///< m, required clearance: closer than this to an obstacle = collision

  // --- ray sampling (paper Sec. IV-C) ---
  int sampling_density = 100;             ///< number of Fibonacci ray directions per node
  double max_ray_length = 4.5;            ///< m, cut-off of node rays and of the downward floor ray
  double max_expansion_ray_length = 5.0;  ///< m, cut-off of the frontier verification ray

  // --- node rules ---
  double min_node_radius = 1.0;  ///< m, nodes without white vertices smaller than this are dropped

  // --- frontiers ---
  double frontier_creation_threshold = 1.0;  ///< m, verification hit must be farther than this
  double frontier_jump_threshold = 3.0;   ///< ratio of vertex distances that marks a blind frontier
  double frontier_split_threshold = 3.0;  ///< split angle is 180/this degrees
  int max_facets_grouped = 10;            ///< most facets in one frontier

  // --- cycle formation ---
  int min_loop_creation_threshold = 1;  ///< hits on a frontier that make it a loop candidate
  double min_flowback_creation_radius_threshold =
      0.3;  ///< m, spread of hits that makes a candidate

  // --- floors (ground robots) ---
  bool floor_check = true;       ///< require a floor under nodes and gates (off: free flight)
  double max_height_diff = 3.0;  ///< m, largest floor height change between parent and child
  bool artificial_floor = true;  ///< add a floor plane at the bounds' bottom (maps without floor)
  bool detect_scanned_floor = true;  ///< treat hits on scanned floors/ceilings like the planes
  /// Ours, not the paper's: a ray that reaches the floor or ceiling only after this fraction
  /// of max_ray_length of horizontal travel looks down an open passage and counts as white.
  /// With 100 rays in a 2.5 m tall corridor only one or two rays stay inside the free band
  /// for the whole max_ray_length, too few for a usable frontier. 0 restores the paper's rule.
  double open_plane_hit_fraction = 0.5;
  /// m, ours: when the breadth-first growth stops, free lattice points this far apart that no
  /// polyhedron covers seed new growth, and each new piece is bridged to the graph by the
  /// shortest clear segment. One failed frontier at a chokepoint then no longer loses the
  /// whole region behind it. 0 = off (the paper's single growth).
  double reseed_spacing = 1.5;
  /// Ours: after growth, cycles the breadth-first growth missed (its cycle formation only
  /// sees polyhedra its rays hit; a door the growth passed by) are closed on the occupancy
  /// grid: vertices whose free-space regions touch (a Voronoi partition of the grid) and
  /// whose graph path is longer than this many times the string-pulled grid path between
  /// them, and longer by at least max_ray_length, are joined along that path. 0 = off.
  double loop_stretch = 1.2;
  /// Ours: growth and re-seeding stay in the free space the map encloses: cells of the
  /// re-seeding grid from which at least this fraction of the 26 lattice directions (axes,
  /// edge and corner diagonals; 0.7 is 19 of them, rounded up) meet an obstacle before they
  /// leave the bounds. The map, the ceiling plane at the bounds' top and an artificial floor
  /// are obstacles, the sides of the bounds are not; where the bounds crop the map the test
  /// looks past the cut sides into it (BuildOptions::map_extent). An open scan (a tunnel's open
  /// ends, the gaps in a cave's walls) then gets a skeleton of its interior only, not of the empty
  /// box around it. 0 = off: all free space in the bounds (a drone around a building).
  double inside_fraction = 0.7;

  // --- limits ---
  int max_nodes = 100000;   ///< stop (graph marked incomplete) after this many nodes
  double time_limit_s = 0;  ///< s, stop after this long; 0 = no limit

  /// Throws std::invalid_argument naming the first field out of range and the allowed range.
  void validate() const;
};

/// One parameter's description.
struct ParamInfo {
  std::string name;
  std::string type;  ///< "float", "int" or "bool"
  std::string unit;  ///< "m", "s", "deg", "" (dimensionless)
  double min_value;
  double max_value;
  std::string doc;
  /// Whether min_value / max_value themselves are allowed ("[" or "(" in formatRange).
  bool min_inclusive = true;
  bool max_inclusive = true;
};

/// The allowed range with its unit, as in error messages and help: "(0.01, 5] m".
std::string formatRange(const ParamInfo& info);

/// Every parameter, in declaration order.
const std::vector<ParamInfo>& paramTable();

/// Names of the built-in presets: maze, machine_hall, indoor_corridor, multi_floor_hall, ...
std::vector<std::string> presetNames();

/// The named preset. Throws std::invalid_argument (listing the valid names) if unknown.
SkeletonParams preset(std::string_view name);

/// One line saying what the named preset is for. Throws std::invalid_argument if unknown.
std::string presetDescription(std::string_view name);

/// Sets one field from text ("0.3", "true", "12"). Throws std::invalid_argument for an
/// unknown name (suggesting the nearest valid one) or a value that does not parse.
/// Ranges are checked by validate(), so several fields can be changed together.
void setParam(SkeletonParams& params, std::string_view name, std::string_view value);

/// "key=value" form of setParam.
void applyOverride(SkeletonParams& params, std::string_view key_equals_value);

/// Field values as name -> JSON-compatible text, in table order (for the graph's meta).
std::vector<std::pair<std::string, std::variant<double, int, bool>>> paramValues(
    const SkeletonParams& params);

/// paramValues() rendered as JSON text ("0.25", "100", "true"), ready for GraphMeta::params.
std::vector<std::pair<std::string, std::string>> paramValuesJson(const SkeletonParams& params);

/// The valid name nearest to `name` by edit distance ("" if none is close).
std::string nearestParamName(std::string_view name);

/// The candidate nearest to `name` by edit distance, compared case-insensitively with '-'
/// and '_' alike; "" if none is within a third of the name's length (at least 2 edits).
/// Also used by the CLI to suggest option names.
std::string nearestName(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace skelgraph
