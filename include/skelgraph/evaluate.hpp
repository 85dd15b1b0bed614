#pragma once
// Quality report of a skeleton graph against its map: structure, validity of vertices and
// edges, coverage of the free space, and planning quality against a grid A* baseline.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/graph.hpp"
#include "skelgraph/memory_limit.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace skelgraph {

struct EvalOptions {
  /// Required clearance (m). Unset: graphSearchMargin(graph).
  std::optional<double> margin;
  std::size_t queries = 100;  ///< random start/goal pairs planned on both planners
  std::uint64_t seed = 1;     ///< same seed, same samples
  /// Side (m) of the grid cells for the free component and the baseline. 0: the graph's
  /// "resolution" param, else 0.2 m.
  double grid_resolution = 0;
  std::size_t coverage_samples = 2000;  ///< random free points tested for coverage
  double max_segment = 6.0;             ///< m, longest segment that counts as "sees a vertex"
  double edge_sample_step = 0.05;       ///< m, spacing of the clearance samples on edges
  std::size_t max_offenders = 10;       ///< worst vertices/edges listed
  double clearance_weight = 0;          ///< passed to the GraphPlanner
  std::size_t max_grid_cells = 200'000'000;
  /// Inside mode: coverage and queries draw their points only from the free space the map
  /// encloses (the enclosed cells of the evaluation's grid, as the build's inside_fraction
  /// defines them), so that an open scan's score is about its interior.
  bool inside = false;
  /// The fraction of the 26 directions that must meet an obstacle for a cell to be
  /// enclosed, in (0, 1] (else invalid_argument). Unset: the graph's inside_fraction, or the
  /// default's (0.7) where that is 0 or absent. The rule is the build's, applied on the
  /// evaluation's grid (cells of grid_resolution, where the build's are one margin).
  std::optional<double> inside_fraction;
  /// The map's bounding box, where known: the enclosure test looks past the sides of the
  /// graph's bounds that cut into it and ends at its top, as the build's does
  /// (BuildOptions::map_extent). Unset: the bounds are taken as the map's extent, every side
  /// open and the test up to the bounds' top, which is not the build's rule where the bounds
  /// crop the map or rise above it (the CLI and Python set it from the map's points).
  std::optional<Aabb> map_extent;
  /// The space a sensor saw free (OnlineSkeleton::seenFree), where the map knows it: set,
  /// "inside" is the cells of one build margin over the graph's bounds whose centre it calls
  /// seen, in place of the space the map encloses (for inside mode and vertices_outside),
  /// as the graph of an online skeleton with observed space keeps to it.
  std::function<bool(const Vec3&)> seen_free;
  /// Memory cap (bytes) for the evaluation's grid and its search tables, and for the graph
  /// planner it runs: a grid beyond it throws MemoryLimitError before anything is allocated.
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;
  /// m: the queries are also counted apart by whether the grid's shortest path crosses a
  /// seam of tiles of this size over the graph's bounds (as a tiled build cuts them). Unset:
  /// the graph's own tile size (meta stat tile_size_m) when it was built in tiles; 0: never.
  std::optional<double> seam_tile_size;
};

/// A vertex or edge closer to an obstacle than the margin.
struct Offender {
  std::uint32_t id = 0;      ///< vertex id, or edge index into graph.edges
  std::uint32_t source = 0;  ///< edge ends (the vertex id twice for a vertex)
  std::uint32_t target = 0;
  Vec3 position = Vec3::Zero();  ///< the vertex, or the edge sample of least clearance
  double clearance = 0;          ///< m
};

struct EvalReport {
  double margin = 0;
  double grid_resolution = 0;

  // --- structure ---
  std::size_t nodes = 0;
  std::size_t gates = 0;
  std::size_t edges = 0;
  std::size_t components = 0;
  std::size_t largest_component = 0;  ///< vertices in it

  // --- validity: clearance >= margin ---
  std::size_t invalid_vertices = 0;
  std::size_t invalid_edges = 0;
  double valid_vertex_fraction = 0;
  double valid_edge_fraction = 0;        ///< 1 when there are no edges
  std::vector<Offender> worst_vertices;  ///< lowest clearance first
  std::vector<Offender> worst_edges;

