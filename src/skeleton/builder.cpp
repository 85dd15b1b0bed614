#include "skeleton/builder.hpp"

#include "map/cell_bits.hpp"
#include "map/enclosure.hpp"
#include "map/occupancy_grid.hpp"
#include "skeleton/floor_check.hpp"
#include "skeleton/geometry.hpp"
#include "skeleton/verification.hpp"
#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace skelgraph::detail {

namespace {

std::string formatPoint(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

Vec3 facetCentroid(const Polyhedron& poly, std::uint32_t f) {
  const auto& t = poly.facets[f];
  return (poly.vertices[t[0]] + poly.vertices[t[1]] + poly.vertices[t[2]]) / 3.0;
}

// Vertex ids in cubic buckets of `side` m: every vertex within `side` of a point lies in the
// 27 buckets around the point's own (visited in a fixed order, ids in the order added).
class VertexBuckets {
 public:
  explicit VertexBuckets(double side) : side_(side) {}
  void add(const Vec3& p, std::uint32_t id) { buckets_[key(p)].push_back(id); }
  template <class Visit>
  void forEachNear(const Vec3& p, Visit&& visit) const {
    const auto c = key(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = buckets_.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == buckets_.end()) continue;
          for (const std::uint32_t id : it->second) visit(id);
        }
  }

 private:
  std::array<std::int64_t, 3> key(const Vec3& p) const {
    return {std::int64_t(std::floor(p.x() / side_)), std::int64_t(std::floor(p.y() / side_)),
            std::int64_t(std::floor(p.z() / side_))};
  }
  double side_;
  std::map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>> buckets_;
};

// The grid Voronoi keeps per cell a label, a record of depth, queue place and parent's
// place (three entries), a queue entry and a visited bit.
static_assert(BuildOptions::kReseedBytesPerCell >=
              plan::OccupancyGrid::kOwnBytesPerCell + 5 * 4 + 1);

}  // namespace

SkeletonBuilder::SkeletonBuilder(const DistanceMap& map, const Aabb& bounds,
                                 const SkeletonParams& params, const BuildOptions& options)
    : map_(map),
      params_(params),
      options_(options),
      field_(map, bounds, params_),
      polyhedra_(PolyhedronStore::forBuild(bounds, params_.max_ray_length)),
      mesh_(makeDirectionMesh(params_.sampling_density)),
      pool_(options.threads),
      ray_scratch_(std::size_t(pool_.size())) {}

std::uint32_t SkeletonBuilder::addVertex(VertexKind kind, const Vec3& p) {
  adjacency_.emplace_back();
  return graph_.addVertex(kind, p);
}

bool SkeletonBuilder::linked(std::uint32_t a, std::uint32_t b) const {
  return adjacency_[a].count(b) > 0;
}

void SkeletonBuilder::link(std::uint32_t a, std::uint32_t b) {
  if (a == b || linked(a, b)) return;
  adjacency_[a].insert(b);
  adjacency_[b].insert(a);
  graph_.addEdge(a, b);
}

std::uint32_t SkeletonBuilder::viaVertex(std::uint32_t node_id) {
  if (nodes_[node_id].via_vertex < 0) {
    const auto v = addVertex(VertexKind::Gate, nodes_[node_id].origin);
    nodes_[node_id].via_vertex = v;
    link(nodes_[node_id].vertex, v);
    ++stats_.intermediate_vertices;
  }
  return std::uint32_t(nodes_[node_id].via_vertex);
}

bool SkeletonBuilder::pointClear(const Vec3& p) const {
  return field_.isClear(p);
}

bool SkeletonBuilder::segmentClearOfObstacles(const Vec3& a, const Vec3& b) const {
  return segmentClear(field_, a, b, params_.search_margin);
}

bool SkeletonBuilder::floorOk(const Vec3& p, double reference_floor, double* floor_out) const {
  const auto h = floorHeightBelow(field_, p, params_.max_ray_length);
  if (!h) return false;
  if (std::isfinite(reference_floor) && std::abs(*h - reference_floor) > params_.max_height_diff) {
    return false;
  }
  if (floor_out) *floor_out = *h;
  return true;
}

std::optional<std::pair<SkeletonBuilder::Growth, Vec3>> SkeletonBuilder::verifyWithFallbacks(
    std::uint32_t frontier_id) {
  const FrontierRecord& fr = frontiers_[frontier_id];
  const Polyhedron& poly = polyhedra_[fr.owner];
  const Frontier& g = fr.geometry;
  const std::uint32_t pf = g.projection_facet;
  std::vector<std::pair<Vec3, Vec3>> tries = {{g.center, g.normal},
                                              {facetCentroid(poly, pf), g.normal},
                                              {g.center, poly.normals[pf]},
                                              {facetCentroid(poly, pf), poly.normals[pf]}};
  for (auto f : g.neighbour_facets) {
    tries.emplace_back(facetCentroid(poly, f), g.normal);
    tries.emplace_back(facetCentroid(poly, f), poly.normals[f]);
  }
  // Ours, tried first: leave along the mean direction of the region's white rays, from where
  // that direction crosses the polyhedron's surface. Those rays ran free, so this works where
  // a frontier of a few tilted facets (narrow corridors) points at the ceiling. On the 60 m
  // maze, before re-seeding, 45 of 400 cells stayed unreached with it first, 61 with it last.
  bool has_open = false;
  if (g.open_direction.squaredNorm() > 0.5) {
    if (const auto nearest = poly.crossing(g.open_direction)) {
      tries.insert(tries.begin(), {poly.center + *nearest * g.open_direction, g.open_direction});
      has_open = true;
    }
  }
  for (std::size_t i = 0; i < tries.size(); ++i) {
    // A try equal to an earlier one fails as it did (a one-facet frontier's normal is its
    // facet's, so half of its tries repeat): skip it.
    const auto same = [&](const auto& t) { return t == tries[i]; };
    if (std::any_of(tries.begin(), tries.begin() + std::ptrdiff_t(i), same)) continue;
    if (auto candidate =
            verifyFrontierDirection(field_, polyhedra_, params_, tries[i].first, tries[i].second)) {
      if (i > (has_open ? 1u : 0u)) ++stats_.frontiers_fallback_used;
      if (has_open && i == 0) ++stats_.frontiers_open_direction_used;
      return std::make_pair(Growth{frontier_id, tries[i].first, tries[i].second}, *candidate);
    }
  }
  return std::nullopt;
}

