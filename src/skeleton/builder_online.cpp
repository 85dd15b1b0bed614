// Ours: the skeleton of a growing map, kept up to date by local work. New points remove what
// they invalidate: a node whose polyhedron now holds one of them (with its gates and edges),
// a vertex or an edge they come within the margin of. The frontiers that led to what went,
// and those whose growth failed near the change (a floor not seen yet, a direction not yet
// enclosed), grow again; the uncovered space around the change is re-seeded and the pieces
// bridged by straight segments. The inside test's grid takes the points cell by cell.

#include "map/cell_bits.hpp"
#include "map/enclosure.hpp"
#include "skeleton/block_depth.hpp"
#include "skeleton/builder.hpp"
#include "skeleton/floor_check.hpp"
#include "skeleton/vertex_buckets.hpp"
#include "skelgraph/clearance.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <unordered_set>

namespace skelgraph::detail {

namespace {

// Coarse cells of the places that changed: a frontier within one cell's reach of one is
// tried again.
class ChangedCells {
 public:
  explicit ChangedCells(double side) : side_(side) {}
  void insert(const Vec3& p) { cells_.insert(pack(key(p))); }
  bool near(const Vec3& p) const {
    const auto k = key(p);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx)
          if (cells_.count(pack({k[0] + dx, k[1] + dy, k[2] + dz}))) return true;
    return false;
  }

 private:
  using Key = std::array<std::int64_t, 3>;
  Key key(const Vec3& p) const {
    return {std::int64_t(std::floor(p.x() / side_)), std::int64_t(std::floor(p.y() / side_)),
            std::int64_t(std::floor(p.z() / side_))};
  }
  // 21 bits a coordinate: cells of metres over thousands of kilometres.
  static std::uint64_t pack(const Key& k) {
    constexpr std::uint64_t kMask = (std::uint64_t(1) << 21) - 1;
    return (std::uint64_t(k[0]) & kMask) | (std::uint64_t(k[1]) & kMask) << 21 |
           (std::uint64_t(k[2]) & kMask) << 42;
  }
  struct Hash {
    std::size_t operator()(std::uint64_t v) const { return std::size_t(v * 0x9E3779B97F4A7C15ull); }
  };
  double side_;
  std::unordered_set<std::uint64_t, Hash> cells_;
};

}  // namespace

bool SkeletonBuilder::updateOnline(const std::vector<Vec3>& added, const KdTreeMap& fresh,
                                   const SeenFree& seen) {
  // time_limit_s bounds each update; what a cut update left pending grows in the next.
  started_ = std::chrono::steady_clock::now();
  if (!online_) {
    // Both can throw (too many cells, the memory limit): the next call starts over.
    buildFreeGrid(BuildOptions::kOnlineBytesPerCell);
    if (seen_space_) {
      const std::size_t words = (free_grid_->cellCount() + 63) / 64;
      inside_ = seen_initial_.size() == words ? std::move(seen_initial_)
                                              : std::vector<std::uint64_t>(words, 0);
      seen_initial_ = {};
      markSeen(seen);
    } else if (params_.inside_fraction > 0) {
      // The bounds as given, every side open: a growing map's extent is not final, so the
      // batch build's look past a crop's sides and its lower top do not apply.
      const map_detail::EnclosureFaces faces{true, params_.artificial_floor, {}};
      tracker_.emplace(*free_grid_, map_detail::enclosureHitsFor(params_.inside_fraction), faces);
      inside_ = tracker_->inside();
    }
    online_ = true;
    return startOnline();
  }
  const std::vector<std::size_t> occupied = free_grid_->occupy(added);
  std::vector<std::size_t> entered;
  if (tracker_) {
    entered = tracker_->occupied(*free_grid_, occupied);
    inside_ = tracker_->inside();
  } else if (seen_space_) {
    entered = markSeen(seen);
  }
  if (!online_rooted_) return startOnline();
  applyNewPoints(added, fresh, entered);
  // Everything went (a scan that filled the space the graph stood in): start again.
  if (graph_.vertices.empty()) {
    online_rooted_ = false;
    return startOnline();
  }
  settleFinalChecks(&fresh);
  return true;
}

