#pragma once
// One grid query, shared by GridPlanner and the evaluation (which reuses its own grid).

#include "plan/grid_search.hpp"
#include "skelgraph/planner.hpp"

namespace skelgraph::plan {

/// Plans start -> goal on `grid` and fills `result` (all but time_us), which must be fresh.
/// `map` is only used to word the message for a start or goal in a blocked cell.
void planOnGrid(const OccupancyGrid& grid, GridAStar& search, const DistanceMap& map,
                const Vec3& start, const Vec3& goal, PlanResult& result);

}  // namespace skelgraph::plan
