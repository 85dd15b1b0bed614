// GraphPlanner: attach start and goal, A* on the skeleton graph, then string pulling.

#include "core/format.hpp"
#include "plan/attachment.hpp"
#include "plan/clearance_field.hpp"
#include "plan/graph_search.hpp"
#include "plan/pair_cache.hpp"
#include "plan/shortcut.hpp"
#include "plan/vertex_index.hpp"
#include "skelgraph/clearance.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace skelgraph {
namespace {

constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

// Keeps the clearance term finite for a vertex that touches an obstacle.
constexpr double kMinEdgeClearance = 1e-3;

std::vector<double> edgeCosts(const SkeletonGraph& graph, const DistanceMap& map,
                              double clearance_weight) {
  std::vector<double> vertex_clearance;
  if (clearance_weight > 0) {
    vertex_clearance.reserve(graph.vertices.size());
    for (const Vertex& v : graph.vertices) vertex_clearance.push_back(map.distance(v.position));
  }
  std::vector<double> costs;
  costs.reserve(graph.edges.size());
  for (const Edge& e : graph.edges) {
    // Recomputed from the positions (not e.length) so that the A* heuristic, the Euclidean
    // distance, never exceeds a cost, whatever the file said.
    const double length =
        (graph.vertices[e.source].position - graph.vertices[e.target].position).norm();
    double factor = 1;
    if (clearance_weight > 0) {
      const double c = std::min(vertex_clearance[e.source], vertex_clearance[e.target]);
      factor += clearance_weight / std::max(c, kMinEdgeClearance);
    }
    costs.push_back(length * factor);
  }
  return costs;
}

// The struct is public, so it may have been filled by hand: check what the search relies on.
void checkGraph(const SkeletonGraph& graph) {
  const std::size_t n = graph.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!graph.vertices[i].position.allFinite()) {
      throw std::invalid_argument("GraphPlanner: vertex " + std::to_string(i) +
                                  " has a non-finite position");
    }
  }
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const Edge& e = graph.edges[i];
    if (e.source >= n || e.target >= n) {
      throw std::invalid_argument("GraphPlanner: edge " + std::to_string(i) + " {" +
                                  std::to_string(e.source) + ", " + std::to_string(e.target) +
                                  "} names a vertex beyond " + std::to_string(n) + " vertices");
    }
  }
}

// Runs first in Impl's initialiser list, so it also validates the graph for the rest.
double validatedMargin(const SkeletonGraph& graph, const GraphPlannerOptions& options) {
  checkGraph(graph);
  const double margin = options.margin.value_or(graphSearchMargin(graph));
  if (!(margin >= 0) || !std::isfinite(margin)) {
    throw std::invalid_argument("GraphPlanner: margin must be a finite value >= 0, got " +
                                std::to_string(margin));
  }
  if (!(options.clearance_weight >= 0) || !std::isfinite(options.clearance_weight)) {
    throw std::invalid_argument("GraphPlanner: clearance weight must be a finite value >= 0");
  }
  if (!std::isfinite(options.clearance_field_resolution)) {
    throw std::invalid_argument("GraphPlanner: clearance field resolution must be finite");
  }
  return margin;
}

// The graph's edges keep the margin it was built with. Asked for more, the planner keeps only
// the edges clear at its own margin, so that a path's every segment keeps it; an edge closer
// (or with an end closer) is left out, and a query it alone served finds no path.
// Nullopt: the graph as it is.
std::optional<SkeletonGraph> edgesClearAt(const SkeletonGraph& graph, const DistanceMap& map,
                                          const GraphPlannerOptions& options) {
  const double margin = validatedMargin(graph, options);
  if (!(margin > graphSearchMargin(graph))) return std::nullopt;
  SkeletonGraph kept = graph;
  kept.edges.clear();
  for (const Edge& e : graph.edges) {
    if (segmentClear(map, graph.vertices[e.source].position, graph.vertices[e.target].position,
                     margin, 0.0))
      kept.edges.push_back(e);
  }
  return kept;
}