void SkeletonBuilder::settleFinalChecks(const KdTreeMap* fresh) {
  const double m = params_.search_margin;
  if (!fresh) {
    settled_vertices_ = 0;
    edge_fails_.clear();
  }
  // A kept vertex farther from the new points' box than its clearance keeps it.
  const std::optional<Aabb> fresh_box =
      fresh && !fresh->cloud().empty() ? std::optional(boundingBox(fresh->cloud())) : std::nullopt;
  for (std::size_t v = 0; v < graph_.vertices.size(); ++v) {
    Vertex& vertex = graph_.vertices[v];
    if (v >= settled_vertices_) {
      vertex.clearance = field_.distance(vertex.position);
    } else if (fresh_box && fresh_box->distanceTo(vertex.position) < vertex.clearance) {
      vertex.clearance = fresh->distanceUpTo(vertex.position, vertex.clearance);
    }
  }
  settled_vertices_ = graph_.vertices.size();
  // A settled edge that failed fails still (the map only grows); the others were checked
  // against the new points by the update.
  const std::size_t settled_edges = edge_fails_.size();
  edge_fails_.resize(graph_.edges.size(), 0);
  for (std::size_t e = 0; e < graph_.edges.size(); ++e) {
    const Vertex& a = graph_.vertices[graph_.edges[e].source];
    const Vertex& b = graph_.vertices[graph_.edges[e].target];
    const bool segment_fails = e < settled_edges
                                   ? edge_fails_[e] != 0
                                   : !segmentClear(field_, a.position, b.position, m, 0.0);
    edge_fails_[e] = segment_fails || a.clearance < m || b.clearance < m;
  }
}

std::optional<SkeletonBuilder::FailedGrowth> SkeletonBuilder::failedGrowth(
    std::uint32_t frontier, const Vec3* candidate, const BuildStats& before,
    std::vector<std::uint32_t> blockers) const {
  if (!candidate) {
    if (blockers.empty()) return std::nullopt;  // obstacles stopped every try: they stay
    std::sort(blockers.begin(), blockers.end());
    blockers.erase(std::unique(blockers.begin(), blockers.end()), blockers.end());
    return FailedGrowth{frontier, Retry::Removal, frontiers_[frontier].geometry.center,
                        std::move(blockers)};
  }
  const auto grew = [&](std::size_t BuildStats::*counter) {
    return stats_.*counter > before.*counter;
  };
  if (grew(&BuildStats::nodes_rejected_bounds)) return std::nullopt;
  if (grew(&BuildStats::nodes_rejected_small) || grew(&BuildStats::nodes_rejected_absorbed)) {
    // Its rays' hits refused it: only the polyhedra they hit (or those that stopped its
    // verification) going can let them reach farther; hits of the map stay.
    blockers.insert(blockers.end(), ray_blockers_.begin(), ray_blockers_.end());
    if (blockers.empty()) return std::nullopt;
    std::sort(blockers.begin(), blockers.end());
    blockers.erase(std::unique(blockers.begin(), blockers.end()), blockers.end());
    return FailedGrowth{frontier, Retry::Removal, *candidate, std::move(blockers)};
  }
  Retry retry = Retry::Removal;  // a hull that failed: a polyhedron near it to go
  if (grew(&BuildStats::nodes_rejected_outside) || grew(&BuildStats::nodes_rejected_unconnectable))
    retry = Retry::Inside;
  if (grew(&BuildStats::nodes_rejected_floor) || grew(&BuildStats::nodes_rejected_few_black))
    retry = Retry::Points;
  return FailedGrowth{frontier, retry, *candidate, {}};
}

bool SkeletonBuilder::startOnline() {
  std::optional<Vec3> start =
      inside_.empty() ? findStartWhere(map_, field_.bounds(), params_, {})
                      : findStartInside(map_, field_.bounds(), params_, *free_grid_, inside_);
  if (!start || !expandChosenStart(*start)) {
    settleFinalChecks(nullptr);
    return false;
  }
  online_rooted_ = true;
  online_start_ = *start;
  grow();
  if (params_.reseed_spacing > 0) {
    reseedUncovered();
    bridgeStraight();
  }
  settleFinalChecks(nullptr);
  return true;
}

