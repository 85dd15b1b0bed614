#pragma once
// Path planning on a skeleton graph (GraphPlanner), and the occupancy-grid A* baseline the
// paper compares it with (GridPlanner, Table II). Both answer many queries after one set-up
// and return the same PlanResult.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/graph.hpp"
#include "skelgraph/memory_limit.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace skelgraph {

/// Why a query has no path (Found when it has one).
enum class PlanStatus : std::uint8_t {
  Found,
  InvalidPoint,        ///< start or goal has a NaN or infinite coordinate
  StartOutsideBounds,  ///< start outside the graph's (or grid's) bounds
  GoalOutsideBounds,
  StartInObstacle,  ///< start closer than the margin to an obstacle (grid: or its cell blocked)
  GoalInObstacle,
  StartNotConnected,  ///< no collision-free segment from the start to any nearby vertex
  GoalNotConnected,
  Unreachable,  ///< start and goal lie in different components (graph or free grid)
};

/// Stable snake_case name ("start_in_obstacle"), used in the CLI's JSON.
const char* toString(PlanStatus status);

struct PlanResult {
  bool found = false;
  PlanStatus reason = PlanStatus::Found;
  std::string message;          ///< what went wrong, for people; empty when found
  std::vector<Vec3> waypoints;  ///< start, ..., goal; a single point when start == goal
  double length_m = 0;          ///< along the waypoints (after shortcutting)
  double raw_length_m = 0;      ///< along the path before shortcutting
  double time_us = 0;           ///< wall time of the query, attachment included
};

/// The clearance the graph was built with: its meta param "search_margin", or the
/// SkeletonParams default when the graph does not say.
double graphSearchMargin(const SkeletonGraph& graph);

/// A numeric parameter from the graph's meta by name (a bool one as 1 or 0); nullopt if absent
/// or not a number.
std::optional<double> graphParam(const SkeletonGraph& graph, std::string_view name);

struct GraphPlannerOptions {
  /// Required clearance (m) of the start, the goal and every segment the planner adds.
  /// Unset: graphSearchMargin(graph). Above that, the graph's edges are checked at it too when
  /// the planner is made, and those closer are not used.
  std::optional<double> margin;
  /// w (m) in the edge cost  length * (1 + w / clearance_edge), where clearance_edge is the
  /// smaller of the two endpoints' distances to the nearest obstacle (measured in the
  /// planner's map at construction, floored at 1 mm). 0 = shortest paths. Larger values trade
  /// length for distance from obstacles: an edge whose ends have clearance c costs 1 + w/c
  /// times its length.
  double clearance_weight = 0;
  /// Replace runs of waypoints by straight segments that keep the margin (string pulling).
  bool shortcut = true;
  /// Waypoints ahead that the shortcut from each waypoint considers: it jumps to the
  /// farthest visible one among the goal and the next `shortcut_window` waypoints. 0: all of
  /// them (exact greedy farthest-visible, quadratic in the path length at worst). Each check
  /// is a segmentClear() (answered mostly from the clearance field, and remembered per pair
  /// of vertices); on the test scenes 4 gives lengths within 1-3% of 0 for half to two
  /// thirds of the checks.
  std::size_t shortcut_window = 4;
  /// Side (m) of the cells of the planner's clearance field: the map's distance at the nodes
  /// of a grid over the graph's bounds (meta.bounds), with the obstacle point nearest each
  /// node. It bounds the clearance of every point from below and proves segments blocked,
  /// so that most collision checks (ends, attachment, shortcuts) need no map query; the
  /// checks give exactly the answers of segmentClear() with or without it. 0: automatic
  /// (twice the graph's "resolution" param, else 0.4 m, coarsened to fit
  /// clearance_field_max_nodes); negative: no field. A graph without valid bounds gets none.
  double clearance_field_resolution = 0;
  /// Most nodes of the field (16 bytes each); the automatic resolution coarsens to fit.
  std::size_t clearance_field_max_nodes = 1'000'000;
  /// Fill the field in the constructor, one map query per node (the 60 m maze: 160k nodes,
  /// about 0.3 s), so that queries never wait for it. false: fill each node when a query
  /// first needs it, which costs nothing up front but makes the first queries in a region
  /// slower than without a field (each touches many new nodes).
  bool precompute_clearance_field = true;
  /// Graphs of at most this many vertices get a table of the least cost between every pair
  /// of vertices (n^2 floats, a Dijkstra run per vertex at construction: 1.3 MB and a few
  /// ms for 600 vertices), which A* uses as its heuristic: it then expands little more than
  /// the path itself. The paths stay exact least-cost paths. 0: no table (the Euclidean
  /// heuristic alone).
  std::size_t distance_table_max_vertices = 2048;
  /// Memory cap (bytes) for the planner's tables. The clearance field and the distance
  /// table only make queries faster, so an automatic field coarsens to fit and a table that
  /// does not fit is left out; only a field of a given resolution that does not fit throws
  /// MemoryLimitError.
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;
};