// The authors never check node-gate segments; we check every one and repair what we can:
// move the gate along the verification ray, or route through the parent's initial position.
std::optional<SkeletonBuilder::LinkPlan> SkeletonBuilder::planLink(const NodeRecord& parent,
                                                                   const Growth& growth,
                                                                   const Vec3& child) const {
  const Vec3 moved = growth.gate_origin + 2 * params_.search_margin * growth.direction;
  const std::pair<Vec3, bool> gates[] = {{growth.gate_origin, false}, {moved, true}};
  for (const auto& [gate, is_moved] : gates) {
    if (!field_.bounds().contains(gate) || !insideStructure(gate) || !pointClear(gate)) continue;
    if (params_.floor_check && !floorHeightBelow(field_, gate, params_.max_ray_length)) continue;
    if (!segmentClearOfObstacles(gate, child)) continue;
    if (segmentClearOfObstacles(parent.position, gate)) return LinkPlan{gate, false, is_moved};
    if ((parent.position - parent.origin).norm() > 1e-9 &&
        segmentClearOfObstacles(parent.position, parent.origin) &&
        segmentClearOfObstacles(parent.origin, gate)) {
      return LinkPlan{gate, true, is_moved};
    }
  }
  return std::nullopt;
}

// Node expansion (paper Alg. 1 lines 9-19; docs/algorithm.md "Expanding one node").
bool SkeletonBuilder::expandNode(const Vec3& origin, const std::optional<Growth>& growth) {
  const bool root = !growth;
  const double m = params_.search_margin;
  NodeRecord parent;
  std::uint32_t parent_id = 0;
  if (!root) {
    parent_id = frontiers_[growth->frontier].owner;
    parent = nodes_[parent_id];
  }
  if (!field_.bounds().contains(origin)) {
    ++stats_.nodes_rejected_bounds;
    return false;
  }
  if (!insideStructure(origin)) {
    ++stats_.nodes_rejected_outside;
    return false;
  }
  double floor_z = std::nan("");
  if (params_.floor_check) {
    const double reference = root ? std::nan("") : parent.floor_z;
    bool ok = floorOk(origin, reference, &floor_z);
    if (ok && !root) {
      const Vec3& fc = frontiers_[growth->frontier].geometry.center;
      ok = floorOk(0.5 * (origin + fc), reference, nullptr) &&
           floorOk(0.5 * (fc + parent.position), reference, nullptr);
    }
    if (!ok) {
      ++stats_.nodes_rejected_floor;
      return false;
    }
  }

  const NodeRays rays = castNodeRays(field_, polyhedra_, mesh_, origin, params_.max_ray_length,
                                     params_.open_plane_hit_fraction * params_.max_ray_length,
                                     RayWorkers{&pool_, &ray_scratch_});
  if (rays.black_count < 4) {
    ++stats_.nodes_rejected_few_black;
    return false;
  }
  Vec3 centre = Vec3::Zero();
  for (const auto& v : rays.vertices)
    if (v.black) centre += v.position;
  centre /= double(rays.black_count);
  double radius = 0;
  for (const auto& v : rays.vertices) radius += (v.position - centre).norm();
  radius /= double(rays.vertices.size());
  const bool has_white = rays.black_count < rays.vertices.size();
  // A root (the start, a re-seed) is kept however small: it stands in free space that no
  // polyhedron covers, and a small node there serves queries that no other vertex sees (the
  // rule is for growth, where a small child adds little beside its parent).
  if (!root && !has_white && radius < params_.min_node_radius) {
    ++stats_.nodes_rejected_small;
    return false;
  }
  if (!root) {
    // Absorption: every black vertex hit the same thing (the map, or one polyhedron).
    auto what = [](const RayVertex& v) {
      return v.target == HitTarget::Polyhedron ? std::int64_t(v.polyhedron) : -1;
    };
    std::optional<std::int64_t> first;
    bool same = true;
    for (const auto& v : rays.vertices) {
      if (!v.black) continue;
      if (!first) first = what(v);
      same = same && what(v) == *first;
    }
    if (same) {
      ++stats_.nodes_rejected_absorbed;
      return false;
    }
  }

  // Centre rectification (paper Alg. 1 line 19), unless the mean of the black vertices is
  // not clear (an L-shaped region can put it next to a wall).
  Vec3 position = centre;
  bool kept_at_origin = false;
  if (!field_.bounds().contains(centre) || !insideStructure(centre) || !pointClear(centre) ||
      polyhedra_.near(centre, 0.0)) {
    position = origin;
    kept_at_origin = true;
  }
  std::optional<LinkPlan> plan;
  if (!root) {
    plan = planLink(parent, *growth, position);
    if (!plan && !kept_at_origin) {
      plan = planLink(parent, *growth, origin);
      if (plan) {
        position = origin;
        kept_at_origin = true;
      }
    }
    if (!plan) {
      ++stats_.nodes_rejected_unconnectable;
      return false;
    }
  }

  auto shape = buildNodeShape(rays, mesh_, params_, [&](const Vec3& p) {
    return field_.distanceUpTo(p, 3 * m) > 2 * m && !polyhedra_.near(p, 2 * m);
  });
  if (!shape) {
    ++stats_.nodes_rejected_hull;
    return false;
  }

  // Commit the node, its polyhedron, its gate and connections, its frontiers.
  if (kept_at_origin) ++stats_.centres_kept_at_origin;
  const auto node_id = std::uint32_t(nodes_.size());
  NodeRecord record;
  record.origin = origin;
  record.position = position;
  record.vertex = addVertex(VertexKind::Node, position);
  record.floor_z = floor_z;
  record.parent = root ? -1 : int(parent_id);
  nodes_.push_back(record);
  polyhedra_.add(std::move(shape->polyhedron));

  if (!root) {
    const auto gate = addVertex(VertexKind::Gate, plan->gate);
    frontiers_[growth->frontier].gate = gate;
    if (plan->gate_moved) ++stats_.gates_moved;
    if (plan->via_parent_origin) {
      link(viaVertex(parent_id), gate);
    } else {
      link(nodes_[parent_id].vertex, gate);
    }
    link(gate, record.vertex);
    nodes_[node_id].growth_gate = gate;
    nodes_[node_id].growth_frontier = growth->frontier;
  }
  for (auto& fr : shape->frontiers) {
    const auto fid = std::uint32_t(frontiers_.size());
    ++stats_.frontiers_created;
    if (fr.blind) ++stats_.frontiers_blind;
    frontiers_.push_back(FrontierRecord{node_id, std::move(fr), -1});
    nodes_[node_id].frontiers.push_back(fid);
    pending_.push_back(fid);
  }
  formCycles(node_id, rays, growth);
  return true;
}