void SkeletonBuilder::forgetReach() {
  if (reach_memo_.empty()) reach_memo_.assign(free_grid_->cellCount(), kReachUnknown);
  for (const std::size_t c : reach_touched_) reach_memo_[c] = kReachUnknown;
  reach_touched_.clear();
  for (const std::size_t c : nodeSeedCells(*free_grid_)) {
    if (reach_memo_[c] != kReachUnknown || !passableCell(c)) continue;
    reach_memo_[c] = kReachYes;
    reach_touched_.push_back(std::uint32_t(c));
  }
}

bool SkeletonBuilder::passableCell(std::size_t cell) const {
  return free_grid_->isFree(cell) && (inside_.empty() || map_detail::testCellBit(inside_, cell));
}

bool SkeletonBuilder::reachesGraph(std::size_t cell) {
  if (reach_memo_[cell] != kReachUnknown) return reach_memo_[cell] == kReachYes;
  if (!passableCell(cell)) return false;
  // Breadth-first until a cell known to reach (a node's), or the whole piece: every cell
  // passed shares the answer.
  const std::size_t first = reach_touched_.size();
  reach_memo_[cell] = kReachSearching;
  reach_touched_.push_back(std::uint32_t(cell));
  bool found = false;
  for (std::size_t head = first; head < reach_touched_.size() && !found; ++head) {
    free_grid_->forEachFaceNeighbour(reach_touched_[head], [&](std::size_t n) {
      if (found) return;
      if (reach_memo_[n] == kReachYes) {
        found = true;
      } else if (reach_memo_[n] == kReachUnknown && passableCell(n)) {
        reach_memo_[n] = kReachSearching;
        reach_touched_.push_back(std::uint32_t(n));
      }
    });
  }
  for (std::size_t k = first; k < reach_touched_.size(); ++k)
    reach_memo_[reach_touched_[k]] = found ? kReachYes : kReachNo;
  return found;
}

