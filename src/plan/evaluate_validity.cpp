// Validity: which vertices and edges keep the margin.

#include "plan/evaluate_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace skelgraph::plan {
namespace {

// Least clearance of the edge's samples (every `step` m, both ends included) and where it
// is. `margin` lets it skip: the distance is 1-Lipschitz, so after a sample with clearance d
// the next d - margin metres cannot fall below the margin. A skipped run can only hide
// values >= margin, so the result is exact whenever it is below the margin, and otherwise
// only says "valid".
std::pair<double, Vec3> edgeClearance(const DistanceMap& map, const Vec3& a, const Vec3& b,
                                      double step, double margin) {
  const double length = (b - a).norm();
  const auto n = std::size_t(std::max(1.0, std::ceil(length / step)));
  const double spacing = length / double(n);
  double worst = std::numeric_limits<double>::infinity();
  Vec3 where = a;
  for (std::size_t i = 0; i <= n;) {
    const Vec3 p = a + (b - a) * (double(i) / double(n));
    const double d = map.distance(p);
    if (d < worst) {
      worst = d;
      where = p;
    }
    std::size_t skip = 1;
    if (d >= margin && spacing > 0 && std::isfinite(d)) {
      skip += std::size_t(std::min(double(n), std::floor((d - margin) / spacing)));
    }
    i += skip;
  }
  return {worst, where};
}

void keepWorst(std::vector<Offender>& offenders, std::size_t count) {
  std::sort(offenders.begin(), offenders.end(), [](const Offender& x, const Offender& y) {
    return x.clearance < y.clearance || (x.clearance == y.clearance && x.id < y.id);
  });
  if (offenders.size() > count) offenders.resize(count);
}

}  // namespace

void evaluateValidity(const EvalContext& context, EvalReport& report) {
  const SkeletonGraph& graph = *context.graph;
  const DistanceMap& map = *context.map;
  std::vector<Offender> vertices;
  for (std::uint32_t id = 0; id < graph.vertices.size(); ++id) {
    const Vec3& p = graph.vertices[id].position;
    const double clearance = map.distance(p);
    if (!(clearance >= context.margin)) vertices.push_back(Offender{id, id, id, p, clearance});
  }
  std::vector<Offender> edges;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const Edge& e = graph.edges[i];
    const auto [clearance, where] =
        edgeClearance(map, graph.vertices[e.source].position, graph.vertices[e.target].position,
                      context.options->edge_sample_step, context.margin);
    if (!(clearance >= context.margin)) {
      edges.push_back(Offender{std::uint32_t(i), e.source, e.target, where, clearance});
    }
  }
  report.invalid_vertices = vertices.size();
  report.invalid_edges = edges.size();
  report.valid_vertex_fraction =
      1.0 - double(vertices.size()) / double(std::max<std::size_t>(1, graph.vertices.size()));
  report.valid_edge_fraction =
      graph.edges.empty() ? 1.0 : 1.0 - double(edges.size()) / double(graph.edges.size());
  keepWorst(vertices, context.options->max_offenders);
  keepWorst(edges, context.options->max_offenders);
  report.worst_vertices = std::move(vertices);
  report.worst_edges = std::move(edges);
}

}  // namespace skelgraph::plan