bool SkeletonBuilder::onFacets(const Vec3& p, const Polyhedron& poly,
                               const std::vector<std::uint32_t>& facets) const {
  const double tolerance = 2 * params_.search_margin;
  for (auto f : facets) {
    const auto& t = poly.facets[f];
    const Vec3& a = poly.vertices[t[0]];
    if (std::abs((p - a).dot(poly.normals[f])) > tolerance) continue;
    if (projectsInsideTriangle(p, a, poly.vertices[t[1]], poly.vertices[t[2]])) return true;
  }
  return false;
}

std::optional<std::uint32_t> SkeletonBuilder::frontierAt(std::uint32_t polyhedron,
                                                         const Vec3& p) const {
  for (auto fid : nodes_[polyhedron].frontiers) {
    if (onFacets(p, polyhedra_[polyhedron], frontiers_[fid].geometry.facets)) return fid;
  }
  return std::nullopt;
}

// Cycle formation (paper Sec. IV-E; docs/algorithm.md "Cycle formation").
void SkeletonBuilder::formCycles(std::uint32_t node_id, const NodeRays& rays,
                                 const std::optional<Growth>& growth) {
  struct Tally {
    std::size_t hits = 0;
    std::vector<Vec3> points;
  };
  std::map<std::uint32_t, Tally> tallies;  // ordered: deterministic
  const std::int64_t growth_frontier = growth ? std::int64_t(growth->frontier) : -1;
  for (const auto& v : rays.vertices) {
    if (!v.black || v.target != HitTarget::Polyhedron) continue;
    if (growth_frontier >= 0 && v.polyhedron == frontiers_[std::size_t(growth_frontier)].owner &&
        onFacets(v.position, polyhedra_[v.polyhedron],
                 frontiers_[std::size_t(growth_frontier)].geometry.facets)) {
      continue;
    }
    const auto fid = frontierAt(v.polyhedron, v.position);
    if (!fid || std::int64_t(*fid) == growth_frontier) continue;
    tallies[*fid].hits++;
    tallies[*fid].points.push_back(v.position);
  }
  std::vector<std::pair<std::uint32_t, std::size_t>> candidates;
  for (const auto& [fid, tally] : tallies) {
    Vec3 mean = Vec3::Zero();
    for (const auto& p : tally.points) mean += p;
    mean /= double(tally.points.size());
    double spread = 0;
    for (const auto& p : tally.points) spread = std::max(spread, (p - mean).norm());
    if (tally.hits >= std::size_t(params_.min_loop_creation_threshold) ||
        spread > params_.min_flowback_creation_radius_threshold) {
      candidates.emplace_back(fid, tally.hits);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });

  const NodeRecord& node = nodes_[node_id];
  for (const auto& [fid, hits] : candidates) {
    FrontierRecord& fr = frontiers_[fid];
    const NodeRecord& owner = nodes_[fr.owner];
    // Already neighbours through some gate (the growth gate or an earlier loop)?
    bool redundant = false;
    for (auto g : adjacency_[node.vertex]) redundant = redundant || linked(g, owner.vertex);
    if (redundant) {
      ++stats_.loops_refused_redundant;
      continue;
    }
    const Vec3 end =
        fr.gate >= 0 ? graph_.vertices[std::size_t(fr.gate)].position : fr.geometry.center;
    bool ok = true;
    if (fr.gate < 0) {
      ok = field_.bounds().contains(end) && insideStructure(end) && pointClear(end) &&
           (!params_.floor_check || floorHeightBelow(field_, end, params_.max_ray_length));
    }
    ok = ok && segmentClearOfObstacles(node.position, end) &&
         segmentClearOfObstacles(owner.position, end);
    if (!ok) {
      ++stats_.loops_refused_blocked;
      continue;
    }
    std::uint32_t gate;
    if (fr.gate >= 0) {
      gate = std::uint32_t(fr.gate);
    } else {
      gate = addVertex(VertexKind::Gate, end);
      fr.gate = gate;  // the frontier is used up: it will not grow a node any more
      ++stats_.frontiers_consumed_by_loops;
    }
    link(node.vertex, gate);
    link(owner.vertex, gate);
    ++stats_.loops_formed;
  }
}

void SkeletonBuilder::trace(std::uint32_t fid, const Vec3* candidate, bool expanded,
                            const std::vector<std::pair<std::string, double>>& before) const {
  const Frontier& g = frontiers_[fid].geometry;
  std::ostringstream s;
  s.precision(3);
  s << "frontier " << fid << " of node " << frontiers_[fid].owner << ": " << g.facets.size()
    << " facets" << (g.blind ? " (blind)" : "") << ", centre " << formatPoint(g.center)
    << ", normal " << formatPoint(g.normal) << " -> ";
  if (!candidate) {
    s << "invalid";
  } else {
    s << "candidate " << formatPoint(*candidate) << (expanded ? ": node " : ": rejected");
    if (expanded) s << nodes_.size() - 1;
    const auto after = stats_.named();
    for (std::size_t i = 0; i < after.size(); ++i) {
      if (after[i].second != before[i].second) s << " " << after[i].first;
    }
  }
  options_.on_trace(s.str());
}