void SkeletonBuilder::applyNewPoints(const std::vector<Vec3>& added, const KdTreeMap& fresh,
                                     const std::vector<std::size_t>& entered) {
  // An update without news still settles the narrow pieces that waited for the enclosure,
  // and grows what a limit left pending.
  if (added.empty() && entered.empty() && narrow_unsettled_.empty() && pending_.empty()) return;
  const double m = params_.search_margin;
  std::vector<std::uint8_t> node_dead(nodes_.size(), 0);
  std::vector<std::uint8_t> vertex_dead(graph_.vertices.size(), 0);
  std::vector<std::uint8_t> edge_dropped(graph_.edges.size(), 0);
  // Who keeps each vertex: the node of a node or via vertex, the frontier of a gate.
  std::vector<std::int64_t> node_of(graph_.vertices.size(), -1);
  std::vector<std::int64_t> frontier_of(graph_.vertices.size(), -1);
  for (std::uint32_t n = 0; n < nodes_.size(); ++n) {
    if (polyhedra_.removed(n)) continue;
    node_of[nodes_[n].vertex] = n;
    if (nodes_[n].via_vertex >= 0) node_of[std::size_t(nodes_[n].via_vertex)] = n;
  }
  for (std::uint32_t f = 0; f < frontiers_.size(); ++f) {
    if (frontiers_[f].gate >= 0 && !polyhedra_.removed(frontiers_[f].owner))
      frontier_of[std::size_t(frontiers_[f].gate)] = f;
  }
  std::set<std::uint32_t> reopen;  // ordered: the growth order is deterministic
  const auto kill_gate_of = [&](std::uint32_t f) {
    FrontierRecord& fr = frontiers_[f];
    if (fr.gate < 0) return;
    vertex_dead[std::size_t(fr.gate)] = 1;
    fr.gate = -1;
    if (!polyhedra_.removed(fr.owner) && !node_dead[fr.owner]) reopen.insert(f);
  };
  std::vector<std::uint32_t> doomed;
  const auto doom = [&](std::uint32_t n) {
    if (!node_dead[n]) {
      node_dead[n] = 1;
      doomed.push_back(n);
    }
  };

  // Nodes whose polyhedron now holds a point.
  // Points beyond the bounds by more than a ray touch no polyhedron and no block of the
  // grid; they stay out of the box of the change.
  const Vec3 beyond = Vec3::Constant(params_.max_ray_length + 1);
  const Aabb reachable{field_.bounds().min - beyond, field_.bounds().max + beyond};
  Aabb box{Vec3::Constant(HUGE_VAL), Vec3::Constant(-HUGE_VAL)};
  for (const Vec3& p : added) {
    if (!reachable.contains(p)) continue;
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
    for (const std::uint32_t n : polyhedra_.containing(p)) doom(n);
  }
  // Vertices and edges the points come within the margin of.
  if (!added.empty()) {
    const Vec3 pad = Vec3::Constant(m);
    const Aabb reach{box.min - pad, box.max + pad};
    const auto meets = [&](const Vec3& a, const Vec3& b) {
      const Vec3 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
      return (lo.array() <= reach.max.array()).all() && (hi.array() >= reach.min.array()).all();
    };
    for (std::uint32_t v = 0; v < graph_.vertices.size(); ++v) {
      const Vec3& p = graph_.vertices[v].position;
      if (!meets(p, p) || fresh.distanceUpTo(p, 2 * m) >= m) continue;
      if (node_of[v] >= 0) {
        doom(std::uint32_t(node_of[v]));
      } else if (frontier_of[v] >= 0) {
        kill_gate_of(std::uint32_t(frontier_of[v]));
      } else {
        vertex_dead[v] = 1;
      }
    }
    for (std::size_t e = 0; e < graph_.edges.size(); ++e) {
      const auto [a, b] = std::pair(graph_.edges[e].source, graph_.edges[e].target);
      const Vec3& pa = graph_.vertices[a].position;
      const Vec3& pb = graph_.vertices[b].position;
      if (!meets(pa, pb) || segmentClear(fresh, pa, pb, m, 0.0)) continue;
      edge_dropped[e] = 1;
      // A gate without one of its two links stands for nothing: its frontier grows again.
      for (const std::uint32_t v : {a, b})
        if (frontier_of[v] >= 0) kill_gate_of(std::uint32_t(frontier_of[v]));
      // A node's link to its via vertex (its children's links start there): without it the
      // children hang off a vertex the node no longer reaches, so the node goes.
      if (node_of[a] >= 0 && node_of[a] == node_of[b]) doom(std::uint32_t(node_of[a]));
    }
  }

  // The doomed nodes go with their vertices, their polyhedra and the gates on their
  // frontiers; the frontier each grew from grows again.
  for (std::size_t i = 0; i < doomed.size(); ++i) {
    const std::uint32_t n = doomed[i];
    NodeRecord& node = nodes_[n];
    polyhedra_.remove(n);
    ++stats_.nodes_removed;
    vertex_dead[node.vertex] = 1;
    if (node.via_vertex >= 0) vertex_dead[std::size_t(node.via_vertex)] = 1;
    for (const std::uint32_t f : node.frontiers) {
      if (frontiers_[f].gate >= 0) vertex_dead[std::size_t(frontiers_[f].gate)] = 1;
      frontiers_[f].gate = -1;
      reopen.erase(f);
    }
    // Only while the frontier's gate is still this node's (a later child or loop may
    // stand on it since).
    if (node.growth_frontier >= 0 && node.growth_gate >= 0 &&
        frontiers_[std::size_t(node.growth_frontier)].gate == node.growth_gate)
      kill_gate_of(std::uint32_t(node.growth_frontier));
  }
  // Gates left with one link (a loop's, to a node that went) grow again from their frontier;
  // the inner vertices of a route (a bridge's, a cycle's) left so go, until none is left.
  for (bool again = true; again;) {
    again = false;
    std::vector<std::uint32_t> degree(graph_.vertices.size(), 0);
    for (std::size_t e = 0; e < graph_.edges.size(); ++e) {
      const Edge& edge = graph_.edges[e];
      if (edge_dropped[e] || vertex_dead[edge.source] || vertex_dead[edge.target]) continue;
      ++degree[edge.source];
      ++degree[edge.target];
    }
    for (std::uint32_t v = 0; v < graph_.vertices.size(); ++v) {
      if (vertex_dead[v] || degree[v] > 1) continue;
      if (frontier_of[v] >= 0) {
        kill_gate_of(std::uint32_t(frontier_of[v]));
        again = true;
      } else if (node_of[v] < 0) {
        vertex_dead[v] = 1;
        again = true;
      }
    }
  }
  compactGraph(vertex_dead, edge_dropped);
  const std::size_t kept_vertices = graph_.vertices.size();

  // Frontiers whose growth failed near a change: the new points, the cells newly enclosed.
  // Growths that failed near a change of what they lacked: a polyhedron within reach of
  // their rays gone, enclosed cells beside their candidate, points within a ray of it.
  const auto near_removed = [&](const Vec3& p) {
    return std::any_of(doomed.begin(), doomed.end(), [&](std::uint32_t n) {
      const double reach = polyhedra_[n].outer_radius + params_.max_expansion_ray_length;
      return (polyhedra_[n].center - p).squaredNorm() <= reach * reach;
    });
  };
  ChangedCells new_inside(2 * free_grid_->resolution());
  for (const std::size_t c : entered) new_inside.insert(free_grid_->center(c));
  std::vector<FailedGrowth> still_failed;
  for (const FailedGrowth& failed : failed_) {
    const FrontierRecord& fr = frontiers_[failed.frontier];
    if (fr.gate >= 0 || polyhedra_.removed(fr.owner)) continue;
    const bool changed =
        (failed.retry == Retry::Removal &&
         (failed.blockers.empty()
              ? near_removed(failed.at)
              : std::any_of(failed.blockers.begin(), failed.blockers.end(),
                            [&](std::uint32_t n) { return node_dead[n] != 0; }))) ||
        (failed.retry == Retry::Inside && new_inside.near(failed.at)) ||
        (failed.retry == Retry::Points && !added.empty() &&
         fresh.distanceUpTo(failed.at, params_.max_ray_length) < params_.max_ray_length);
    if (changed) {
      reopen.insert(failed.frontier);
    } else {
      still_failed.push_back(failed);
    }
  }
  failed_ = std::move(still_failed);
  for (const std::uint32_t f : reopen) pending_.push_back(f);
  grow();

  if (params_.reseed_spacing > 0) {
    // The blocks of newly enclosed cells (with the inside restriction: the space the points
    // closed in), else those within a ray of the new points.
    const map_detail::OccupancyGrid& grid = *free_grid_;
    const std::size_t stride = reseedStride();
    // Block -> the cells that may seed there: with the inside restriction, its newly
    // enclosed cells (the rest of the block was offered before; too little clearance stays
    // so, and a polyhedron or a vertex in view mostly stays: one that a later update removes
    // leaves that space to the frontiers that grow again); else every cell (an empty list).
    std::map<std::array<std::size_t, 3>, std::vector<std::size_t>> blocks;
    const auto clampToGrid = [&](const Vec3& p) {
      return Vec3(p.cwiseMax(grid.bounds().min).cwiseMin(grid.bounds().max));
    };
    if (!inside_.empty()) {
      for (const std::size_t c : entered) {
        const auto at = grid.coords(c);
        blocks[{at[0] / stride, at[1] / stride, at[2] / stride}].push_back(c);
      }
      // Cells a try left waiting for points (none within a ray yet, no floor seen below)
      // that now have some near.
      for (auto it = reseed_waiting_.begin(); it != reseed_waiting_.end();) {
        if (fresh.distanceUpTo(grid.center(*it), params_.max_ray_length) >=
            params_.max_ray_length) {
          ++it;
          continue;
        }
        const auto at = grid.coords(*it);
        blocks[{at[0] / stride, at[1] / stride, at[2] / stride}].push_back(*it);
        it = reseed_waiting_.erase(it);
      }
      // The second pass's candidates that the enclosure changing near them held back.
      for (const std::size_t c : narrow_unsettled_) {
        const auto at = grid.coords(c);
        blocks[{at[0] / stride, at[1] / stride, at[2] / stride}].push_back(c);
      }
    } else if ((box.min.array() <= box.max.array()).all()) {
      const Vec3 pad = Vec3::Constant(params_.max_ray_length);
      const auto first = grid.cellOf(clampToGrid(box.min - pad));
      const auto last = grid.cellOf(clampToGrid(box.max + pad));
      if (first && last) {
        const auto a = grid.coords(*first), b = grid.coords(*last);
        for (std::size_t z = a[2] / stride; z <= b[2] / stride; ++z)
          for (std::size_t y = a[1] / stride; y <= b[1] / stride; ++y)
            for (std::size_t x = a[0] / stride; x <= b[0] / stride; ++x) blocks[{x, y, z}];
      }
    }
    reseedBlocks(blocks, stride, entered);
    bridgeStraight(std::uint32_t(kept_vertices));
  }
  // What straight segments could not join, along grid paths (a search over the grid, so
  // only while pieces are apart).
  const bool graph_changed = !doomed.empty() || graph_.vertices.size() > kept_vertices;
  if (params_.reseed_spacing > 0 && graph_changed && graph_.connectedComponents() > 1)
    bridgeAlongGridPaths();

  // Cycles along grid paths, among the vertices near what changed: the new vertices and the
  // places of the nodes that went.
  if (params_.loop_stretch > 0) {
    Aabb changed{Vec3::Constant(HUGE_VAL), Vec3::Constant(-HUGE_VAL)};
    const auto take = [&](const Vec3& p) {
      changed.min = changed.min.cwiseMin(p);
      changed.max = changed.max.cwiseMax(p);
    };
    for (std::size_t v = kept_vertices; v < graph_.vertices.size(); ++v)
      take(graph_.vertices[v].position);
    for (const std::uint32_t n : doomed) take(nodes_[n].origin);
    if ((changed.min.array() <= changed.max.array()).all()) {
      const Vec3 pad = Vec3::Constant(kOnlineCycleReach * params_.max_ray_length);
      closeGridCyclesWithin(Aabb{changed.min - pad, changed.max + pad});
    }
  }
}

