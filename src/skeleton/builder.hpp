#pragma once
// The breadth-first growth loop of paper Alg. 1 and everything around it: frontier
// verification with its fallbacks, gates, checked connections (with repair), cycle
// formation, limits and statistics.

#include "map/enclosure_tracker.hpp"
#include "map/occupancy_grid.hpp"
#include "skeleton/directions.hpp"
#include "skeleton/grid_voronoi.hpp"
#include "skeleton/node_rays.hpp"
#include "skeleton/node_shape.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skeleton/polyhedron_store.hpp"
#include "skeleton/stats.hpp"
#include "skeleton/vertex_buckets.hpp"
#include "skeleton/worker_pool.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/skeleton.hpp"

#include <chrono>
#include <deque>
#include <future>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

namespace skelgraph::detail {

/// The cells a flood fill from a node starts at: its own cell if free, else the free cells
/// beside it whose centres are within two margins of it (a node low over open ground).
void addSeedCells(const map_detail::OccupancyGrid& grid, const Vec3& node,
                  std::vector<std::size_t>& seeds);

/// Space a sensor saw free, given with an online update (SkeletonBuilder::keepToSeenSpace).
struct SeenFree {
  /// The rays of a scan: from the sensor to each end.
  struct Rays {
    Vec3 sensor;
    std::vector<Vec3> ends;
  };
  std::vector<Rays> scans;
  std::vector<Aabb> boxes;  ///< free voxels (an OctoMap's leaves)

  void append(SeenFree&& more) {
    for (Rays& r : more.scans) scans.push_back(std::move(r));
    boxes.insert(boxes.end(), more.boxes.begin(), more.boxes.end());
  }
};

class SkeletonBuilder {
 public:
  SkeletonBuilder(const DistanceMap& map, const Aabb& bounds, const SkeletonParams& params,
                  const BuildOptions& options);

  BuildResult run(std::optional<Vec3> start);

  /// Online use (builder_online.cpp): the builder kept while the map it was given grows.
  /// Each call takes the points added to the map since the last one (all of them on the
  /// first) and brings the skeleton up to date with local work: what the points invalidate
  /// goes, the frontiers it opens and those that failed near the change grow again, the
  /// uncovered space of the change is re-seeded and the pieces bridged. The inside test's
  /// grid follows the map cell by cell, its sides open (the bounds hold space no scan has
  /// seen yet); with seen space (keepToSeenSpace) the cells `seen` saw free join the space
  /// the graph keeps to instead. `fresh` indexes the added points alone (empty when none
  /// were). False while no start can be expanded (a map too small so far).
  bool updateOnline(const std::vector<Vec3>& added, const KdTreeMap& fresh,
                    const SeenFree& seen = {});
  /// Online, before the first update: the graph keeps to the cells seen free (given with
  /// each update) in place of those the points enclose (inside_fraction is then not used),
  /// starting from `seen` (seenCells() of a builder over the same bounds and params) where
  /// given.
  void keepToSeenSpace(std::vector<std::uint64_t> seen = {}) {
    seen_space_ = true;
    seen_initial_ = std::move(seen);
  }
  /// Online, seen space: the cells seen free so far, in freeBits()' layout (empty before the
  /// first update).
  const std::vector<std::uint64_t>& seenCells() const { return inside_; }
  /// Online, seen space: whether the cell of the grid holding p was seen free (false before
  /// the first update and outside the grid).
  bool cellSeen(const Vec3& p) const;
  /// Online, seen space: the vertices and edges of `graph` outside the seen cells as the
  /// restriction takes them (insideStructure, segmentInside); all of them without seen space.
  std::size_t outsideSeenSpace(const SkeletonGraph& graph) const;
  /// The graph as it stands, on a copy: the final pass's checks as the last update settled
  /// them (settleFinalChecks), the edges they fail and then the isolated vertices dropped.
  BuildResult onlineResult() const;