bool SkeletonBuilder::limitReached() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  return nodes_.size() >= std::size_t(params_.max_nodes) ||
         (params_.time_limit_s > 0 && elapsed > params_.time_limit_s);
}

bool SkeletonBuilder::grow() {
  std::size_t processed = 0;
  while (!pending_.empty()) {
    if (limitReached()) return false;
    const auto fid = pending_.front();
    pending_.pop_front();
    if (frontiers_[fid].gate >= 0) continue;  // consumed by a loop
    auto verified = verifyWithFallbacks(fid);
    const auto before = options_.on_trace ? stats_.named() : decltype(stats_.named()){};
    bool expanded = false;
    if (!verified) {
      ++stats_.frontiers_invalid;
    } else {
      expanded = expandNode(verified->second, verified->first);
    }
    if (options_.on_trace) trace(fid, verified ? &verified->second : nullptr, expanded, before);
    if (options_.on_progress && ++processed % kProgressEveryFrontiers == 0) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
      options_.on_progress(BuildProgress{nodes_.size(), pending_.size(), elapsed});
    }
  }
  return true;
}

// Candidates are free points connected to the graph through free space: a flood fill over
// an occupancy grid with cells of one margin, from the cells of the nodes (with the inside
// restriction, through the enclosed cells only). Cells that small cannot straddle a wall
// (two centres a diagonal apart cannot both be a margin from a surface between them), so
// the space behind a wall is never seeded. The grid is cut into blocks of k cells a side
// (k = reseed_spacing / margin), and a block's candidate is its reached cell farthest from
// the occupied cells that no polyhedron holds yet (the middle of whatever room or passage
// the block holds, where a fixed lattice point missed rooms it did not fall into).
//
// Two passes. The first takes candidates with clearance of at least 2 margins, the middle
// of rooms and corridors, in order of decreasing clearance. The second takes what is left
// down to 1.05 margins, but only where no vertex is in clear view within max_ray_length:
// the narrow pieces of free space that no vertex serves (an OctoMap's free space between
// unknown voxels, a niche behind a door), not the crannies beside a vertex.
//
// The first pass skips cells within 2 margins of a polyhedron; the second only those a
// polyhedron holds: a cranny beside a polyhedron that no vertex sees (behind furniture, up
// under a cluttered ceiling) is what it is for, and its own view test is the filter.
bool SkeletonBuilder::reseedUncovered() {
  const double m = params_.search_margin;
  const plan::OccupancyGrid& grid = freeGrid();
  std::vector<std::size_t> seeds;
  for (const NodeRecord& n : nodes_) {
    if (const auto c = grid.cellOf(n.position)) seeds.push_back(*c);
  }
  // Only through the enclosed cells, with the restriction on: what lies beyond an open
  // scan's mouth is not seeded.
  const plan::CellBytes reached =
      inside_.empty() ? grid.reachableFrom(seeds) : grid.reachableWithin(seeds, inside_);
  // Face steps to the occupied cells: one step (a face neighbour is occupied) leaves less
  // than a margin and a half at the centre, two about two margins.
  const plan::CellBytes depth = grid.stepsToOccupied();
  const auto stride = std::size_t(std::max(1.0, std::round(params_.reseed_spacing / m)));
  if (!reseedPass(grid, reached, depth, stride, 2, 2 * m, false)) return false;
  return reseedPass(grid, reached, depth, stride, 1, kNarrowReseedClearance * m, true);
}