void SkeletonBuilder::closeGridCyclesWithin(const Aabb& region) {
  const map_detail::OccupancyGrid& grid = *free_grid_;
  const auto& dims = grid.dims();
  std::array<std::size_t, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    const auto i = std::size_t(a);
    const double r = grid.resolution(), origin = grid.bounds().min[a];
    lo[i] =
        std::size_t(std::clamp(std::floor((region.min[a] - origin) / r), 0.0, double(dims[i] - 1)));
    hi[i] =
        std::size_t(std::clamp(std::floor((region.max[a] - origin) / r), 0.0, double(dims[i] - 1)));
  }
  // A crop of the grid to the region: the partition's tables follow the region, not the map.
  const map_detail::OccupancyGrid local = grid.crop(lo, hi);
  // The passable cells of the crop (passableCell), a row of up to 64 cells at a time.
  std::vector<std::uint64_t> passable = local.freeBits();
  if (!inside_.empty()) {
    const std::size_t row = hi[0] - lo[0] + 1;
    for (std::size_t z = lo[2]; z <= hi[2]; ++z)
      for (std::size_t y = lo[1]; y <= hi[1]; ++y) {
        const std::size_t from = grid.index(lo[0], y, z);
        const std::size_t to = local.index(0, y - lo[1], z - lo[2]);
        for (std::size_t x = 0; x < row; x += 64) {
          const std::size_t count = std::min<std::size_t>(64, row - x);
          const std::uint64_t outside = ~map_detail::cellBitsAt(inside_, from + x, count);
          map_detail::clearCellBits(passable, to + x, count, outside);
        }
      }
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sources;
  for (std::uint32_t v = 0; v < graph_.vertices.size(); ++v) {
    const auto cell = grid.cellOf(graph_.vertices[v].position);
    if (!cell) continue;
    const auto c = grid.coords(*cell);
    if (c[0] >= lo[0] && c[0] <= hi[0] && c[1] >= lo[1] && c[1] <= hi[1] && c[2] >= lo[2] &&
        c[2] <= hi[2])
      sources.emplace_back(std::uint32_t(local.index(c[0] - lo[0], c[1] - lo[1], c[2] - lo[2])), v);
  }
  if (sources.size() < 2) return;
  const GridVoronoi voronoi(local, sources, &pool_, &passable);
  closeGridCycles(voronoi, local);
}

