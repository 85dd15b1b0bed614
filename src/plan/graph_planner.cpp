// GraphPlanner: attach start and goal, A* on the skeleton graph, then string pulling.

#include "plan/attachment.hpp"
#include "plan/format.hpp"
#include "plan/graph_search.hpp"
#include "plan/shortcut.hpp"
#include "plan/vertex_index.hpp"
#include "skelgraph/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skelgraph {
namespace {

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
  return margin;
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
  plan::AStar search;
  plan::Attacher start_attacher;
  plan::Attacher goal_attacher;
  // Per-query buffers, kept so that queries do not allocate once warmed up.
  std::vector<std::uint32_t> vertex_path;
  std::vector<Vec3> raw;

  Impl(const SkeletonGraph& graph, const DistanceMap& m, const GraphPlannerOptions& o)
      : map(&m),
        options(o),
        margin(validatedMargin(graph, o)),
        bounds(graph.meta.bounds),
        csr(plan::toCsr(graph, edgeCosts(graph, m, o.clearance_weight))),
        index(csr.positions),
        start_attacher(index, component, m, margin),
        goal_attacher(index, component, m, margin) {
    graph.connectedComponents(&component);
  }

  bool fail(PlanResult& result, PlanStatus status, std::string message) const {
    result.found = false;
    result.reason = status;
    result.message = std::move(message);
    return false;
  }

  // Bounds and clearance of one end; false (and result filled in) if it cannot be used.
  bool checkEnd(const Vec3& p, bool is_start, PlanResult& result) const {
    const char* name = is_start ? "start" : "goal";
    if (bounds.isValid() && !bounds.contains(p)) {
      return fail(result, is_start ? PlanStatus::StartOutsideBounds : PlanStatus::GoalOutsideBounds,
                  std::string(name) + " " + plan::formatPoint(p) + " is outside the bounds " +
                      plan::formatPoint(bounds.min) + " - " + plan::formatPoint(bounds.max));
    }
    const double clearance = map->distance(p);
    if (!(clearance >= margin)) {
      return fail(result, is_start ? PlanStatus::StartInObstacle : PlanStatus::GoalInObstacle,
                  std::string(name) + " " + plan::formatPoint(p) + " is " +
                      plan::formatMetres(clearance) + " from an obstacle, closer than the margin " +
                      plan::formatMetres(margin));
    }
    return true;
  }

  bool attach(const Vec3& start, const Vec3& goal, std::uint32_t& s, std::uint32_t& t,
              PlanResult& result) {
    const auto not_connected = [&](bool is_start) {
      const Vec3& p = is_start ? start : goal;
      std::string message = std::string(is_start ? "start " : "goal ") + plan::formatPoint(p);
      message +=
          csr.vertexCount() == 0
              ? " cannot attach: the graph has no vertices"
              : " sees none of its " +
                    std::to_string(std::min(csr.vertexCount(), plan::Attacher::kMaxCandidates)) +
                    " nearest vertices (no collision-free segment at margin " +
                    plan::formatMetres(margin) + ")";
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
    search.run(csr, s, t, vertex_path, cost);  // same component, so it succeeds

    raw.clear();
    raw.push_back(start);
    for (const std::uint32_t v : vertex_path) raw.push_back(csr.positions[v]);
    raw.push_back(goal);
    // A start or goal exactly on its vertex would repeat a point.
    raw.erase(std::unique(raw.begin(), raw.end()), raw.end());
    result.raw_length_m = plan::polylineLength(raw);
    if (options.shortcut) {
      plan::shortcutPath(*map, margin, options.shortcut_window, raw, result.waypoints);
    } else {
      result.waypoints = raw;
    }
    result.length_m = plan::polylineLength(result.waypoints);
    result.found = true;
  }
};

GraphPlanner::GraphPlanner(const SkeletonGraph& graph, const DistanceMap& map,
                           const GraphPlannerOptions& options)
    : impl_(std::make_unique<Impl>(graph, map, options)) {}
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
  path.found = impl_->search.run(impl_->csr, from, to, path.vertices, path.cost);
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
