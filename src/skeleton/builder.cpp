// The paper's method (Alg. 1): growth from the start node, frontier by frontier, with the
// checks of each new node and connection; then the run of a whole build and its final pass.
// Our additions run after the growth, each in its own file with the parameter that turns it
// off: builder_reseed.cpp (reseed_spacing), builder_bridge.cpp (with the re-seeding),
// builder_cycles.cpp (loop_stretch), and builder_free_grid.cpp, the grid they share and the
// inside restriction (inside_fraction).

#include "skeleton/builder.hpp"

#include "map/enclosure.hpp"
#include "skeleton/floor_check.hpp"
#include "skeleton/geometry.hpp"
#include "skeleton/verification.hpp"
#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace skelgraph::detail {

namespace {

// A node needs this many of its rays to hit the map within max_ray_length (the paper's
// "black" rays): fewer give no polyhedron worth the name.
constexpr int kMinBlackRays = 4;

std::string formatPoint(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

Vec3 facetCentroid(const Polyhedron& poly, std::uint32_t f) {
  const auto& t = poly.facets[f];
  return (poly.vertices[t[0]] + poly.vertices[t[1]] + poly.vertices[t[2]]) / 3.0;
}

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
    std::uint32_t frontier_id, std::vector<std::uint32_t>* blockers) {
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
    if (auto candidate = verifyFrontierDirection(field_, polyhedra_, params_, tries[i].first,
                                                 tries[i].second, blockers)) {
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
    if (!growthLinkAllowed(gate, child)) continue;
    if (growthLinkAllowed(parent.position, gate)) return LinkPlan{gate, false, is_moved};
    if ((parent.position - parent.origin).norm() > 1e-9 &&
        growthLinkAllowed(parent.position, parent.origin) &&
        growthLinkAllowed(parent.origin, gate)) {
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
  if (rays.black_count < kMinBlackRays) {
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
  // Online, a node refused for its rays' hits waits for a polyhedron they hit to go.
  const auto note_ray_blockers = [&] {
    if (!online_) return;
    ray_blockers_.clear();
    for (const auto& v : rays.vertices)
      if (v.black && v.target == HitTarget::Polyhedron) ray_blockers_.push_back(v.polyhedron);
  };
  if (!root && !has_white && radius < params_.min_node_radius) {
    ++stats_.nodes_rejected_small;
    note_ray_blockers();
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
      note_ray_blockers();
      return false;
    }
  }

  // Centre rectification (paper Alg. 1 line 19), unless the mean of the black vertices is
  // not clear (an L-shaped region can put it next to a wall).
  Vec3 position = centre;
  bool kept_at_origin = false;
  if (!field_.bounds().contains(centre) || !insideStructure(centre) || !pointClear(centre) ||
      polyhedra_.near(centre, 0.0) || (seenSpace() && !segmentInside(centre, origin))) {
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
    ok = ok && connectionAllowed(node.position, end) && connectionAllowed(owner.position, end);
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

bool SkeletonBuilder::expandChosenStart(Vec3& start) {
  if (expandNode(start, std::nullopt)) return true;
  // The point of largest clearance can lie in open space that no ray of a node reaches
  // across (open ground under a high ceiling): then the best point that sees the map in
  // enough directions, as a node must; with floor checks first one within half a ray of
  // the floor (where the floor fills a wide cone of its rays; higher, over open ground, a
  // few compass directions may meet the map where too few of the node's rays do).
  const auto seeing = [&](double floor_reach) {
    return findStartWhere(
        map_, field_.bounds(), params_, [&](const Vec3& p) { return insideStructure(p); },
        [&](const Vec3& p) {
          return (floor_reach <= 0 || floorHeightBelow(field_, p, floor_reach)) &&
                 enclosedByMap(field_, p, params_.max_ray_length, kMinBlackRays);
        });
  };
  std::vector<double> reaches;
  if (params_.floor_check) reaches.push_back(0.5 * params_.max_ray_length);
  reaches.push_back(0);
  std::vector<Vec3> tried{start};
  for (double reach : reaches) {
    const std::optional<Vec3> other = seeing(reach);
    if (!other || std::find(tried.begin(), tried.end(), *other) != tried.end()) continue;
    tried.push_back(*other);
    start = *other;
    if (expandNode(start, std::nullopt)) return true;
  }
  return false;
}

bool SkeletonBuilder::limitReached() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  // Online, the records of removed nodes stay: only the standing ones count.
  return nodes_.size() - stats_.nodes_removed >= std::size_t(params_.max_nodes) ||
         (params_.time_limit_s > 0 && elapsed > params_.time_limit_s);
}

bool SkeletonBuilder::grow() {
  std::size_t processed = 0;
  while (!pending_.empty()) {
    if (limitReached()) return false;
    const auto fid = pending_.front();
    pending_.pop_front();
    if (frontiers_[fid].gate >= 0) continue;                  // consumed by a loop
    if (polyhedra_.removed(frontiers_[fid].owner)) continue;  // online: its node went
    const BuildStats before_growth = online_ ? stats_ : BuildStats{};
    std::vector<std::uint32_t> blockers;
    auto verified = verifyWithFallbacks(fid, online_ ? &blockers : nullptr);
    const auto before = options_.on_trace ? stats_.named() : decltype(stats_.named()){};
    bool expanded = false;
    if (!verified) {
      ++stats_.frontiers_invalid;
    } else {
      expanded = expandNode(verified->second, verified->first);
    }
    if (!expanded && online_) {
      if (auto failed = failedGrowth(fid, verified ? &verified->second : nullptr, before_growth,
                                     std::move(blockers)))
        failed_.push_back(*failed);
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

void SkeletonBuilder::finish(SkeletonGraph& graph, BuildStats& stats, BuildResult& result) const {
  const double m = params_.search_margin;
  for (auto& v : graph.vertices) v.clearance = field_.distance(v.position);
  // Every connection was checked when it was made; this final pass guarantees it.
  std::vector<Edge> kept;
  kept.reserve(graph.edges.size());
  for (const Edge& e : graph.edges) {
    const Vec3& a = graph.vertices[e.source].position;
    const Vec3& b = graph.vertices[e.target].position;
    if (graph.vertices[e.source].clearance < m || graph.vertices[e.target].clearance < m ||
        !segmentClear(field_, a, b, m, 0.0)) {
      ++stats.edges_removed_final_check;
      continue;
    }
    kept.push_back(e);
  }
  graph.edges = std::move(kept);
  dropIsolated(graph, stats, result);
}

void SkeletonBuilder::dropIsolated(SkeletonGraph& graph, BuildStats& stats,
                                   BuildResult& result) const {
  // A vertex without connections helps no query (a re-seeded root whose growth found
  // nothing and that no clear segment could bridge): drop it and renumber.
  std::vector<std::uint32_t> degree(graph.vertices.size(), 0);
  for (const Edge& e : graph.edges) {
    ++degree[e.source];
    ++degree[e.target];
  }
  if (graph.vertices.size() > 1) {
    std::vector<std::uint32_t> new_id(graph.vertices.size());
    std::vector<Vertex> vertices;
    for (std::uint32_t v = 0; v < graph.vertices.size(); ++v) {
      new_id[v] = std::uint32_t(vertices.size());
      if (degree[v] > 0) {
        vertices.push_back(graph.vertices[v]);
      } else {
        ++stats.isolated_vertices_dropped;
      }
    }
    for (Edge& e : graph.edges) {
      e.source = new_id[e.source];
      e.target = new_id[e.target];
    }
    std::erase_if(result.polyhedra,
                  [&](const NodePolyhedron& p) { return degree[p.vertex_id] == 0; });
    for (auto& p : result.polyhedra) p.vertex_id = new_id[p.vertex_id];
    graph.vertices = std::move(vertices);
  }
  result.graph = std::move(graph);
}

BuildResult SkeletonBuilder::run(std::optional<Vec3> start_given) {
  started_ = std::chrono::steady_clock::now();
  const double m = params_.search_margin;
  double inside_s = -1;
  if (options_.seen_free || params_.inside_fraction > 0) {
    // Growth asks at every node whether it is inside, and the start search too: the grid
    // comes first.
    const auto t0 = std::chrono::steady_clock::now();
    if (options_.seen_free) {
      markSeenByOption();
    } else {
      markInside();
    }
    inside_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  double start_search_s = -1;
  const bool start_chosen = !start_given;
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
        << (inside_.empty()      ? ""
            : options_.seen_free ? " in the space seen free"
                                 : " inside the space the map encloses")
        << "; give one with a start position";
      throw std::invalid_argument(s.str());
    }
  }
  Vec3 start = *start_given;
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
    if (options_.seen_free)
      throw std::invalid_argument("start " + formatPoint(start) +
                                  " is not in the space seen free (BuildOptions::seen_free)");
    std::ostringstream s;
    s << "start " << formatPoint(start) << " is not inside the space the map encloses: fewer than "
      << map_detail::enclosureHitsFor(params_.inside_fraction) << " of "
      << map_detail::kEnclosureDirections
      << " directions meet an obstacle before the sides of the bounds (inside_fraction "
      << params_.inside_fraction << "); give a start inside the scan, or inside_fraction=0 to "
      << "grow in all free space";
    throw std::invalid_argument(s.str());
  }
  const bool expanded = start_chosen ? expandChosenStart(start) : expandNode(start, std::nullopt);
  if (!expanded) {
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
    closeGridCycles(voronoi, *free_grid_);
    lap("close_cycles");
  }
  BuildResult result;
  if (options_.keep_polyhedra) {
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      const Polyhedron& p = polyhedra_[i];
      result.polyhedra.push_back(NodePolyhedron{nodes_[i].vertex, p.center, p.vertices, p.facets});
    }
  }
  finish(graph_, stats_, result);
  GraphMeta& meta = result.graph.meta;
  meta.bounds = field_.bounds();
  meta.start = start;
  meta.complete = complete;
  meta.params = paramValuesJson(params_);
  meta.stats = stats_.named();
  lap("finish");
  // The start search is timed apart (its own phase in meta.timings_s).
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
