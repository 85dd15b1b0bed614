// GridPlanner: the occupancy-grid A* baseline of the paper's Table II.

#include "core/format.hpp"
#include "map/occupancy_grid.hpp"
#include "plan/grid_plan.hpp"
#include "plan/shortcut.hpp"
#include "skelgraph/planner.hpp"

#include <algorithm>
#include <chrono>

namespace skelgraph {
namespace plan {
namespace {

// The search keeps a 4-byte slot per cell beside the grid's own bytes.
static_assert(GridPlannerOptions::kBytesPerCell >= OccupancyGrid::kOwnBytesPerCell + 4);

// Cell centres where the path changes direction (plus its ends), in path order.
void turningCentres(const OccupancyGrid& grid, const std::vector<std::size_t>& cells,
                    std::vector<Vec3>& out) {
  const auto step = [&](std::size_t i) {
    const auto a = grid.coords(cells[i - 1]);
    const auto b = grid.coords(cells[i]);
    std::array<std::ptrdiff_t, 3> d{};
    for (std::size_t k = 0; k < 3; ++k) d[k] = std::ptrdiff_t(b[k]) - std::ptrdiff_t(a[k]);
    return d;
  };
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const bool end = i == 0 || i + 1 == cells.size();
    if (end || step(i) != step(i + 1)) out.push_back(grid.center(cells[i]));
  }
}

// The free cell of one end, or nullopt with the reason in `result`.
std::optional<std::size_t> endCell(const OccupancyGrid& grid, const DistanceMap& map, const Vec3& p,
                                   bool is_start, PlanResult& result) {
  const std::string name = is_start ? "start " : "goal ";
  const auto cell = grid.cellOf(p);
  if (!grid.bounds().contains(p) || !cell) {
    result.reason = is_start ? PlanStatus::StartOutsideBounds : PlanStatus::GoalOutsideBounds;
    result.message = name + core::formatPoint(p) + " is outside the grid's bounds " +
                     core::formatPoint(grid.bounds().min) + " - " +
                     core::formatPoint(grid.bounds().max);
    return std::nullopt;
  }
  // The point itself keeps the margin, not only its cell's centre: the path starts there.
  const double clearance = map.distance(p);
  if (!grid.isFree(*cell) || clearance < grid.margin()) {
    result.reason = is_start ? PlanStatus::StartInObstacle : PlanStatus::GoalInObstacle;
    result.message = clearance < grid.margin()
                         ? name + core::formatPoint(p) + " is " + core::formatMetres(clearance) +
                               " from an obstacle, closer than the margin " +
                               core::formatMetres(grid.margin())
                         : name + core::formatPoint(p) + " lies in a blocked grid cell (centre " +
                               core::formatPoint(grid.center(*cell)) + ")";
    return std::nullopt;
  }
  return cell;
}

}  // namespace

void planOnGrid(const OccupancyGrid& grid, GridAStar& search, const DistanceMap& map,
                const Vec3& start, const Vec3& goal, PlanResult& result) {
  if (!start.allFinite() || !goal.allFinite()) {
    result.reason = PlanStatus::InvalidPoint;
    result.message = "start and goal must have finite coordinates";
    return;
  }
  const auto from = endCell(grid, map, start, true, result);
  if (!from) return;
  const auto to = endCell(grid, map, goal, false, result);
  if (!to) return;
  if (start == goal) {
    result.found = true;
    result.waypoints.push_back(start);
    return;
  }
  double length = 0;
  if (!search.run(*from, *to, length)) {
    result.reason = PlanStatus::Unreachable;
    result.message = "no 26-connected path of free cells joins start and goal";
    return;
  }
  result.waypoints.push_back(start);
  turningCentres(grid, search.path(), result.waypoints);
  result.waypoints.push_back(goal);
  result.waypoints.erase(std::unique(result.waypoints.begin(), result.waypoints.end()),
                         result.waypoints.end());
  result.length_m = polylineLength(result.waypoints);
  result.raw_length_m = result.length_m;
  result.found = true;
}

}  // namespace plan

struct GridPlanner::Impl {
  const DistanceMap* map;
  map_detail::OccupancyGrid grid;
  plan::GridAStar search;

  Impl(const DistanceMap& m, const Aabb& bounds, double resolution, double margin,
       const GridPlannerOptions& options)
      : map(&m),
        grid(m, bounds, resolution, margin, options.max_cells, options.memory_limit_bytes,
             GridPlannerOptions::kBytesPerCell),
        search(grid) {}
};

GridPlanner::GridPlanner(const DistanceMap& map, const Aabb& bounds, double resolution,
                         double margin, const GridPlannerOptions& options)
    : impl_(std::make_unique<Impl>(map, bounds, resolution, margin, options)) {}
GridPlanner::~GridPlanner() = default;
GridPlanner::GridPlanner(GridPlanner&&) noexcept = default;
GridPlanner& GridPlanner::operator=(GridPlanner&&) noexcept = default;

PlanResult GridPlanner::plan(const Vec3& start, const Vec3& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  plan::planOnGrid(impl_->grid, impl_->search, *impl_->map, start, goal, result);
  result.time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

std::array<std::size_t, 3> GridPlanner::dims() const {
  return impl_->grid.dims();
}
std::size_t GridPlanner::cellCount() const {
  return impl_->grid.cellCount();
}
std::size_t GridPlanner::freeCellCount() const {
  return impl_->grid.freeCount();
}
double GridPlanner::resolution() const {
  return impl_->grid.resolution();
}
double GridPlanner::margin() const {
  return impl_->grid.margin();
}

}  // namespace skelgraph
