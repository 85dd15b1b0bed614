// The parameter table. Docs repeat the field comments of params.hpp; ranges are the widest
// values the algorithm still behaves sensibly with (wider ones are almost always typos).

#include "params/param_fields.hpp"

#include <charconv>
#include <cmath>
#include <type_traits>

namespace skelgraph::detail {
namespace {

struct Range {
  double min;
  double max;
  bool min_inclusive;
  bool max_inclusive;
};

constexpr Range closed(double lo, double hi) {
  return {lo, hi, true, true};
}
constexpr Range openClosed(double lo, double hi) {
  return {lo, hi, false, true};
}
constexpr Range kBool = closed(0, 1);

template <typename T>
const char* typeName() {
  if constexpr (std::is_same_v<T, double>) return "float";
  if constexpr (std::is_same_v<T, int>) return "int";
  if constexpr (std::is_same_v<T, bool>) return "bool";
}

template <typename T>
ParamField makeField(T SkeletonParams::*member, const char* name, const char* unit,
                     const Range& range, const char* doc) {
  ParamInfo info;
  info.name = name;
  info.type = typeName<T>();
  info.unit = unit;
  info.min_value = range.min;
  info.max_value = range.max;
  info.doc = doc;
  info.min_inclusive = range.min_inclusive;
  info.max_inclusive = range.max_inclusive;
  return ParamField{std::move(info), member};
}

// Stringifying the member keeps each entry's name identical to its field name.
#define SKELGRAPH_PARAM(field, unit, range, doc) \
  makeField(&SkeletonParams::field, #field, unit, range, doc)

std::vector<ParamField> buildFields() {
  return {
      SKELGRAPH_PARAM(resolution, "m", openClosed(0.005, 10),
                      "Map resolution: spacing of artificial planes and floor tolerance."),
      SKELGRAPH_PARAM(search_margin, "m", openClosed(0.01, 5),
                      "Required clearance: closer than this to an obstacle is a collision."),
      SKELGRAPH_PARAM(sampling_density, "", closed(20, 2000),
                      "Number of Fibonacci ray directions per node."),
      SKELGRAPH_PARAM(max_ray_length, "m", openClosed(0, 100),
                      "Cut-off of node rays and of the downward floor ray."),
      SKELGRAPH_PARAM(max_expansion_ray_length, "m", openClosed(0, 100),
                      "Cut-off of the frontier verification ray."),
      SKELGRAPH_PARAM(min_node_radius, "m", closed(0, 50),
                      "Nodes without white vertices smaller than this are dropped."),
      SKELGRAPH_PARAM(frontier_creation_threshold, "m", closed(0, 50),
                      "A frontier's verification hit must be farther than this."),
      SKELGRAPH_PARAM(frontier_jump_threshold, "", openClosed(1, 100),
                      "Ratio of neighbouring vertex distances that marks a blind frontier."),
      SKELGRAPH_PARAM(frontier_split_threshold, "", closed(1, 36),
                      "Frontiers are split at angles above 180/this degrees."),
      SKELGRAPH_PARAM(max_facets_grouped, "", closed(1, 1000),
                      "Most facets grouped into one frontier."),
      SKELGRAPH_PARAM(min_loop_creation_threshold, "", closed(1, 1000),
                      "Hits on a frontier that make it a loop candidate."),
      SKELGRAPH_PARAM(min_flowback_creation_radius_threshold, "m", closed(0, 50),
                      "Spread of hits on a frontier that makes it a loop candidate."),
      SKELGRAPH_PARAM(floor_check, "", kBool,
                      "Require a floor under nodes and gates (off: free flight)."),
      SKELGRAPH_PARAM(max_height_diff, "m", closed(0, 100),
                      "Largest floor height change between a parent and its child."),
      SKELGRAPH_PARAM(artificial_floor, "", kBool,
                      "Add a floor plane at the bottom of the bounds (maps without a floor)."),
      SKELGRAPH_PARAM(detect_scanned_floor, "", kBool,
                      "Treat hits on scanned floors and ceilings like the artificial planes."),
      SKELGRAPH_PARAM(open_plane_hit_fraction, "", closed(0, 1),
                      "A floor/ceiling hit after this fraction of max_ray_length of horizontal "
                      "travel counts as white (ours; 0 = the paper's rule)."),
      SKELGRAPH_PARAM(
          reseed_spacing, "m", closed(0, 100),
          "Lattice spacing of re-seeding uncovered free space after growth stops (ours; 0 = off)."),
      SKELGRAPH_PARAM(loop_stretch, "", closed(0, 100),
                      "Join neighbouring vertices whose graph path is longer than this times their "
                      "grid path (ours; 0 = off)."),
      SKELGRAPH_PARAM(
          inside_fraction, "", closed(0, 1),
          "Grow only where at least this fraction of 26 directions meet an obstacle "
          "before the sides of the bounds: the inside of an open scan (ours; 0 = off)."),
      SKELGRAPH_PARAM(max_nodes, "", closed(1, 10'000'000),
                      "Stop after this many nodes (the graph is marked incomplete)."),
      SKELGRAPH_PARAM(time_limit_s, "s", closed(0, 1e6),
                      "Stop after this many seconds (graph marked incomplete); 0 = no limit."),
  };
}

#undef SKELGRAPH_PARAM

}  // namespace

const std::vector<ParamField>& paramFields() {
  static const std::vector<ParamField> fields = buildFields();
  return fields;
}

const ParamField* findParamField(std::string_view name) {
  for (const ParamField& field : paramFields()) {
    if (field.info.name == name) return &field;
  }
  return nullptr;
}

bool inRange(const ParamInfo& info, double value) {
  // Written so that NaN fails both comparisons.
  const bool above_min = info.min_inclusive ? value >= info.min_value : value > info.min_value;
  const bool below_max = info.max_inclusive ? value <= info.max_value : value < info.max_value;
  return above_min && below_max;
}

std::string formatNumber(double value) {
  // Whole numbers print in full ("10000000", not the shorter "1e+07") so ranges read well.
  if (std::abs(value) < 1e15 && value == std::trunc(value)) {
    return std::to_string(static_cast<long long>(value));
  }
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace skelgraph::detail

namespace skelgraph {

const std::vector<ParamInfo>& paramTable() {
  static const std::vector<ParamInfo> table = [] {
    std::vector<ParamInfo> infos;
    for (const detail::ParamField& field : detail::paramFields()) infos.push_back(field.info);
    return infos;
  }();
  return table;
}

std::string formatRange(const ParamInfo& info) {
  if (info.type == "bool") return "true or false";
  std::string text = info.min_inclusive ? "[" : "(";
  text += detail::formatNumber(info.min_value) + ", " + detail::formatNumber(info.max_value);
  text += info.max_inclusive ? "]" : ")";
  if (!info.unit.empty()) text += " " + info.unit;
  return text;
}

}  // namespace skelgraph