void SkeletonBuilder::compactGraph(const std::vector<std::uint8_t>& dead,
                                   const std::vector<std::uint8_t>& dropped) {
  constexpr std::uint32_t kGone = 0xffffffffu;
  std::vector<std::uint32_t> new_id(graph_.vertices.size(), kGone);
  std::vector<Vertex> vertices;
  for (std::uint32_t v = 0; v < graph_.vertices.size(); ++v) {
    if (dead[v]) continue;
    new_id[v] = std::uint32_t(vertices.size());
    vertices.push_back(graph_.vertices[v]);
  }
  std::vector<Edge> edges;
  // The settled edges and vertices keep their order: what survives of them is settled still.
  std::vector<std::uint8_t> edge_fails;
  for (std::size_t e = 0; e < graph_.edges.size(); ++e) {
    Edge edge = graph_.edges[e];
    if (dropped[e] || dead[edge.source] || dead[edge.target]) continue;
    edge.source = new_id[edge.source];
    edge.target = new_id[edge.target];
    edges.push_back(edge);
    if (e < edge_fails_.size()) edge_fails.push_back(edge_fails_[e]);
  }
  settled_vertices_ =
      std::size_t(std::count(dead.begin(), dead.begin() + std::ptrdiff_t(settled_vertices_), 0));
  edge_fails_ = std::move(edge_fails);
  graph_.vertices = std::move(vertices);
  graph_.edges = std::move(edges);
  adjacency_.assign(graph_.vertices.size(), {});
  for (const Edge& e : graph_.edges) {
    adjacency_[e.source].insert(e.target);
    adjacency_[e.target].insert(e.source);
  }
  const auto renumber = [&](std::int64_t& v) {
    if (v >= 0) v = new_id[std::size_t(v)] == kGone ? -1 : std::int64_t(new_id[std::size_t(v)]);
  };
  for (std::uint32_t n = 0; n < nodes_.size(); ++n) {
    NodeRecord& node = nodes_[n];
    renumber(node.via_vertex);
    renumber(node.growth_gate);
    if (node.growth_gate < 0) node.growth_frontier = -1;  // the link to its parent went
    if (!polyhedra_.removed(n)) node.vertex = new_id[node.vertex];
  }
  for (FrontierRecord& fr : frontiers_) renumber(fr.gate);
}