bool SkeletonBuilder::reseedPass(const plan::OccupancyGrid& grid, const plan::CellBytes& reached,
                                 const plan::CellBytes& depth, std::size_t stride,
                                 std::uint8_t min_depth, double min_clearance, bool only_unseen) {
  const double m = params_.search_margin;
  const auto& dims = grid.dims();
  const double served = only_unseen ? 0.0 : 2 * m;  // distance to a polyhedron that serves
  const std::size_t max_tries = only_unseen ? kNarrowReseedTriesPerBlock : kReseedTriesPerBlock;
  // Vertices in buckets of max_ray_length, for "a vertex in clear view"; those added by the
  // pass go in as they come.
  const double reach = params_.max_ray_length;
  VertexBuckets buckets(reach);
  std::size_t bucketed = 0;
  const auto sees_a_vertex = [&](const Vec3& p) {
    for (; bucketed < graph_.vertices.size(); ++bucketed)
      buckets.add(graph_.vertices[bucketed].position, std::uint32_t(bucketed));
    std::vector<std::pair<double, std::uint32_t>> near;
    buckets.forEachNear(p, [&](std::uint32_t v) {
      const double d = (graph_.vertices[v].position - p).norm();
      if (d <= reach) near.emplace_back(d, v);
    });
    std::sort(near.begin(), near.end());
    for (const auto& [d, v] : near)
      if (segmentClearOfObstacles(p, graph_.vertices[v].position)) return true;
    return false;
  };
  std::vector<std::pair<double, Vec3>> candidates;
  std::vector<std::pair<std::uint8_t, std::uint32_t>> open;  // (depth, cell) of one block
  for (std::size_t bz = 0; bz < dims[2]; bz += stride) {
    for (std::size_t by = 0; by < dims[1]; by += stride) {
      for (std::size_t bx = 0; bx < dims[0]; bx += stride) {
        open.clear();
        for (std::size_t z = bz; z < std::min(dims[2], bz + stride); ++z)
          for (std::size_t y = by; y < std::min(dims[1], by + stride); ++y)
            for (std::size_t x = bx; x < std::min(dims[0], bx + stride); ++x) {
              const std::size_t cell = grid.index(x, y, z);
              if (depth[cell] >= min_depth && reached[cell]) open.emplace_back(depth[cell], cell);
            }
        // Deepest first (ties: the lower cell). Most blocks lie in polyhedra already built,
        // and the loop below skips those (the store only grows): a block split by walls
        // (rooms seen through a door) still seeds the part no polyhedron reached. A few
        // tries per block bound the cost.
        const auto tries = std::min(open.size(), max_tries);
        std::partial_sort(open.begin(), open.begin() + std::ptrdiff_t(tries), open.end(),
                          [](const auto& a, const auto& b) {
                            return a.first > b.first || (a.first == b.first && a.second < b.second);
                          });
        for (std::size_t k = 0; k < tries; ++k) {
          const Vec3 p = grid.center(open[k].second);
          if (polyhedra_.near(p, served)) continue;
          // The second pass looks on past the cells a vertex sees (a block split by walls
          // into pieces one of which a vertex serves).
          if (only_unseen && sees_a_vertex(p)) continue;
          const double clearance = field_.distanceUpTo(p, params_.max_ray_length);
          if (clearance >= min_clearance && clearance < params_.max_ray_length)
            candidates.emplace_back(clearance, p);
          break;
        }
      }
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [c, p] : candidates) {
    if (polyhedra_.near(p, served)) continue;
    if (only_unseen && sees_a_vertex(p)) continue;
    if (params_.floor_check && !floorHeightBelow(field_, p, params_.max_ray_length)) continue;
    ++stats_.reseeds_tried;
    if (!expandNode(p, std::nullopt)) continue;
    ++stats_.reseeds_grown;
    if (!grow()) return false;
  }
  return true;
}

// Joins components pairwise by the shortest clear segment between their vertices (within
// max_ray_length + max_expansion_ray_length), until no pair can be joined.
void SkeletonBuilder::bridgeComponents() {
  const double reach = params_.max_ray_length + params_.max_expansion_ray_length;
  std::vector<std::uint32_t> component;
  const std::size_t pieces = graph_.connectedComponents(&component);
  if (pieces > 1) {
    // Pairs of vertices of different pieces within reach, found through buckets of `reach`
    // cells (linear in the vertices, where all pairs were quadratic), shortest first. Taking
    // each clear one that joins two pieces not yet joined (union-find) is the same as joining
    // the globally shortest clear pair again and again, in one pass.
    VertexBuckets buckets(reach);
    for (std::uint32_t v = 0; v < component.size(); ++v)
      buckets.add(graph_.vertices[v].position, v);
    std::vector<std::tuple<double, std::uint32_t, std::uint32_t>> pairs;
    for (std::uint32_t a = 0; a < component.size(); ++a) {
      const Vec3& pa = graph_.vertices[a].position;
      buckets.forEachNear(pa, [&](std::uint32_t z) {
        if (z <= a || component[a] == component[z]) return;
        const double d = (graph_.vertices[z].position - pa).norm();
        if (d <= reach) pairs.emplace_back(d, a, z);
      });
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<std::uint32_t> root(pieces);
    for (std::uint32_t k = 0; k < pieces; ++k) root[k] = k;
    const auto find = [&](std::uint32_t k) {
      while (root[k] != k) k = root[k] = root[root[k]];
      return k;
    };
    for (const auto& [d, a, z] : pairs) {
      const std::uint32_t ra = find(component[a]), rz = find(component[z]);
      if (ra == rz) continue;
      if (!segmentClearOfObstacles(graph_.vertices[a].position, graph_.vertices[z].position))
        continue;
      link(a, z);
      ++stats_.bridges_added;
      root[std::max(ra, rz)] = std::min(ra, rz);
    }
  }
  bridgeAlongGridPaths();
}

// Cycle closing skips detours shorter than one ray length: in cluttered 3D space (caves)
// nearly every pair of close vertices is joined by a path a little longer than stretch
// times their distance, and closing all of those makes the graph dense (espeleo_cave: 47k
// edges for 4.5k vertices) without shortening any long path by much.
double SkeletonBuilder::minimumDetour() const {
  return params_.max_ray_length;
}

void SkeletonBuilder::buildFreeGrid() {
  const double m = params_.search_margin;
  free_grid_.emplace(field_, field_.bounds(), m, m, std::size_t(1) << 31,
                     options_.memory_limit_bytes, BuildOptions::kReseedBytesPerCell);
}

bool SkeletonBuilder::insideStructure(const Vec3& p) const {
  return inside_.empty() || plan::testPointBit(*free_grid_, inside_, p);
}

void SkeletonBuilder::startFreeGrid() {
  if (pool_.size() < 2 || free_grid_ || free_grid_ready_.valid()) return;
  if (params_.reseed_spacing <= 0 && params_.loop_stretch <= 0) return;  // never needed
  free_grid_ready_ = pool_.runAside([this] { buildFreeGrid(); });
}

const plan::OccupancyGrid& SkeletonBuilder::freeGrid() {
  if (free_grid_ready_.valid()) free_grid_ready_.get();  // rethrows what the build threw
  if (!free_grid_) buildFreeGrid();
  return *free_grid_;
}

void SkeletonBuilder::graphDistancesWithin(std::uint32_t source, double limit,
                                           std::vector<double>& dist,
                                           std::vector<std::uint32_t>& touched) const {
  for (auto t : touched) dist[t] = HUGE_VAL;
  touched.clear();
  if (dist.size() < graph_.vertices.size()) dist.resize(graph_.vertices.size(), HUGE_VAL);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[source] = 0;
  touched.push_back(source);
  open.emplace(0.0, source);
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u] || d > limit) continue;
    for (auto w : adjacency_[u]) {
      const double nd = d + (graph_.vertices[u].position - graph_.vertices[w].position).norm();
      if (nd < dist[w] && nd <= limit) {
        if (dist[w] == HUGE_VAL) touched.push_back(w);
        dist[w] = nd;
        open.emplace(nd, w);
      }
    }
  }
}