/// A path between two vertices, as vertex ids.
struct VertexPath {
  bool found = false;
  std::vector<std::uint32_t> vertices;  ///< from, ..., to
  double cost = 0;                      ///< sum of edge costs (= length when weight is 0)
  double length_m = 0;                  ///< sum of Euclidean edge lengths
};

/// Plans on a skeleton graph. Start and goal are joined to the graph by a collision-free
/// segment to one of their nearest vertices (the nearest visible one; if that lands in a
/// different component from the other end, a visible vertex in the other end's component is
/// tried), then exact A* runs on the graph and the path is shortcut.
///
/// Every collision check (the ends' clearance, attachment and shortcut segments) has exactly
/// the answer of segmentClear() / map.distance() against the map; the clearance field, the
/// distance table and a memo of vertex-pair checks only make them cheaper (see the options),
/// so results do not depend on them. The map's distance must be 1-Lipschitz (as
/// segmentClear assumes) and nearest() must return obstacle points.
///
/// Keeps a reference to `map`, which must outlive the planner. Queries reuse internal
/// buffers (and fill the lazy field and the memo), so one planner must not be used from two
/// threads at once.
class GraphPlanner {
 public:
  /// Throws std::invalid_argument for an edge naming no vertex, a non-finite vertex position,
  /// a negative margin or clearance weight, a non-finite clearance field resolution, or a
  /// given one whose field would exceed clearance_field_max_nodes.
  GraphPlanner(const SkeletonGraph& graph, const DistanceMap& map,
               const GraphPlannerOptions& options = {});
  ~GraphPlanner();
  GraphPlanner(GraphPlanner&&) noexcept;
  GraphPlanner& operator=(GraphPlanner&&) noexcept;

  PlanResult plan(const Vec3& start, const Vec3& goal);
  /// Same, writing into `result` so that its buffers are reused across queries.
  void plan(const Vec3& start, const Vec3& goal, PlanResult& result);

  /// Exact least-cost path between two vertices (A*). Throws std::out_of_range for bad ids.
  VertexPath shortestPath(std::uint32_t from, std::uint32_t to);

  double margin() const;
  const GraphPlannerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct GridPlannerOptions {
  /// Refuse grids with more cells than this (memory: about 5 bytes per cell, plus the cells
  /// a query visits).
  std::size_t max_cells = 200'000'000;
  /// Memory cap (bytes): a grid whose cells need more (kBytesPerCell each) throws
  /// MemoryLimitError before anything is allocated.
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;
  /// The grid's occupancy byte and 4-byte open-move mask, and the search's cell-to-slot
  /// entry.
  static constexpr std::size_t kBytesPerCell = 9;
};

/// A* on a 26-connected occupancy grid over the bounds: a cell is free when the clearance
/// at its centre is at least the margin; steps cost their Euclidean length; the heuristic is
/// the 3D octile distance. A diagonal step also needs the cells it passes between to be free,
/// so a path never slips between two blocked cells. Waypoints are the start, the cell centres
/// where the path turns, and the goal. The start and the goal keep the margin themselves; the
/// segments between centres are not checked (it is the plain voxel-grid baseline): where the
/// cells are larger than the margin, a path can pass closer than it between two free centres.
///
/// Keeps a reference to `map` (for the start/goal checks), which must outlive the planner.
class GridPlanner {
 public:
  /// Computes the occupancy of every cell. Throws std::invalid_argument for invalid bounds,
  /// resolution or margin, or a grid of more than options.max_cells cells, and
  /// MemoryLimitError for one beyond options.memory_limit_bytes.
  GridPlanner(const DistanceMap& map, const Aabb& bounds, double resolution, double margin,
              const GridPlannerOptions& options = {});
  ~GridPlanner();
  GridPlanner(GridPlanner&&) noexcept;
  GridPlanner& operator=(GridPlanner&&) noexcept;

  PlanResult plan(const Vec3& start, const Vec3& goal);

  std::array<std::size_t, 3> dims() const;
  std::size_t cellCount() const;
  std::size_t freeCellCount() const;
  double resolution() const;
  double margin() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skelgraph