 private:
  struct NodeRecord {
    Vec3 origin;    ///< initial position; the polyhedron is star-shaped about it
    Vec3 position;  ///< graph vertex position (rectified centre when that is clear)
    std::uint32_t vertex = 0;
    double floor_z = 0;
    int parent = -1;
    std::int64_t growth_gate = -1;
    std::int64_t growth_frontier = -1;
    std::int64_t via_vertex = -1;  ///< extra vertex at `origin` used by repaired links
    std::vector<std::uint32_t> frontiers;
  };
  struct FrontierRecord {
    std::uint32_t owner = 0;
    Frontier geometry;
    std::int64_t gate = -1;  ///< vertex id once a gate stands on it
  };
  /// The parent side of a growth attempt.
  struct Growth {
    std::uint32_t frontier = 0;
    Vec3 gate_origin;  ///< point on the frontier the verification started from
    Vec3 direction;    ///< verification direction
  };
  /// How a new node links to its parent: parent [-> parent's origin] -> gate -> node.
  struct LinkPlan {
    Vec3 gate;
    bool via_parent_origin = false;
    bool gate_moved = false;
  };

  bool expandNode(const Vec3& origin, const std::optional<Growth>& growth);
  /// With `blockers`, the polyhedra that stopped a try are added to it.
  std::optional<std::pair<Growth, Vec3>> verifyWithFallbacks(
      std::uint32_t frontier_id, std::vector<std::uint32_t>* blockers = nullptr);
  bool floorOk(const Vec3& p, double reference_floor, double* floor_out) const;
  bool pointClear(const Vec3& p) const;
  bool segmentClearOfObstacles(const Vec3& a, const Vec3& b) const;
  std::optional<LinkPlan> planLink(const NodeRecord& parent, const Growth& growth,
                                   const Vec3& child) const;
  void formCycles(std::uint32_t node_id, const NodeRays& rays, const std::optional<Growth>& growth);
  std::optional<std::uint32_t> frontierAt(std::uint32_t polyhedron, const Vec3& p) const;
  bool onFacets(const Vec3& p, const Polyhedron& poly,
                const std::vector<std::uint32_t>& facets) const;
  std::uint32_t addVertex(VertexKind kind, const Vec3& p);
  void link(std::uint32_t a, std::uint32_t b);
  bool linked(std::uint32_t a, std::uint32_t b) const;
  std::uint32_t viaVertex(std::uint32_t node_id);
  /// A batch build's final pass over its graph: clearances, the check of every edge,
  /// isolated vertices dropped (with their polyhedra in result); into result.
  void finish(SkeletonGraph& graph, BuildStats& stats, BuildResult& result) const;
  /// The last step of finish: vertices without edges dropped, the graph moved into result.
  void dropIsolated(SkeletonGraph& graph, BuildStats& stats, BuildResult& result) const;
  /// Online, at the end of an update: the final pass's clearances and edge checks kept in
  /// graph_ and edge_fails_, so that a result needs no query of the whole graph. Vertices and
  /// edges the update added are checked against the whole map; the others only need the new
  /// points (`fresh`, null when the whole graph is new): a distance over the union is the
  /// least over its parts, and the update already dropped what the new points block.
  void settleFinalChecks(const KdTreeMap* fresh);
  /// Runs the breadth-first loop until the queue empties; false if a limit stopped it.
  bool grow();
  /// Ours: seeds growth in uncovered free space, then bridges the new pieces.
  bool reseedUncovered();
  /// The vertices so far in buckets of max_ray_length, taken in as the graph grows, for
  /// seesAVertex.
  struct VertexView {
    explicit VertexView(double side) : buckets(side) {}
    VertexBuckets buckets;
    std::size_t bucketed = 0;
  };
  /// Whether a vertex within max_ray_length is in clear view of p (nearest first): the
  /// re-seeding's test for space a vertex already serves.
  bool seesAVertex(VertexView& view, const Vec3& p) const;
  /// The cells of `grid` the re-seeding's flood fill starts at: those of the nodes standing.
  std::vector<std::size_t> nodeSeedCells(const map_detail::OccupancyGrid& grid) const;
  /// What a re-seeding pass takes: a cell at least `min_depth` face steps from the occupied
  /// cells, with clearance at least `min_clearance` (and under max_ray_length), no polyhedron
  /// within `served` of it, and with `only_unseen` no vertex in clear view; `max_tries` of
  /// a block's deepest cells are tried.
  struct ReseedRule {
    std::uint8_t min_depth;
    double min_clearance;
    double served;
    std::size_t max_tries;
    bool only_unseen;
  };
  /// The two passes: the middle of rooms and corridors (two margins clear, away from the
  /// polyhedra), then the narrow pieces no vertex sees (down to kNarrowReseedClearance).
  ReseedRule wideReseedRule() const;
  ReseedRule narrowReseedRule() const;
  /// Cells of the one-margin grid a re-seeding block has a side (reseed_spacing in margins).
  std::size_t reseedStride() const;
  /// A block's candidate (clearance, cell) among `open`, its (depth, cell) pairs (those
  /// shallower than the rule's depth are dropped, the rest reordered deepest first, ties: the
  /// lower cell); cells clear beyond a ray go to `waiting` where given (the middle of a hall
  /// larger than a node sees).
  std::optional<std::pair<double, std::size_t>> blockCandidate(
      const map_detail::OccupancyGrid& grid,
      std::vector<std::pair<std::uint8_t, std::size_t>>& open, const ReseedRule& rule,
      VertexView& view, std::set<std::size_t>* waiting) const;
  /// The candidates grown as roots in order of decreasing clearance, each unless a
  /// polyhedron grown meanwhile serves it, a vertex sees it (`skip_seen`) or no floor lies
  /// below it (then it goes to `waiting` where given). False if a limit stopped the growth.
  bool seedCandidates(const map_detail::OccupancyGrid& grid,
                      std::vector<std::pair<double, std::size_t>>& candidates,
                      const ReseedRule& rule, bool skip_seen, VertexView& view,
                      std::set<std::size_t>* waiting);
  /// One pass of the batch re-seeding over every block of `stride` cells, through the
  /// cells `reached` marks. False if a limit stopped the growth.
  bool reseedPass(const map_detail::OccupancyGrid& grid, const map_detail::CellBytes& reached,
                  const map_detail::CellBytes& depth, std::size_t stride, const ReseedRule& rule);
  /// The second pass's least clearance, in margins: a little more than the margin, so
  /// that the root's first rays leave the wall.
  static constexpr double kNarrowReseedClearance = 1.05;
  /// Cells of a block tried for its candidate (the deepest that no polyhedron holds).
  static constexpr std::size_t kReseedTriesPerBlock = 8;
  /// The same in the second pass, whose cells are mostly one step from a wall (many ties
  /// of depth) and whose test (no vertex in view) rejects most of them.
  static constexpr std::size_t kNarrowReseedTriesPerBlock = 16;
  /// Online cycle closing looks this many max_ray_length around what changed: the crop's
  /// partition is most of the update's cycle work and grows with its cells, and a new
  /// vertex's neighbours in the partition mostly lie within about a node's spacing of it. A
  /// trade-off: a cycle to a vertex beyond is missed (paths a little longer).
  static constexpr double kOnlineCycleReach = 0.5;
  /// Frontiers processed between two progress reports (BuildOptions::on_progress).
  static constexpr std::size_t kProgressEveryFrontiers = 32;
  void bridgeComponents();
  /// Its first part: the shortest clear straight segments between pieces; only segments
  /// with an end from `first_new` on (an online update's new vertices).
  void bridgeStraight(std::uint32_t first_new = 0);
  /// Ours: the Voronoi partition of the free grid cells among the vertices, for the cycle
  /// closing.
  GridVoronoi gridVoronoi();
  /// The chain vertex a -> grid cells -> vertex b of a meeting, for string pulling.
  std::vector<Vec3> gridChain(const GridVoronoi& voronoi, const map_detail::OccupancyGrid& grid,
                              const GridVoronoi::Meeting& m) const;
  /// Ours: joins the pieces straight bridging left along grid paths.
  void bridgeAlongGridPaths();
  /// Ours: closes cycles along occupancy-grid paths where no straight segment can.
  /// The partition is over `grid` (free_grid_, or a crop of it).
  void closeGridCycles(const GridVoronoi& voronoi, const map_detail::OccupancyGrid& grid);
  /// The occupancy grid of one-margin cells, built on first use, or waited for if a worker
  /// is building it (startFreeGrid).
  const map_detail::OccupancyGrid& freeGrid();
  /// With more than one thread, a worker builds the grid while growth runs: it needs only
  /// the map and the bounds, and growth does not read it.
  void startFreeGrid();
  void buildFreeGrid(std::size_t bytes_per_cell = BuildOptions::kReseedBytesPerCell);
  /// Ours: the enclosed cells of the free grid (inside_fraction > 0), into inside_.
  void markInside();
  /// Ours: the cells whose centre BuildOptions::seen_free calls seen, into inside_.
  void markSeenByOption();
  /// Online, seen space: marks what `seen` saw in inside_; returns the free cells newly
  /// seen, ascending.
  std::vector<std::size_t> markSeen(const SeenFree& seen);
  /// Whether p lies in or beside an enclosed cell of the free grid (inside_fraction); true
  /// when the restriction is off.
  bool insideStructure(const Vec3& p) const;
  /// Whether the segment a-b stays in or beside the enclosed cells (true without the
  /// restriction): the connections our additions make stay inside as the vertices do.
  bool segmentInside(const Vec3& a, const Vec3& b) const;
  /// segmentClearOfObstacles and segmentInside.
  bool connectionAllowed(const Vec3& a, const Vec3& b) const;
  /// The links of growth (parent, gate, child; a node's centre to its origin): clear of
  /// obstacles and, with seen space, in it (a sensor's unknown space is no place for an
  /// edge). The enclosure's inside test leaves them alone, as the paper's growth does.
  bool growthLinkAllowed(const Vec3& a, const Vec3& b) const;
  /// The restriction is to the space seen free (BuildOptions::seen_free, keepToSeenSpace).
  bool seenSpace() const { return seen_space_ || bool(options_.seen_free); }
  double minimumDetour() const;
  /// Graph distances from `source` up to `limit` into dist (touched: entries set).
  void graphDistancesWithin(std::uint32_t source, double limit, std::vector<double>& dist,
                            std::vector<std::uint32_t>& touched) const;
  /// Greedy string pulling of a chain of points (ends: vertices; between: grid cell centres):
  /// from each kept point, the farthest one still in clear view. nullopt if some piece
  /// cannot be made clear.
  std::optional<std::vector<Vec3>> pullString(const std::vector<Vec3>& chain) const;
  /// Adds the route's inner points as gates and links the chain from `from` to `to`.
  void addRoute(std::uint32_t from, const std::vector<Vec3>& route, std::uint32_t to);
  bool limitReached() const;
  /// Expands a root at `start`, the start search's choice, or else at the best point that
  /// sees the map in enough directions; `start` is left at the last point tried.
  bool expandChosenStart(Vec3& start);
  void trace(std::uint32_t fid, const Vec3* candidate, bool expanded,
             const std::vector<std::pair<std::string, double>>& before) const;