// The clearance field over the graph's bounds, or null (none asked for, no usable bounds).
std::unique_ptr<plan::ClearanceField> makeClearanceField(const SkeletonGraph& graph,
                                                         const DistanceMap& map,
                                                         const GraphPlannerOptions& options) {
  const Aabb& bounds = graph.meta.bounds;
  if (options.clearance_field_resolution < 0 || !bounds.min.allFinite() ||
      !bounds.max.allFinite() || !bounds.isValid()) {
    return nullptr;
  }
  // The distance of a k-d tree map is the exact distance to its points, for which the
  // tighter (concave) bound holds; other maps may be lower bounds, so only Lipschitz.
  const bool concave = dynamic_cast<const KdTreeMap*>(&map) != nullptr;
  if (options.clearance_field_resolution > 0) {
    return std::make_unique<plan::ClearanceField>(map, bounds, options.clearance_field_resolution,
                                                  concave, options.clearance_field_max_nodes,
                                                  options.memory_limit_bytes);
  }
  // The automatic field is an accelerator: it coarsens to fit the memory limit as well.
  const std::size_t max_nodes =
      std::min(options.clearance_field_max_nodes,
               options.memory_limit_bytes / plan::ClearanceField::kBytesPerNode);
  // The bound is off by about resolution^2 / (2 clearance): at twice the skeleton's own
  // resolution that is a few centimetres at the margins the presets use.
  double resolution = 2 * graphParam(graph, "resolution").value_or(0.2);
  if (!(resolution > 0) || !std::isfinite(resolution)) resolution = 0.4;
  const auto nodes = [&](double h) {
    double n = 1;
    for (int a = 0; a < 3; ++a) n *= std::max(1.0, std::ceil(bounds.extent()[a] / h - 1e-9)) + 1;
    return n;
  };
  while (nodes(resolution) > double(max_nodes) && resolution < 1e6) resolution *= 1.25;
  if (nodes(resolution) > double(max_nodes)) return nullptr;
  return std::make_unique<plan::ClearanceField>(map, bounds, resolution, concave, max_nodes,
                                                options.memory_limit_bytes);
}

}  // namespace

struct GraphPlanner::Impl {
  const DistanceMap* map;
  GraphPlannerOptions options;
  double margin;
  Aabb bounds;
  plan::CsrGraph csr;
  std::vector<std::uint32_t> component;
  plan::VertexIndex index;
  std::unique_ptr<plan::ClearanceField> field;
  plan::SegmentChecker checker;
  plan::DistanceTable table;
  plan::AStar search;
  plan::Attacher start_attacher;
  plan::Attacher goal_attacher;
  // Whether the segment between two vertices (in that order) passes the checker, for the
  // shortcut: queries keep asking about the same pairs along popular paths.
  plan::PairCache visible_pairs;
  // Per-query buffers, kept so that queries do not allocate once warmed up.
  std::vector<std::uint32_t> vertex_path;
  std::vector<Vec3> raw;
  std::vector<std::uint32_t> raw_ids;  // vertex id of each raw waypoint, or kNoVertex

  Impl(const SkeletonGraph& graph, const DistanceMap& m, const GraphPlannerOptions& o)
      : map(&m),
        options(o),
        margin(validatedMargin(graph, o)),
        bounds(graph.meta.bounds),
        csr(plan::toCsr(graph, edgeCosts(graph, m, o.clearance_weight))),
        index(csr.positions),
        field(makeClearanceField(graph, m, o)),
        checker(m, field.get()),
        start_attacher(index, component, checker, margin),
        goal_attacher(index, component, checker, margin) {
    graph.connectedComponents(&component);
    if (field && o.precompute_clearance_field) field->fillAll();
    // n^2 floats; left out (queries stay exact, only slower) when they do not fit the limit.
    const double table_bytes = double(csr.vertexCount()) * double(csr.vertexCount()) * 4;
    if (csr.vertexCount() > 0 && csr.vertexCount() <= o.distance_table_max_vertices &&
        table_bytes <= double(o.memory_limit_bytes)) {
      table = plan::DistanceTable(csr);
    }
  }

  bool fail(PlanResult& result, PlanStatus status, std::string message) const {
    result.found = false;
    result.reason = status;
    result.message = std::move(message);
    return false;
  }

  // Bounds and clearance of one end; false (and result filled in) if it cannot be used.
  bool checkEnd(const Vec3& p, bool is_start, PlanResult& result) {
    const char* name = is_start ? "start" : "goal";
    if (bounds.isValid() && !bounds.contains(p)) {
      return fail(result, is_start ? PlanStatus::StartOutsideBounds : PlanStatus::GoalOutsideBounds,
                  std::string(name) + " " + core::formatPoint(p) + " is outside the bounds " +
                      core::formatPoint(bounds.min) + " - " + core::formatPoint(bounds.max));
    }
    if (checker.pointClear(p, margin)) return true;
    const double clearance = map->distance(p);  // only for the message
    return fail(result, is_start ? PlanStatus::StartInObstacle : PlanStatus::GoalInObstacle,
                std::string(name) + " " + core::formatPoint(p) + " is " +
                    core::formatMetres(clearance) + " from an obstacle, closer than the margin " +
                    core::formatMetres(margin));
  }