std::optional<std::vector<Vec3>> SkeletonBuilder::pullString(const std::vector<Vec3>& chain) const {
  std::vector<Vec3> route{chain.front()};
  for (std::size_t i = 0; i + 1 < chain.size();) {
    std::size_t j = chain.size() - 1;
    while (j > i + 1 && !segmentClearOfObstacles(route.back(), chain[j])) --j;
    if (!segmentClearOfObstacles(route.back(), chain[j]) ||
        (j + 1 < chain.size() && !pointClear(chain[j]))) {
      return std::nullopt;
    }
    route.push_back(chain[j]);
    i = j;
  }
  return route;
}

void SkeletonBuilder::addRoute(std::uint32_t from, const std::vector<Vec3>& route,
                               std::uint32_t to) {
  std::uint32_t prev = from;
  for (std::size_t k = 1; k + 1 < route.size(); ++k) {
    const auto gate = addVertex(VertexKind::Gate, route[k]);
    ++stats_.intermediate_vertices;
    link(prev, gate);
    prev = gate;
  }
  link(prev, to);
}

GridVoronoi SkeletonBuilder::gridVoronoi() {
  const plan::OccupancyGrid& grid = freeGrid();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sources;
  sources.reserve(graph_.vertices.size());
  for (std::uint32_t v = 0; v < graph_.vertices.size(); ++v) {
    if (const auto cell = grid.cellOf(graph_.vertices[v].position))
      sources.emplace_back(std::uint32_t(*cell), v);
  }
  return GridVoronoi(grid, sources, &pool_, inside_.empty() ? nullptr : &inside_);
}

std::vector<Vec3> SkeletonBuilder::gridChain(const GridVoronoi& voronoi,
                                             const GridVoronoi::Meeting& m) const {
  const plan::OccupancyGrid& grid = *free_grid_;
  std::vector<Vec3> chain{graph_.vertices[m.a].position};
  const auto to_a = voronoi.pathToSource(m.cell_a);
  for (auto it = to_a.rbegin(); it != to_a.rend(); ++it) chain.push_back(grid.center(*it));
  for (const std::uint32_t c : voronoi.pathToSource(m.cell_b)) chain.push_back(grid.center(c));
  chain.push_back(graph_.vertices[m.b].position);
  return chain;
}

// What straight segments cannot join (a pocket behind two corners) is joined along a path
// through the re-seeding's occupancy grid: a breadth-first search from the cells of the
// first component's vertices to the nearest cell holding a vertex of another piece, then
// string-pulled. Every edge added is checked like all others. The search is one for all
// pieces: once a piece is joined, its vertices' cells become sources and the same search
// goes on (one pass over the grid, not one per piece).
void SkeletonBuilder::bridgeAlongGridPaths() {
  const plan::OccupancyGrid& grid = freeGrid();
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> component;
  if (graph_.connectedComponents(&component) <= 1) return;
  std::uint32_t main = component[nodes_[0].vertex];
  // Visited cells, as bits: the search reads these for every neighbour (a cache-resident
  // 70 KB on the 60 m maze). Each visited cell keeps the move that reached it (kSource for
  // a source) in a byte, 0.6 MB where parent indices took 2.3 MB; the bytes of unvisited
  // cells are never read, so they are left uninitialised.
  constexpr std::uint8_t kSource = 0xff;
  const auto reached_by = std::make_unique_for_overwrite<std::uint8_t[]>(grid.cellCount());
  const auto& dims = grid.dims();
  const auto nx = std::ptrdiff_t(dims[0]), nxy = std::ptrdiff_t(dims[0] * dims[1]);
  plan::CellBits visited(grid.cellCount(), std::size_t(nxy + nx + 64));
  // With the inside restriction, the free cells outside the enclosed space count as visited
  // from the start: the search (and so every bridge) stays inside.
  if (!inside_.empty()) visited.setLeftOut(grid.freeBits(), inside_);
  const auto visit = [&](std::uint32_t c, std::uint8_t move) {
    reached_by[c] = move;
    visited.testAndSet(c);
  };
  // Free cell -> a vertex of another piece (the first one, as the map's emplace kept), and
  // the cells that have one: the flag is what the search reads for every cell it visits.
  std::map<std::uint32_t, std::uint32_t> target_at;
  plan::CellBits is_target(grid.cellCount(), std::size_t(nxy + nx + 64));
  std::vector<std::uint32_t> queue;
  // The search passes nearly every free cell (maze60: 351.6 k of 351.7 k before it meets the
  // one piece it can reach): room for all at once, not a copy at every doubling.
  queue.reserve(grid.freeCount());
  const auto add_sources_and_targets = [&] {
    for (const auto& [cell, v] : target_at) is_target.clear(cell);
    target_at.clear();
    for (std::uint32_t v = 0; v < component.size(); ++v) {
      const auto cell = grid.cellOf(graph_.vertices[v].position);
      if (!cell || !grid.isFree(*cell)) continue;
      const auto c = std::uint32_t(*cell);
      if (component[v] != main) {
        if (!visited.test(c) && target_at.emplace(c, v).second) is_target.testAndSet(c);
      } else if (!visited.test(c)) {
        visit(c, kSource);
        queue.push_back(c);
      }
    }
  };
  add_sources_and_targets();
  std::size_t head = 0;
  const std::uint32_t* open = grid.openMovesData();
  for (;;) {
    std::uint32_t found = kNone;
    for (; head < queue.size() && found == kNone; ++head) {
      const std::uint32_t cell = queue[head];
      const auto c = std::ptrdiff_t(cell);
      // The queue jumps through memory: fetch the masks of cells a little ahead (the misses
      // were most of the search's time).
      if (head + 16 < queue.size()) __builtin_prefetch(open + queue[head + 16]);
      // The face moves (bits 4, 10, 12, 13, 15, 21: -z, -y, -x, +x, +y, +z) to cells not
      // visited yet, in move order, as forEachFaceNeighbour visits them.
      const std::uint32_t row = visited.threeAt(c);
      const std::uint32_t seen =
          std::uint32_t(visited.test(c - nxy)) << 4 | std::uint32_t(visited.test(c - nx)) << 10 |
          (row & 1u) << 12 | ((row >> 2) & 1u) << 13 | std::uint32_t(visited.test(c + nx)) << 15 |
          std::uint32_t(visited.test(c + nxy)) << 21;
      for (std::uint32_t fresh = open[cell] & plan::OccupancyGrid::kFaceMoveBits & ~seen;
           fresh != 0; fresh &= fresh - 1) {
        const auto move = std::countr_zero(fresh);
        const auto next = std::uint32_t(c + grid.moveOffset(std::size_t(move)));
        visit(next, std::uint8_t(move));
        queue.push_back(next);
        if (found == kNone && is_target.test(std::ptrdiff_t(next))) found = next;
      }
    }
    if (found == kNone) return;
    // Cells from the piece's vertex back to a source cell (a vertex of the main component).
    const std::uint32_t from = target_at.at(found);
    std::vector<Vec3> cells{graph_.vertices[from].position};
    std::uint32_t cell = found;
    while (reached_by[cell] != kSource) {
      cell = std::uint32_t(std::ptrdiff_t(cell) - grid.moveOffset(reached_by[cell]));
      cells.push_back(grid.center(cell));
    }
    // The nearest main-component vertex in clear view of the source cell (nearest first, so
    // that usually one segment test decides).
    std::vector<std::pair<double, std::uint32_t>> candidates;
    for (std::uint32_t v = 0; v < component.size(); ++v) {
      if (component[v] == main)
        candidates.emplace_back((graph_.vertices[v].position - cells.back()).norm(), v);
    }
    std::sort(candidates.begin(), candidates.end());
    const auto seen = std::find_if(candidates.begin(), candidates.end(), [&](const auto& c) {
      return segmentClearOfObstacles(graph_.vertices[c.second].position, cells.back());
    });
    if (seen == candidates.end()) return;
    const std::uint32_t to = seen->second;
    cells.push_back(graph_.vertices[to].position);
    const auto route = pullString(cells);
    if (!route) return;  // cannot be made clear: give up on bridging
    addRoute(from, *route, to);
    ++stats_.bridges_added;
    ++stats_.grid_bridges_added;
    if (graph_.connectedComponents(&component) <= 1) return;
    main = component[nodes_[0].vertex];
    add_sources_and_targets();  // the joined piece's cells search on from here
  }
}