  /// Online: the first call; the points of each later one, as updateOnline says.
  bool startOnline();
  void applyNewPoints(const std::vector<Vec3>& added, const KdTreeMap& fresh,
                      const std::vector<std::size_t>& entered);
  /// Online re-seeding's reachability, as the batch re-seeding's flood fill from the nodes
  /// through the free (with the inside restriction, enclosed) cells: forgetReach starts an
  /// update's answers (the nodes' cells reach), reachesGraph searches from a cell until it
  /// meets a cell known to reach or has passed its whole piece; the cells passed keep the
  /// answer for the rest of the update, so a piece is searched about once.
  void forgetReach();
  bool reachesGraph(std::size_t cell);
  /// A free cell of the one-margin grid (enclosed, with the inside restriction): what the
  /// online reach search and cycle closing pass through.
  bool passableCell(std::size_t cell) const;
  /// Cycle closing along grid paths among the vertices in `region`, through its cells.
  void closeGridCyclesWithin(const Aabb& region);
  /// Per block (of `stride` cells, with the cells it offers: none listed, all of them), the
  /// deepest of its offered cells, at least `least_depth` face steps from the occupied cells,
  /// that are free (and enclosed, with the inside restriction) and reached from the graph's
  /// nodes through such cells, as the batch re-seeding's flood fill reaches; at most
  /// `most_tries`, so that a pass's tries are those it would take among all reached cells.
  /// Depths are counted over the block and two cells around it.
  std::vector<std::vector<std::pair<std::uint8_t, std::size_t>>> reseedBlockCells(
      const std::map<std::array<std::size_t, 3>, std::vector<std::size_t>>& blocks,
      std::size_t stride, std::uint8_t least_depth, std::size_t most_tries);
  /// Re-seeding restricted to the given blocks of `stride` grid cells (updateOnline's), each
  /// with the cells it may seed at (none listed: all of them); `entered`, the cells the update
  /// enclosed, hold back the second pass's candidates near them.
  void reseedBlocks(const std::map<std::array<std::size_t, 3>, std::vector<std::size_t>>& blocks,
                    std::size_t stride, const std::vector<std::size_t>& entered);
  /// Drops the vertices flagged in `dead` and the edges flagged in `dropped` (or touching a
  /// dead vertex), renumbering the rest everywhere they are kept.
  void compactGraph(const std::vector<std::uint8_t>& dead,
                    const std::vector<std::uint8_t>& dropped);

