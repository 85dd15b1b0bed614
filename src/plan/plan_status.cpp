// Names of the planners' outcomes, and the graph parameters they read.

#include "skelgraph/meta_params.hpp"
#include "skelgraph/planner.hpp"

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
  return metaParam(graph.meta.params, name);
}

double graphSearchMargin(const SkeletonGraph& graph) {
  return graphParam(graph, "search_margin").value_or(SkeletonParams{}.search_margin);
}

}  // namespace skelgraph