// Cycles that no straight segment closes (a door beside which the skeleton passed, a
// corridor around a corner) are found on the grid's Voronoi partition of the vertices:
// where two regions touch, their vertices are neighbours in free space; when the graph
// joins them only by a path longer than loop_stretch times the string-pulled grid path
// between them, that path becomes a chain of edges. Candidates are taken shortest first,
// and graph distances see the edges added. The partition takes 26-connected steps. Face
// steps only (city-block regions) gave better query ratios on the generated scenes (maze
// worst 1.40 -> 1.32), but their fewer meetings cost coverage on the real maps (hku_hall
// 90.5 -> 88.3 %, geb079.bt 88.5 -> 87.0 %), and a query that finds no path is worse than
// a longer one.
void SkeletonBuilder::closeGridCycles(const GridVoronoi& voronoi) {
  const double stretch = params_.loop_stretch;
  const double min_detour = minimumDetour();
  const double longest_step = std::sqrt(3.0) * free_grid_->resolution();
  std::vector<double> dist;
  std::vector<std::uint32_t> touched;
  for (const GridVoronoi::Meeting& m : voronoi.meetings()) {
    const std::uint32_t a = m.a, b = m.b;
    if (linked(a, b)) continue;
    const Vec3& pa = graph_.vertices[a].position;
    const Vec3& pb = graph_.vertices[b].position;
    // The pulled path is at least |pa - pb| and at most steps * longest_step (plus the
    // ends), so the graph distance decides most pairs before any path is built.
    const double upper = (double(m.steps) + 2) * longest_step;
    graphDistancesWithin(a, std::max(stretch * upper, upper + min_detour), dist, touched);
    const double direct = (pa - pb).norm();
    if (dist[b] <= std::max(stretch * direct, direct + min_detour)) continue;
    const auto route = pullString(gridChain(voronoi, m));
    if (!route) continue;
    double length = 0;
    for (std::size_t k = 1; k < route->size(); ++k)
      length += ((*route)[k] - (*route)[k - 1]).norm();
    if (dist[b] <= std::max(stretch * length, length + min_detour)) continue;
    addRoute(a, *route, b);
    ++stats_.grid_cycles_added;
  }
}

void SkeletonBuilder::finish(BuildResult& result) {
  const double m = params_.search_margin;
  for (auto& v : graph_.vertices) v.clearance = field_.distance(v.position);
  // Every connection was checked when it was made; this final pass guarantees it.
  std::vector<Edge> kept;
  kept.reserve(graph_.edges.size());
  for (const Edge& e : graph_.edges) {
    const Vec3& a = graph_.vertices[e.source].position;
    const Vec3& b = graph_.vertices[e.target].position;
    if (graph_.vertices[e.source].clearance < m || graph_.vertices[e.target].clearance < m ||
        !segmentClear(field_, a, b, m, 0.0)) {
      ++stats_.edges_removed_final_check;
      continue;
    }
    kept.push_back(e);
  }
  graph_.edges = std::move(kept);
  // A vertex without connections helps no query (a re-seeded root whose growth found
  // nothing and that no clear segment could bridge): drop it and renumber.
  std::vector<std::uint32_t> degree(graph_.vertices.size(), 0);
  for (const Edge& e : graph_.edges) {
    ++degree[e.source];
    ++degree[e.target];
  }
  if (graph_.vertices.size() > 1) {
    std::vector<std::uint32_t> new_id(graph_.vertices.size());
    std::vector<Vertex> vertices;
    for (std::uint32_t v = 0; v < graph_.vertices.size(); ++v) {
      new_id[v] = std::uint32_t(vertices.size());
      if (degree[v] > 0) {
        vertices.push_back(graph_.vertices[v]);
      } else {
        ++stats_.isolated_vertices_dropped;
      }
    }
    for (Edge& e : graph_.edges) {
      e.source = new_id[e.source];
      e.target = new_id[e.target];
    }
    std::erase_if(result.polyhedra,
                  [&](const NodePolyhedron& p) { return degree[p.vertex_id] == 0; });
    for (auto& p : result.polyhedra) p.vertex_id = new_id[p.vertex_id];
    graph_.vertices = std::move(vertices);
  }
  result.graph = std::move(graph_);
}

