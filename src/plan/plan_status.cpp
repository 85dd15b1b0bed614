// Names of the planners' outcomes, and the graph parameters they read.

#include "skelgraph/params.hpp"
#include "skelgraph/planner.hpp"

#include <charconv>

namespace skelgraph {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Found:
      return "found";
    case PlanStatus::InvalidPoint:
      return "invalid_point";
    case PlanStatus::StartOutsideBounds:
      return "start_outside_bounds";
    case PlanStatus::GoalOutsideBounds:
      return "goal_outside_bounds";
    case PlanStatus::StartInObstacle:
      return "start_in_obstacle";
    case PlanStatus::GoalInObstacle:
      return "goal_in_obstacle";
    case PlanStatus::StartNotConnected:
      return "start_not_connected";
    case PlanStatus::GoalNotConnected:
      return "goal_not_connected";
    case PlanStatus::Unreachable:
      return "unreachable";
  }
  return "unknown";
}

std::optional<double> graphParam(const SkeletonGraph& graph, std::string_view name) {
  for (const auto& [key, text] : graph.meta.params) {
    if (key != name) continue;
    // A bool parameter reads as 1 or 0.
    if (text == "true") return 1.0;
    if (text == "false") return 0.0;
    // from_chars ignores the locale, so "0.25" parses the same everywhere.
    double value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, error] = std::from_chars(text.data(), end, value);
    if (error != std::errc() || ptr != end) return std::nullopt;
    return value;
  }
  return std::nullopt;
}

double graphSearchMargin(const SkeletonGraph& graph) {
  return graphParam(graph, "search_margin").value_or(SkeletonParams{}.search_margin);
}

}  // namespace skelgraph
