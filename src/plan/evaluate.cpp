// evaluate(): resolves the settings, then runs the phases in evaluate_*.cpp.

#include "skelgraph/evaluate.hpp"

#include "plan/evaluate_internal.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/planner.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skelgraph {
namespace plan {

double median(std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(values.begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace plan

namespace {

void checkOptions(const EvalOptions& options) {
  const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(options.max_segment)) {
    throw std::invalid_argument("evaluate: max_segment must be > 0");
  }
  if (!positive(options.edge_sample_step)) {
    throw std::invalid_argument("evaluate: edge_sample_step must be > 0");
  }
  if (!(options.grid_resolution >= 0) || !std::isfinite(options.grid_resolution)) {
    throw std::invalid_argument("evaluate: grid_resolution must be >= 0 (0 = automatic)");
  }
}

}  // namespace

EvalReport evaluate(const SkeletonGraph& graph, const DistanceMap& map,
                    const EvalOptions& options) {
  if (graph.vertices.empty()) throw std::invalid_argument("evaluate: the graph has no vertices");
  if (!graph.meta.bounds.isValid()) {
    throw std::invalid_argument(
        "evaluate: the graph has no valid bounds (meta.bounds), needed to sample free space");
  }
  checkOptions(options);

  plan::EvalContext context{&graph, &map, &options, 0, 0, {}, 0, 0, false};
  context.floor_plane = graphParam(graph, "artificial_floor").value_or(0) != 0;
  context.margin = options.margin.value_or(graphSearchMargin(graph));
  if (!(context.margin >= 0) || !std::isfinite(context.margin)) {
    throw std::invalid_argument("evaluate: margin must be >= 0");
  }
  context.resolution = options.grid_resolution > 0 ? options.grid_resolution
                                                   : graphParam(graph, "resolution").value_or(0.2);
  if (!(context.resolution > 0)) context.resolution = 0.2;
  // The rule the build used, else the default's: an unrestricted graph is still measured
  // against the structure its map encloses.
  const double recorded = graphParam(graph, "inside_fraction").value_or(0);
  context.inside_fraction =
      options.inside_fraction.value_or(recorded > 0 ? recorded : SkeletonParams{}.inside_fraction);
  if (!(context.inside_fraction > 0 && context.inside_fraction <= 1)) {
    throw std::invalid_argument("evaluate: inside_fraction must be in (0, 1]");
  }

  EvalReport report;
  report.margin = context.margin;
  report.grid_resolution = context.resolution;
  const GraphCounts counts = graph.counts();
  report.nodes = counts.nodes;
  report.gates = counts.gates;
  report.edges = counts.edges;
  report.components = graph.connectedComponents(&context.component_of);
  std::vector<std::size_t> sizes(report.components, 0);
  for (const std::uint32_t c : context.component_of) ++sizes[c];
  const auto largest = std::max_element(sizes.begin(), sizes.end());
  context.largest_component = std::uint32_t(largest - sizes.begin());
  report.largest_component = *largest;

  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  auto t = Clock::now();
  plan::evaluateValidity(context, report);
  report.timings_s.emplace_back("validity", seconds_since(t));

  t = Clock::now();
  const plan::FreeComponent free_space = plan::findFreeComponent(context);
  report.grid_dims = free_space.grid.dims();
  report.grid_free_cells = free_space.grid.freeCount();
  report.component_cells = free_space.cells.size();
  report.inside = options.inside;
  report.inside_fraction = context.inside_fraction;
  for (const std::uint64_t word : free_space.inside)
    report.grid_inside_cells += std::popcount(word);
  plan::countVerticesOutside(context, free_space, report);
  report.timings_s.emplace_back("grid", seconds_since(t));

  t = Clock::now();
  std::vector<Vec3> positions;
  positions.reserve(graph.vertices.size());
  for (const Vertex& v : graph.vertices) positions.push_back(v.position);
  const plan::VertexIndex index(std::move(positions));
  plan::evaluateCoverage(context, free_space, index, report);
  report.timings_s.emplace_back("coverage", seconds_since(t));

  t = Clock::now();
  plan::evaluateQueries(context, free_space, report);
  report.timings_s.emplace_back("queries", seconds_since(t));
  return report;
}

}  // namespace skelgraph
