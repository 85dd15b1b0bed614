#pragma once
// The phases of evaluate(), one file each.

#include "map/occupancy_grid.hpp"
#include "plan/vertex_index.hpp"
#include "skelgraph/evaluate.hpp"

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace skelgraph::plan {

// The map layer's grid, which the grid planner and the evaluation search.
using map_detail::CellBytes;
using map_detail::OccupancyGrid;

/// segmentClear's default tolerance: a segment needs this much slack over the margin.
constexpr double kSegmentTolerance = 1e-3;

/// Settings every phase needs, resolved from EvalOptions and the graph.
struct EvalContext {
  const SkeletonGraph* graph;
  const DistanceMap* map;
  const EvalOptions* options;
  double margin;
  double resolution;
  std::vector<std::uint32_t> component_of;  ///< graph component of each vertex
  std::uint32_t largest_component;
  double inside_fraction;  ///< the enclosure rule (EvalOptions::inside_fraction resolved)
  bool floor_plane;        ///< the graph was built with an artificial floor
};

/// Whether p keeps `clearance` from the build's planes: the ceiling at the top of the
/// bounds, and the floor at their bottom when `floor_plane`.
bool planesClear(const Vec3& p, const Aabb& bounds, bool floor_plane, double clearance);

/// Vertices and edges whose clearance is below the margin.
void evaluateValidity(const EvalContext& context, EvalReport& report);

/// Bytes the evaluation keeps per grid cell: the grid's own (occupancy byte and open-move
/// mask), the free component's membership byte, the grid search's 4-byte slot, 4 bytes per
/// landmark, and the two 8-byte distance arrays the landmark selection uses.
constexpr std::size_t kEvalBytesPerCell = OccupancyGrid::kOwnBytesPerCell + 1 + 4 + 4 * 4 + 2 * 8;

/// The free grid cells 26-connected (as the grid planner moves) to the cells of the
/// largest graph component's vertices, not within the margin of the build's planes; in
/// inside mode, through the enclosed cells only.
struct FreeComponent {
  OccupancyGrid grid;
  CellBytes member;                   ///< per grid cell
  std::vector<std::size_t> cells;     ///< the member cells
  std::vector<std::uint64_t> inside;  ///< enclosed free cells (enclosedCells' layout)
  /// The grid of one build margin the enclosure is decided on, and its enclosed cells.
  std::optional<OccupancyGrid> enclosure_grid;
  std::vector<std::uint64_t> enclosed;
};

FreeComponent findFreeComponent(const EvalContext& context);

/// Counts the vertices outside the enclosed space (EvalReport::vertices_outside).
void countVerticesOutside(const EvalContext& context, const FreeComponent& free_space,
                          EvalReport& report);

/// Uniform random points of the bounds that lie in the free component's cells and keep the
/// margin (plus kSegmentTolerance) from the map and the build's planes. Gives up (nullopt) after
/// many misses, which only a sliver of free space causes.
class FreePointSampler {
 public:
  FreePointSampler(const FreeComponent& free_space, const EvalContext& context, std::uint64_t seed);
  std::optional<Vec3> next();

 private:
  const FreeComponent* free_;
  const EvalContext* context_;
  std::mt19937_64 rng_;
};

/// Fraction of free points that see a vertex within max_segment.
void evaluateCoverage(const EvalContext& context, const FreeComponent& free_space,
                      const VertexIndex& index, EvalReport& report);

/// Random queries planned on the graph and on the grid.
void evaluateQueries(const EvalContext& context, const FreeComponent& free_space,
                     EvalReport& report);

/// Median of the values (NaN if none); reorders them.
double median(std::vector<double>& values);

}  // namespace skelgraph::plan
