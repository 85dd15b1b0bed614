#pragma once
// The paper's algorithm: build the sparse topological skeleton graph of the free space of a
// map (Chen et al., IROS 2022, Alg. 1). One facade call; the stages live in src/skeleton.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/graph.hpp"
#include "skelgraph/memory_limit.hpp"
#include "skelgraph/node_polyhedron.hpp"
#include "skelgraph/params.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph {

/// Progress report for long builds (the CLI shows it; the library never prints).
struct BuildProgress {
  std::size_t nodes = 0;
  std::size_t frontiers_pending = 0;
  double elapsed_s = 0;
};

struct BuildOptions {
  /// Called now and then during the build; may be empty.
  std::function<void(const BuildProgress&)> on_progress;
  /// Keep each node's polyhedron in the result (memory: ~5 kB per node).
  bool keep_polyhedra = false;
  /// Receives one line per processed frontier (what was tried, what happened); for
  /// debugging a skeleton. Empty: no trace is formatted at all.
  std::function<void(const std::string&)> on_trace;
  /// Threads in all (1..kMaxBuildThreads): the rays of each node are cast in parallel, and
  /// one worker builds the re-seeding's occupancy grid while growth runs. The map is then
  /// queried from several threads at once (its const methods must allow that). The graph is
  /// byte-identical for every thread count.
  int threads = 1;
  /// Memory cap (bytes) for the build's grids: the re-seeding's occupancy grid (cells of one
  /// search_margin over the bounds, kReseedBytesPerCell each, kOnlineBytesPerCell for the
  /// online skeleton's local engine) throws MemoryLimitError before it is allocated
  /// (buildFromCloud checks it before the build starts).
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;
  /// The most the build's grid searches keep per cell at once: the grid's occupancy byte
  /// and 4-byte open-move mask, and the Voronoi partition's label, depth, queue place,
  /// parent's place and queue entries (4 bytes each) and visited bit.
  static constexpr std::size_t kReseedBytesPerCell = 26;
  /// The same for the online skeleton's local engine, which keeps besides per cell the
  /// enclosure's 4-byte direction mask, the reach search's answer byte and 4-byte queue
  /// entry, a crop of the grid (up to the whole grid) for its cycle closing, whose partition
  /// is the one counted above, and the enclosed and passable bits. An update's lists of
  /// changed cells (occupied, newly enclosed) are not counted.
  static constexpr std::size_t kOnlineBytesPerCell = 41;
  /// The map's bounding box, where known: where the bounds cut into it (a crop) the inside
  /// test (inside_fraction) looks past the cut sides into the map, and where they rise above
  /// it the test ends at its top (map_detail::enclosedCellsPastCuts). Unset: the bounds are
  /// taken as the scan's own extent, every side open.
  std::optional<Aabb> map_extent;
  /// The space a sensor saw free (an online skeleton's, OnlineSkeleton::seenFree), where the
  /// map knows it: set, the graph keeps to the cells of the build's grid (one search_margin)
  /// whose centre it calls seen, as the online skeleton with observed space does, in place
  /// of the space the points enclose (inside_fraction is then not used). Called once per
  /// cell, from one thread.
  std::function<bool(const Vec3&)> seen_free;
};

inline constexpr int kMaxBuildThreads = 256;

struct BuildResult {
  SkeletonGraph graph;  ///< meta holds counts, stats, timings (expansion), params, bounds, start
  std::vector<NodePolyhedron> polyhedra;
  /// What the set-up decided on its own, a line each, for the front end to show (an
  /// artificial floor under a map without ground).
  std::vector<std::string> notes;
};

/// Builds the skeleton of the free space of `map` inside `bounds`, growing from `start`
/// (nullopt: chosen as findStart() chooses, and meta.timings_s gets "start_search").
/// Throws std::invalid_argument for invalid params/bounds, a start outside the bounds,
/// closer than search_margin to an obstacle or (inside_fraction) outside the space the map
/// encloses, or no start found.
BuildResult buildSkeleton(const DistanceMap& map, const Aabb& bounds,
                          const std::optional<Vec3>& start, const SkeletonParams& params,
                          const BuildOptions& options = {});

/// Picks a start automatically: the free point of largest clearance on a coarse lattice over
/// the bounds (spacing max(0.5 m, 2 x resolution)) that is enclosed by the map (70% of 26
/// rays hit something within max_ray_length: not outside a scanned cave or building)
/// and, when floor checks are on, has a floor below it within max_ray_length; with
/// inside_fraction, also in the largest piece of the space the map encloses as the build
/// defines it, every side of the bounds open and the test up to the bounds' top (the build,
/// knowing the map's extent, also looks past the sides that crop it and ends the test at the
/// map's top). Returns nullopt if no lattice point qualifies; throws
/// MemoryLimitError where the enclosure's grid of one-margin cells would exceed the default
/// memory limit.
std::optional<Vec3> findStart(const DistanceMap& map, const Aabb& bounds,
                              const SkeletonParams& params);

}  // namespace skelgraph
