// The free space the evaluation samples from: the grid component the graph lives in.

#include "plan/evaluate_internal.hpp"
#include "plan/random01.hpp"

namespace skelgraph::plan {

FreeComponent findFreeComponent(const EvalContext& context) {
  const SkeletonGraph& graph = *context.graph;
  FreeComponent out{OccupancyGrid(*context.map, graph.meta.bounds, context.resolution,
                                  context.margin, context.options->max_grid_cells,
                                  context.options->memory_limit_bytes, kEvalBytesPerCell),
                    {},
                    {}};
  std::vector<std::size_t> seeds;
  for (std::size_t v = 0; v < graph.vertices.size(); ++v) {
    if (context.component_of[v] != context.largest_component) continue;
    if (const auto cell = out.grid.cellOf(graph.vertices[v].position)) seeds.push_back(*cell);
  }
  out.member = out.grid.reachableFrom(seeds);
  // In index order, so that sampling does not depend on the order the seeds were found in.
  for (std::size_t cell = 0; cell < out.member.size(); ++cell)
    if (out.member[cell] != 0) out.cells.push_back(cell);
  return out;
}

FreePointSampler::FreePointSampler(const FreeComponent& free_space, const EvalContext& context,
                                   std::uint64_t seed)
    : free_(&free_space), context_(&context), rng_(seed) {}

std::optional<Vec3> FreePointSampler::next() {
  const std::size_t n = free_->cells.size();
  if (n == 0) return std::nullopt;
  // A uniform cell, then a uniform point in it, is uniform over the component's volume;
  // points beyond the bounds (in the last, partial cells) or too close to obstacles are
  // drawn again. "Too close" includes segmentClear's tolerance: a point within it of the
  // margin could see nothing at all, and would count against coverage and the planner.
  constexpr int kMaxAttempts = 10000;
  const Aabb& bounds = context_->graph->meta.bounds;
  const double side = free_->grid.resolution();
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const auto pick = std::min(n - 1, std::size_t(uniform01(rng_) * double(n)));
    const Vec3 corner = free_->grid.center(free_->cells[pick]) - Vec3::Constant(0.5 * side);
    const Vec3 p = uniformInBox(rng_, corner, Vec3::Constant(side));
    if (bounds.contains(p) && context_->map->distance(p) >= context_->margin + kSegmentTolerance) {
      return p;
    }
  }
  return std::nullopt;
}

}  // namespace skelgraph::plan