  bool attach(const Vec3& start, const Vec3& goal, std::uint32_t& s, std::uint32_t& t,
              PlanResult& result) {
    const auto not_connected = [&](bool is_start) {
      const Vec3& p = is_start ? start : goal;
      std::string message = std::string(is_start ? "start " : "goal ") + core::formatPoint(p);
      message +=
          csr.vertexCount() == 0
              ? " cannot attach: the graph has no vertices"
              : " sees none of its " +
                    std::to_string(std::min(csr.vertexCount(), plan::Attacher::kMaxCandidates)) +
                    " nearest vertices (no collision-free segment at margin " +
                    core::formatMetres(margin) + ")";
      return fail(result, is_start ? PlanStatus::StartNotConnected : PlanStatus::GoalNotConnected,
                  std::move(message));
    };
    start_attacher.reset(start);
    const auto s0 = start_attacher.find();
    if (!s0) return not_connected(true);
    goal_attacher.reset(goal);
    const auto t0 = goal_attacher.find();
    if (!t0) return not_connected(false);
    s = *s0;
    t = *t0;
    if (component[s] == component[t]) return true;
    // The nearest visible vertices lie in different components; another visible candidate
    // of either end may still share a component with the other end.
    if (const auto t1 = goal_attacher.find(component[s])) {
      t = *t1;
      return true;
    }
    if (const auto s1 = start_attacher.find(component[t])) {
      s = *s1;
      return true;
    }
    return fail(result, PlanStatus::Unreachable,
                "start and goal attach to different graph components (" +
                    std::to_string(component[s]) + " and " + std::to_string(component[t]) +
                    "), and neither sees a vertex of the other's");
  }

  void plan(const Vec3& start, const Vec3& goal, PlanResult& result) {
    result.found = false;
    result.reason = PlanStatus::Found;
    result.message.clear();
    result.waypoints.clear();
    result.length_m = 0;
    result.raw_length_m = 0;
    if (!start.allFinite() || !goal.allFinite()) {
      fail(result, PlanStatus::InvalidPoint, "start and goal must have finite coordinates");
      return;
    }
    if (!checkEnd(start, true, result) || !checkEnd(goal, false, result)) return;
    if (start == goal) {
      result.found = true;
      result.waypoints.push_back(start);
      return;
    }
    std::uint32_t s = 0;
    std::uint32_t t = 0;
    if (!attach(start, goal, s, t, result)) return;
    double cost = 0;
    search.run(csr, s, t, vertex_path, cost, &table);  // same component, so it succeeds

    raw.clear();
    raw_ids.clear();
    const auto add = [&](const Vec3& p, std::uint32_t id) {
      // A start or goal exactly on its vertex would repeat a point: keep one (with the id,
      // since checks only depend on the position).
      if (!raw.empty() && raw.back() == p) {
        if (raw_ids.back() == kNoVertex) raw_ids.back() = id;
        return;
      }
      raw.push_back(p);
      raw_ids.push_back(id);
    };
    add(start, kNoVertex);
    for (const std::uint32_t v : vertex_path) add(csr.positions[v], v);
    add(goal, kNoVertex);
    result.raw_length_m = plan::polylineLength(raw);
    if (options.shortcut) {
      const auto visible = [&](std::size_t i, std::size_t j) {
        const std::uint32_t a = raw_ids[i];
        const std::uint32_t b = raw_ids[j];
        if (a == kNoVertex || b == kNoVertex) return checker.segmentClear(raw[i], raw[j], margin);
        if (const auto known = visible_pairs.find(a, b)) return *known;
        const bool clear = checker.segmentClear(raw[i], raw[j], margin);
        visible_pairs.insert(a, b, clear);
        return clear;
      };
      plan::shortcutPath(options.shortcut_window, raw, visible, result.waypoints);
    } else {
      result.waypoints = raw;
    }
    result.length_m = plan::polylineLength(result.waypoints);
    result.found = true;
  }
};

GraphPlanner::GraphPlanner(const SkeletonGraph& graph, const DistanceMap& map,
                           const GraphPlannerOptions& options) {
  const std::optional<SkeletonGraph> stricter = edgesClearAt(graph, map, options);
  impl_ = std::make_unique<Impl>(stricter ? *stricter : graph, map, options);
}
GraphPlanner::~GraphPlanner() = default;
GraphPlanner::GraphPlanner(GraphPlanner&&) noexcept = default;
GraphPlanner& GraphPlanner::operator=(GraphPlanner&&) noexcept = default;

PlanResult GraphPlanner::plan(const Vec3& start, const Vec3& goal) {
  PlanResult result;
  plan(start, goal, result);
  return result;
}

void GraphPlanner::plan(const Vec3& start, const Vec3& goal, PlanResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->plan(start, goal, result);
  result.time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

VertexPath GraphPlanner::shortestPath(std::uint32_t from, std::uint32_t to) {
  const std::size_t n = impl_->csr.vertexCount();
  if (from >= n || to >= n) {
    throw std::out_of_range("GraphPlanner::shortestPath: vertex id beyond " + std::to_string(n) +
                            " vertices");
  }
  VertexPath path;
  path.found = impl_->search.run(impl_->csr, from, to, path.vertices, path.cost, &impl_->table);
  for (std::size_t i = 1; i < path.vertices.size(); ++i) {
    path.length_m +=
        (impl_->csr.positions[path.vertices[i]] - impl_->csr.positions[path.vertices[i - 1]])
            .norm();
  }
  return path;
}

double GraphPlanner::margin() const {
  return impl_->margin;
}
const GraphPlannerOptions& GraphPlanner::options() const {
  return impl_->options;
}

}  // namespace skelgraph