std::vector<std::vector<std::pair<std::uint8_t, std::size_t>>> SkeletonBuilder::reseedBlockCells(
    const std::map<std::array<std::size_t, 3>, std::vector<std::size_t>>& blocks,
    std::size_t stride, std::uint8_t least_depth, std::size_t most_tries) {
  const map_detail::OccupancyGrid& grid = *free_grid_;
  const auto& dims = grid.dims();
  std::vector<std::vector<std::pair<std::uint8_t, std::size_t>>> block_cells;
  constexpr std::size_t kPad = 2;  // cells of box around a block for its depths
  std::vector<std::size_t> offered;
  std::vector<std::uint8_t> depth;
  std::vector<std::pair<std::uint8_t, std::size_t>> ranked;
  forgetReach();
  for (const auto& [block, cells] : blocks) {
    std::array<std::size_t, 3> lo{}, hi{}, blo{}, bhi{};
    bool empty = false;
    for (std::size_t a = 0; a < 3; ++a) {
      blo[a] = block[a] * stride;
      if (blo[a] >= dims[a]) empty = true;
      bhi[a] = std::min(dims[a] - 1, blo[a] + stride - 1);
      lo[a] = blo[a] >= kPad ? blo[a] - kPad : 0;
      hi[a] = std::min(dims[a] - 1, bhi[a] + kPad);
    }
    if (empty) continue;
    offered.clear();
    if (cells.empty()) {
      for (std::size_t z = blo[2]; z <= bhi[2]; ++z)
        for (std::size_t y = blo[1]; y <= bhi[1]; ++y)
          for (std::size_t x = blo[0]; x <= bhi[0]; ++x) offered.push_back(grid.index(x, y, z));
    } else {
      offered = cells;
      std::sort(offered.begin(), offered.end());  // a cell may come twice (held back, waiting)
      offered.erase(std::unique(offered.begin(), offered.end()), offered.end());
    }
    std::erase_if(offered, [&](std::size_t c) { return !passableCell(c); });
    if (offered.empty()) continue;
    rankByDepth(grid, lo, hi, offered, depth, ranked);
    std::vector<std::pair<std::uint8_t, std::size_t>> kept;
    for (const auto& entry : ranked) {
      if (kept.size() == most_tries || entry.first < least_depth) break;
      if (reachesGraph(entry.second)) kept.push_back(entry);
    }
    if (!kept.empty()) block_cells.push_back(std::move(kept));
  }
  return block_cells;
}