BuildResult SkeletonBuilder::run(std::optional<Vec3> start_given) {
  started_ = std::chrono::steady_clock::now();
  const double m = params_.search_margin;
  double inside_s = -1;
  if (params_.inside_fraction > 0) {
    // Growth asks at every node whether it is inside, and the start search too: the grid
    // comes first.
    const auto t0 = std::chrono::steady_clock::now();
    inside_ =
        plan::enclosedCells(freeGrid(), plan::enclosureHitsFor(params_.inside_fraction),
                            plan::EnclosureFaces::ofBuild(field_.bounds(), params_.artificial_floor,
                                                          options_.map_extent, m));
    inside_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  double start_search_s = -1;
  if (!start_given) {
    const auto t0 = std::chrono::steady_clock::now();
    start_given = inside_.empty()
                      ? findStartWhere(map_, field_.bounds(), params_, {})
                      : findStartInside(map_, field_.bounds(), params_, *free_grid_, inside_);
    start_search_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!start_given) {
      std::ostringstream s;
      s << "no free start point found: no point of the bounds has clearance above "
           "search_margin "
        << m << " m" << (params_.floor_check ? " with a floor below it" : "")
        << (inside_.empty() ? "" : " inside the space the map encloses")
        << "; give one with a start position";
      throw std::invalid_argument(s.str());
    }
  }
  const Vec3 start = *start_given;
  if (!field_.bounds().contains(start)) {
    throw std::invalid_argument("start " + formatPoint(start) + " is outside the bounds");
  }
  if (field_.distance(start) < m) {
    std::ostringstream s;
    s << "start " << formatPoint(start) << " is inside an obstacle: clearance "
      << field_.distance(start) << " m is below search_margin " << m << " m";
    throw std::invalid_argument(s.str());
  }
  if (!insideStructure(start)) {
    std::ostringstream s;
    s << "start " << formatPoint(start) << " is not inside the space the map encloses: fewer than "
      << plan::enclosureHitsFor(params_.inside_fraction) << " of " << plan::kEnclosureDirections
      << " directions meet an obstacle before the sides of the bounds (inside_fraction "
      << params_.inside_fraction << "); give a start inside the scan, or inside_fraction=0 to "
      << "grow in all free space";
    throw std::invalid_argument(s.str());
  }
  if (!expandNode(start, std::nullopt)) {
    // Each reason with the parameter that helps (a root is never refused as small or
    // absorbed).
    const std::string why =
        stats_.nodes_rejected_floor
            ? "no floor below it within max_ray_length (for free flight set floor_check=false; "
              "for a scan without ground, artificial_floor=true)"
        : stats_.nodes_rejected_few_black
            ? "fewer than 4 of its rays hit anything within max_ray_length (raise "
              "max_ray_length, or start nearer the map)"
            : "its polyhedron could not be built (start elsewhere, or change sampling_density)";
    throw std::invalid_argument("the start node at " + formatPoint(start) +
                                " could not be expanded: " + why);
  }
  startFreeGrid();
  // Phase timings: where the expansion time goes, for users and benchmarks.
  std::vector<std::pair<std::string, double>> phases;
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&](const char* name) {
    const auto now = std::chrono::steady_clock::now();
    phases.emplace_back(name, std::chrono::duration<double>(now - clock).count());
    clock = now;
  };
  if (inside_s >= 0) phases.emplace_back("inside", inside_s);
  bool complete = grow();
  lap("growth");
  if (complete && params_.reseed_spacing > 0) {
    complete = reseedUncovered();
    lap("reseed");
    bridgeComponents();
    lap("bridge");
  }
  if (params_.loop_stretch > 0) {
    const GridVoronoi voronoi = gridVoronoi();
    lap("grid_voronoi");
    closeGridCycles(voronoi);
    lap("close_cycles");
  }
  BuildResult result;
  if (options_.keep_polyhedra) {
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      const Polyhedron& p = polyhedra_[i];
      result.polyhedra.push_back(NodePolyhedron{nodes_[i].vertex, p.center, p.vertices, p.facets});
    }
  }
  finish(result);
  GraphMeta& meta = result.graph.meta;
  meta.bounds = field_.bounds();
  meta.start = start;
  meta.complete = complete;
  meta.params = paramValuesJson(params_);
  meta.stats = stats_.named();
  lap("finish");
  // The start search is timed apart, as the pipeline always reported it.
  meta.timings_s.emplace_back(
      "expansion",
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() -
          std::max(0.0, start_search_s));
  for (auto& [name, seconds] : phases) meta.timings_s.emplace_back("expansion." + name, seconds);
  if (start_search_s >= 0)
    meta.timings_s.insert(meta.timings_s.begin(), {"start_search", start_search_s});
  return result;
}

}  // namespace skelgraph::detail

namespace skelgraph {

BuildResult buildSkeleton(const DistanceMap& map, const Aabb& bounds,
                          const std::optional<Vec3>& start, const SkeletonParams& params,
                          const BuildOptions& options) {
  params.validate();
  if (!bounds.isValid()) throw std::invalid_argument("bounds are empty or inverted");
  if (options.threads < 1 || options.threads > kMaxBuildThreads) {
    throw std::invalid_argument("threads must be in [1, " + std::to_string(kMaxBuildThreads) +
                                "], not " + std::to_string(options.threads));
  }
  detail::SkeletonBuilder builder(map, bounds, params, options);
  return builder.run(start);
}

}  // namespace skelgraph
