// Coverage: how much of the free space sees the graph.

#include "plan/evaluate_internal.hpp"
#include "skelgraph/clearance.hpp"

#include <limits>

namespace skelgraph::plan {

void evaluateCoverage(const EvalContext& context, const FreeComponent& free_space,
                      const VertexIndex& index, EvalReport& report) {
  const EvalOptions& options = *context.options;
  FreePointSampler sampler(free_space, context, options.seed);
  std::vector<std::pair<std::uint32_t, double>> near;
  for (std::size_t i = 0; i < options.coverage_samples; ++i) {
    const auto p = sampler.next();
    if (!p) break;
    ++report.coverage_samples;
    index.withinRadius(*p, options.max_segment, near);
    bool covered = false;
    for (const auto& candidate : near) {
      if (segmentClear(*context.map, *p, index.positions()[candidate.first], context.margin)) {
        covered = true;
        break;
      }
    }
    if (covered) {
      ++report.covered_samples;
    } else if (report.uncovered_examples.size() < options.max_offenders) {
      report.uncovered_examples.push_back(*p);
    }
  }
  report.coverage = report.coverage_samples == 0
                        ? std::numeric_limits<double>::quiet_NaN()
                        : double(report.covered_samples) / double(report.coverage_samples);
}

}  // namespace skelgraph::plan