// The batch re-seeding's passes over the given blocks: in each, the deepest of its offered
// cells that the pass's rule takes, the best of all blocks first; and, as the graph grows
// around what it keeps, only where no vertex is in clear view.
void SkeletonBuilder::reseedBlocks(
    const std::map<std::array<std::size_t, 3>, std::vector<std::size_t>>& blocks,
    std::size_t stride, const std::vector<std::size_t>& entered) {
  const map_detail::OccupancyGrid& grid = *free_grid_;
  // With the inside restriction, the second pass too. A narrow piece beside space still
  // being enclosed is often the edge of a room that the next scans close and growth reaches:
  // it waits until the enclosure around it settles (no cell newly enclosed in the coarse
  // cells of a ray's side around it). Without the restriction every block near the new
  // points would be tried at every update, and nothing tells a settled piece.
  const bool inside = !inside_.empty();
  std::vector<ReseedRule> rules{wideReseedRule()};
  if (inside) rules.push_back(narrowReseedRule());
  std::uint8_t least_depth = 255;
  std::size_t most_tries = 0;
  for (const ReseedRule& rule : rules) {
    least_depth = std::min(least_depth, rule.min_depth);
    most_tries = std::max(most_tries, rule.max_tries);
  }
  const auto block_cells = reseedBlockCells(blocks, stride, least_depth, most_tries);
  // Space a vertex already sees is served (the graph grew around it before): only unseen
  // space is seeded, or every update would add roots beside the graph it keeps.
  std::set<std::size_t>* waiting = inside ? &reseed_waiting_ : nullptr;
  std::set<std::size_t> unsettled;
  ChangedCells new_inside(params_.max_ray_length);
  for (const std::size_t c : entered) new_inside.insert(grid.center(c));
  std::vector<std::pair<std::uint8_t, std::size_t>> open;
  std::vector<std::pair<double, std::size_t>> candidates;
  for (const ReseedRule& rule : rules) {
    VertexView view(params_.max_ray_length);
    candidates.clear();
    for (const auto& cells : block_cells) {
      open = cells;
      // A cell clear beyond a ray waits for points in the first pass only: the second skips
      // none that the first would take.
      const auto candidate =
          blockCandidate(grid, open, rule, view, rule.only_unseen ? nullptr : waiting);
      if (!candidate) continue;
      if (rule.only_unseen && new_inside.near(grid.center(candidate->second))) {
        unsettled.insert(candidate->second);
        continue;
      }
      candidates.push_back(*candidate);
    }
    if (!seedCandidates(grid, candidates, rule, true, view, waiting)) {
      // A limit cut the update: what the second pass had left to try is offered again.
      if (inside)
        for (const auto& cells : block_cells)
          for (const auto& entry : cells) narrow_unsettled_.insert(entry.second);
      return;
    }
  }
  narrow_unsettled_ = std::move(unsettled);
}

BuildResult SkeletonBuilder::onlineResult() const {
  BuildResult result;
  SkeletonGraph graph = graph_;
  BuildStats stats = stats_;
  // finish's checks, as the last update settled them.
  assert(edge_fails_.size() == graph.edges.size() && settled_vertices_ == graph.vertices.size());
  std::vector<Edge> kept;
  kept.reserve(graph.edges.size());
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    if (edge_fails_[e]) {
      ++stats.edges_removed_final_check;
    } else {
      kept.push_back(graph.edges[e]);
    }
  }
  graph.edges = std::move(kept);
  dropIsolated(graph, stats, result);
  GraphMeta& meta = result.graph.meta;
  meta.bounds = field_.bounds();
  meta.start = online_start_;
  meta.complete = pending_.empty();  // a limit cut the last update short otherwise
  meta.params = paramValuesJson(params_);
  meta.stats = stats.named();
  return result;
}

}  // namespace skelgraph::detail
