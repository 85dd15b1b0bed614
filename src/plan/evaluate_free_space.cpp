// The free space the evaluation samples from: the grid component the graph lives in.

#include "map/enclosure.hpp"
#include "plan/evaluate_internal.hpp"
#include "plan/random01.hpp"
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
                    {}};
  // The bare map has no planes: the bounds' top is the build's ceiling, and its bottom a
  // floor where the graph was built with one.
  const bool floor_plane = context.floor_plane;
  out.inside = map_detail::enclosedCells(
      out.grid, map_detail::enclosureHitsFor(context.inside_fraction),
      map_detail::EnclosureFaces::ofBuild(graph.meta.bounds, floor_plane,
                                          context.options->map_extent, graphSearchMargin(graph)));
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
  const OccupancyGrid& grid = free_space.grid;
  const auto& dims = grid.dims();
  for (const Vertex& v : context.graph->vertices) {
    bool near_inside = false;
    if (const auto cell = grid.cellOf(v.position)) {
      const auto c = grid.coords(*cell);
      for (int dz = -1; dz <= 1 && !near_inside; ++dz)
        for (int dy = -1; dy <= 1 && !near_inside; ++dy)
          for (int dx = -1; dx <= 1 && !near_inside; ++dx) {
            const std::array<std::ptrdiff_t, 3> n{
                std::ptrdiff_t(c[0]) + dx, std::ptrdiff_t(c[1]) + dy, std::ptrdiff_t(c[2]) + dz};
            bool in_grid = true;
            for (std::size_t a = 0; a < 3; ++a)
              in_grid = in_grid && n[a] >= 0 && n[a] < std::ptrdiff_t(dims[a]);
            near_inside =
                in_grid && map_detail::testCellBit(
                               free_space.inside,
                               grid.index(std::size_t(n[0]), std::size_t(n[1]), std::size_t(n[2])));
          }
    }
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
