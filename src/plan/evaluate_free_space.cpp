// The free space the evaluation samples from: the grid component the graph lives in.

#include "map/enclosure.hpp"
#include "map/seen_cells.hpp"
#include "plan/evaluate_internal.hpp"
#include "plan/random01.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/planner.hpp"

namespace skelgraph::plan {

bool planesClear(const Vec3& p, const Aabb& bounds, bool floor_plane, double clearance) {
  return bounds.max.z() - p.z() >= clearance &&
         (!floor_plane || p.z() - bounds.min.z() >= clearance);
}

FreeComponent findFreeComponent(const EvalContext& context) {
  const SkeletonGraph& graph = *context.graph;
  FreeComponent out{OccupancyGrid(*context.map, graph.meta.bounds, context.resolution,
                                  context.margin, context.options->max_grid_cells,
                                  context.options->memory_limit_bytes, kEvalBytesPerCell),
                    {},
                    {},
                    {},
                    {},
                    {}};
  // The bare map has no planes: the bounds' top is the build's ceiling, and its bottom a
  // floor where the graph was built with one.
  const bool floor_plane = context.floor_plane;
  // The enclosed space as the build marks it, on cells of one build margin (the grid
  // resolution changes which lattice walks slip between a scan's points), then read at the
  // centres of this grid's free cells.
  const double build_margin = graphSearchMargin(graph);
  out.enclosure_grid.emplace(*context.map, graph.meta.bounds, build_margin, build_margin,
                             context.options->max_grid_cells, context.options->memory_limit_bytes,
                             kEvalBytesPerCell);
  if (context.options->seen_free) {
    // The space a sensor saw free, on the cells the build kept to.
    out.enclosed = map_detail::cellsSeenBy(*out.enclosure_grid, context.options->seen_free);
  } else {
    const double ray =
        graphParam(graph, "max_ray_length").value_or(SkeletonParams{}.max_ray_length);
    out.enclosed = map_detail::enclosedCellsOfBuild(
        *context.map, *out.enclosure_grid, map_detail::enclosureHitsFor(context.inside_fraction),
        floor_plane, context.options->map_extent, map_detail::kCropEnclosureRays * ray,
        context.options->max_grid_cells, context.options->memory_limit_bytes);
  }
  out.inside = out.grid.freeBits();
  for (std::size_t cell = 0; cell < out.grid.cellCount(); ++cell) {
    if (map_detail::testCellBit(out.inside, cell) &&
        !map_detail::testPointBit(*out.enclosure_grid, out.enclosed, out.grid.center(cell)))
      out.inside[cell >> 6] &= ~(std::uint64_t(1) << (cell & 63));
  }
  std::vector<std::size_t> seeds;
  for (std::size_t v = 0; v < graph.vertices.size(); ++v) {
    if (context.component_of[v] != context.largest_component) continue;
    if (const auto cell = out.grid.cellOf(graph.vertices[v].position)) seeds.push_back(*cell);
  }
  // The build's planes are obstacles to it: cells within the margin of the ceiling (and of
  // an artificial floor) are free in the bare map, but no vertex can see into them.
  std::vector<std::uint64_t> passable = context.options->inside ? out.inside : out.grid.freeBits();
  // The test depends on the height alone: whole layers of cells pass or fail it.
  const Aabb& bounds = graph.meta.bounds;
  const auto& dims = out.grid.dims();
  const std::size_t layer = dims[0] * dims[1];
  for (std::size_t z = 0; z < dims[2]; ++z) {
    if (planesClear(out.grid.center(z * layer), bounds, floor_plane, context.margin)) continue;
    for (std::size_t cell = z * layer; cell < (z + 1) * layer; ++cell)
      passable[cell >> 6] &= ~(std::uint64_t(1) << (cell & 63));
  }
  out.member = out.grid.reachableWithin(seeds, std::move(passable));
  // In index order, so that sampling does not depend on the order the seeds were found in.
  for (std::size_t cell = 0; cell < out.member.size(); ++cell)
    if (out.member[cell] != 0) out.cells.push_back(cell);
  return out;
}

void countVerticesOutside(const EvalContext& context, const FreeComponent& free_space,
                          EvalReport& report) {
  for (const Vertex& v : context.graph->vertices) {
    const bool near_inside =
        map_detail::nearPointBit(*free_space.enclosure_grid, free_space.enclosed, v.position);
    if (near_inside) continue;
    ++report.vertices_outside;
    if (report.outside_examples.size() < context.options->max_offenders)
      report.outside_examples.push_back(std::uint32_t(&v - context.graph->vertices.data()));
  }
  report.outside_vertex_fraction =
      double(report.vertices_outside) / double(context.graph->vertices.size());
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
    const double needed = context_->margin + kSegmentTolerance;
    if (bounds.contains(p) && planesClear(p, bounds, context_->floor_plane, needed) &&
        context_->map->distance(p) >= needed) {
      return p;
    }
  }
  return std::nullopt;
}

}  // namespace skelgraph::plan