  const DistanceMap& map_;
  SkeletonParams params_;
  BuildOptions options_;
  ObstacleField field_;
  PolyhedronStore polyhedra_;
  DirectionMesh mesh_;
  SkeletonGraph graph_;
  std::vector<std::set<std::uint32_t>> adjacency_;
  std::vector<NodeRecord> nodes_;  ///< index == polyhedron id
  std::vector<FrontierRecord> frontiers_;
  std::deque<std::uint32_t> pending_;
  BuildStats stats_;
  std::chrono::steady_clock::time_point started_;
  /// Occupancy grid of one-margin cells, for re-seeding, grid bridging and the grid Voronoi.
  std::optional<map_detail::OccupancyGrid> free_grid_;
  std::future<void> free_grid_ready_;  ///< valid while a worker builds free_grid_
  /// The enclosed cells of free_grid_ (map_detail::enclosedCells), in freeBits()' layout; empty
  /// when inside_fraction is 0. Computed before growth, which it restricts. With seen space
  /// (BuildOptions::seen_free, keepToSeenSpace) the cells seen free instead.
  std::vector<std::uint64_t> inside_;
  /// BuildOptions::threads; casts the rays of a node in parallel, builds free_grid_ aside.
  WorkerPool pool_;
  std::vector<PolyhedronStore::RayScratch> ray_scratch_;
  bool online_ = false;         ///< updateOnline has been called
  bool online_rooted_ = false;  ///< a start node stands
  /// Online: what a failed growth waits for before it may succeed.
  enum class Retry : std::uint8_t {
    Removal,  ///< a polyhedron near it to go (its verification ray or its rays hit one)
    Inside,   ///< the cells about its candidate to become enclosed
    Points,   ///< points near its candidate (a floor, the hits a node needs)
  };
  struct FailedGrowth {
    std::uint32_t frontier;
    Retry retry;
    Vec3 at;  ///< the candidate, or the frontier's centre where verification failed
    /// The polyhedra that stopped its verification, or that the rays of a node refused as
    /// small or absorbed hit: Removal waits for one of these to go (none: a hull that
    /// failed, which waits for any polyhedron near it).
    std::vector<std::uint32_t> blockers;
  };
  /// Why the growth of `frontier` failed, from the counters before and after it; nullopt
  /// for what nothing can change (a candidate beyond the bounds).
  std::optional<FailedGrowth> failedGrowth(std::uint32_t frontier, const Vec3* candidate,
                                           const BuildStats& before,
                                           std::vector<std::uint32_t> blockers) const;
  std::vector<FailedGrowth> failed_;  ///< online: growths that failed, for a later retry
  /// online: the polyhedra the rays of the last node refused as small or absorbed hit
  std::vector<std::uint32_t> ray_blockers_;
  /// online: re-seeding cells that waited for points (none within a ray, no floor below)
  std::set<std::size_t> reseed_waiting_;
  /// online, with the inside restriction: the second re-seeding pass's candidates that cells
  /// newly enclosed near them held back (space still being closed in, which growth may yet
  /// reach); offered again at the next update, one without new points included
  std::set<std::size_t> narrow_unsettled_;
  /// online: per cell, what this update's reachesGraph knows; the cells it has set
  static constexpr std::uint8_t kReachUnknown = 0, kReachYes = 1, kReachNo = 2, kReachSearching = 3;
  std::vector<std::uint8_t> reach_memo_;
  std::vector<std::uint32_t> reach_touched_;             // the grid's cells fit: see its cell limit
  std::optional<map_detail::EnclosureTracker> tracker_;  ///< online: the inside grid's
  bool seen_space_ = false;  ///< online: inside_ holds the cells seen free (keepToSeenSpace)
  std::vector<std::uint64_t> seen_initial_;  ///< online: keepToSeenSpace's, for the first update
  Vec3 online_start_ = Vec3::Zero();
  /// online: how many of graph_'s first vertices have the clearance of the map as it was at
  /// the last settleFinalChecks; per edge so far settled, whether the final check drops it
  std::size_t settled_vertices_ = 0;
  std::vector<std::uint8_t> edge_fails_;
};

}  // namespace skelgraph::detail