  // --- free space: 26-connected free grid component of the largest graph component ---
  std::array<std::size_t, 3> grid_dims{};
  std::size_t grid_free_cells = 0;
  std::size_t component_cells = 0;  ///< 0 when no vertex of the largest component is in a free cell

  // --- the enclosed free space (always measured; inside mode samples only from it) ---
  bool inside = false;                ///< inside mode: the free component is enclosed cells only
  double inside_fraction = 0;         ///< the enclosure rule used
  std::size_t grid_inside_cells = 0;  ///< enclosed free cells of the grid
  /// Vertices with no enclosed cell in the 3 x 3 x 3 block of cells around them: graph
  /// outside the structure (beyond an open scan's mouth, above a roof).
  std::size_t vertices_outside = 0;
  double outside_vertex_fraction = 0;
  std::vector<std::uint32_t> outside_examples;  ///< up to max_offenders such vertex ids

  // --- coverage: free points with a clear segment of at most max_segment to a vertex ---
  // (free: uniform in the bounds, in the free component, and at least margin + 1 mm from
  // obstacles, the 1 mm being segmentClear's tolerance; queries draw their ends the same way)
  std::size_t coverage_samples = 0;  ///< points drawn (fewer than asked if the space is tiny)
  std::size_t covered_samples = 0;
  double coverage = 0;                   ///< covered / samples; NaN without samples
  std::vector<Vec3> uncovered_examples;  ///< up to max_offenders points that saw no vertex

  // --- queries: random pairs in the free component, graph planner vs grid A* ---
  std::size_t queries = 0;
  std::size_t queries_found = 0;
  double success_rate = 0;         ///< NaN without queries
  double median_length_ratio = 0;  ///< graph length (shortcut) / grid length; NaN if none found
  double max_length_ratio = 0;
  double median_query_time_us = 0;  ///< graph planner, attachment included
  /// Baseline: exact grid A* (octile and landmark heuristics; the landmarks' one-off
  /// Dijkstra runs are not in it).
  double median_grid_query_time_us = 0;
  /// How the failed graph queries failed: toString(PlanStatus) -> count.
  std::vector<std::pair<std::string, std::size_t>> failures;
  /// The found queries with the largest length ratios (up to max_offenders, worst first):
  /// where the graph lacks a connection.
  struct QueryRatio {
    Vec3 start = Vec3::Zero();
    Vec3 goal = Vec3::Zero();
    double graph_length_m = 0;
    double grid_length_m = 0;
    double ratio = 0;
  };
  std::vector<QueryRatio> worst_queries;
  /// The first failed queries (up to max_offenders, in query order), with why they failed.
  struct FailedQuery {
    Vec3 start = Vec3::Zero();
    Vec3 goal = Vec3::Zero();
    std::string reason;  ///< toString(PlanStatus)
  };
  std::vector<FailedQuery> failed_queries;

  // --- the queries split by tile seams (EvalOptions::seam_tile_size) ---
  double seam_tile_size = 0;            ///< m; 0: not split
  std::size_t seam_queries = 0;         ///< queries whose grid shortest path crosses a seam
  std::size_t seam_queries_found = 0;   ///< of them, found by the graph planner
  double seam_success_rate = 0;         ///< NaN without such queries (or not split)
  double within_tile_success_rate = 0;  ///< the other queries'; NaN without any
  double seam_median_length_ratio = 0;  ///< of the found seam queries; NaN if none

  /// Phase -> seconds (validity, grid, coverage, queries).
  std::vector<std::pair<std::string, double>> timings_s;
};

/// Evaluates the graph against the map (which must be the one the graph was built from).
/// Deterministic for a seed apart from the timings. Throws std::invalid_argument for an
/// empty graph, a graph without valid meta.bounds, invalid options, or a grid larger than
/// options.max_grid_cells, and MemoryLimitError for one beyond options.memory_limit_bytes.
EvalReport evaluate(const SkeletonGraph& graph, const DistanceMap& map,
                    const EvalOptions& options = {});

}  // namespace skelgraph
