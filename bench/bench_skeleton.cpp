// Micro-benchmarks of the skeleton's hot pieces on the generated 60 m maze:
// building the point index, one distance query, one ray cast (our exact sphere cast against
// sphere tracing with nearest-point queries on the same index), classifying an occupancy
// lattice (splatting against per-run queries), the rays of one node (against the map, and
// against a populated polyhedron store), the convex hull on the unit sphere, the polyhedron
// and frontiers of one node, the re-seeding's occupancy grid, the grid Voronoi partition of
// cycle closing, and the whole expansion.
//
//   cmake -S . -B build-bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKELGRAPH_BUILD_BENCH=ON
//   cmake --build build-bench --target skelgraph_bench_skeleton
//   build-bench/bench/skelgraph_bench_skeleton

#include "map/occupancy_grid.hpp"
#include "skeleton/directions.hpp"
#include "skeleton/grid_voronoi.hpp"
#include "skeleton/node_rays.hpp"
#include "skeleton/node_shape.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skeleton/polyhedron_store.hpp"
#include "skeleton/sphere_hull.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/scenes.hpp"
#include "skelgraph/skeleton.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>

#include <memory>
#include <random>
#include <vector>

namespace {

using skelgraph::Vec3;

struct Maze {
  skelgraph::Scene scene = skelgraph::generateScene("maze");
  skelgraph::SkeletonParams params = skelgraph::preset("maze");
  skelgraph::KdTreeMap map{scene.cloud};
  std::vector<Vec3> free_points;
  std::vector<Vec3> directions;
  Vec3 start = Vec3::Zero();

  Maze() {
    std::mt19937_64 rng(7);
    const auto unit = [&] { return double(rng() >> 11) * 0x1.0p-53; };
    while (free_points.size() < 4096) {
      const Vec3 p =
          scene.bounds.min + Vec3(unit(), unit(), unit()).cwiseProduct(scene.bounds.extent());
      if (map.distance(p) > params.search_margin + 0.01) free_points.push_back(p);
    }
    std::normal_distribution<double> g;
    for (int i = 0; i < 4096; ++i) directions.push_back(Vec3(g(rng), g(rng), g(rng)).normalized());
    start = *skelgraph::findStart(map, scene.bounds, params);
  }
};

const Maze& maze() {
  static const Maze m;
  return m;
}

// Only nearest(): castSphere and classifyLattice take DistanceMap's defaults (sphere
// tracing, per-run queries) on the same index, for comparison.
class QueriesOnly final : public skelgraph::DistanceMap {
 public:
  explicit QueriesOnly(const skelgraph::DistanceMap& map) : map_(map) {}
  skelgraph::NearestObstacle nearest(const Vec3& p) const override { return map_.nearest(p); }

 private:
  const skelgraph::DistanceMap& map_;
};

void BM_IndexBuild(benchmark::State& state) {
  const Maze& m = maze();
  for (auto _ : state) {
    skelgraph::KdTreeMap map(m.scene.cloud);
    benchmark::DoNotOptimize(map);
  }
  state.counters["points"] = double(m.scene.cloud.size());
}
BENCHMARK(BM_IndexBuild)->Unit(benchmark::kMillisecond);

void BM_NearestQuery(benchmark::State& state) {
  const Maze& m = maze();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(m.map.nearest(m.free_points[i++ % 4096]));
}
BENCHMARK(BM_NearestQuery);

void rayCasts(benchmark::State& state, const skelgraph::DistanceMap& map) {
  const Maze& m = maze();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.castSphere(m.free_points[i % 4096], m.directions[i % 4095],
                                            m.params.max_ray_length, m.params.search_margin,
                                            0.05 * m.params.search_margin));
    ++i;
  }
}
void BM_RayCastExact(benchmark::State& state) {
  rayCasts(state, maze().map);
}
BENCHMARK(BM_RayCastExact);
void BM_RayCastSphereTracing(benchmark::State& state) {
  const QueriesOnly slow(maze().map);
  rayCasts(state, slow);
}
BENCHMARK(BM_RayCastSphereTracing);

void lattice(benchmark::State& state, const skelgraph::DistanceMap& map) {
  const Maze& m = maze();
  skelgraph::Lattice l;
  l.spacing = m.params.search_margin;
  l.origin = m.scene.bounds.min + Vec3::Constant(0.5 * l.spacing);
  for (int a = 0; a < 3; ++a)
    l.dims[std::size_t(a)] = std::size_t(m.scene.bounds.extent()[a] / l.spacing);
  std::vector<std::uint8_t> free;
  for (auto _ : state) {
    map.classifyLattice(l, m.params.search_margin, free);
    benchmark::DoNotOptimize(free.data());
  }
  state.counters["cells"] = double(l.size());
}
void BM_LatticeSplat(benchmark::State& state) {
  lattice(state, maze().map);
}
BENCHMARK(BM_LatticeSplat)->Unit(benchmark::kMillisecond);
void BM_LatticeQueries(benchmark::State& state) {
  const QueriesOnly slow(maze().map);
  lattice(state, slow);
}
BENCHMARK(BM_LatticeQueries)->Unit(benchmark::kMillisecond);

void BM_NodeRays(benchmark::State& state) {
  const Maze& m = maze();
  const skelgraph::detail::ObstacleField field(m.map, m.scene.bounds, m.params);
  const skelgraph::detail::PolyhedronStore none(1.0);
  const auto mesh = skelgraph::detail::makeDirectionMesh(m.params.sampling_density);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(skelgraph::detail::castNodeRays(
        field, none, mesh, m.free_points[i++ % 4096], m.params.max_ray_length,
        m.params.open_plane_hit_fraction * m.params.max_ray_length));
  }
}
BENCHMARK(BM_NodeRays)->Unit(benchmark::kMicrosecond);

// The maze's skeleton, built once with its polyhedra, for the fixtures that start from the
// graph (keep_polyhedra changes nothing in the graph).
const skelgraph::BuildResult& mazeBuild() {
  static const skelgraph::BuildResult built = [] {
    const Maze& m = maze();
    skelgraph::BuildOptions options;
    options.keep_polyhedra = true;
    return skelgraph::buildSkeleton(m.map, m.scene.bounds, m.start, m.params, options);
  }();
  return built;
}

// The polyhedron rays of one node against a populated store: every polyhedron of the maze's
// graph in a store laid out as a build lays it out, and a vertex's 100 directions (each
// vertex in turn) to the full ray length. BM_NodeRays above has no polyhedra; this is the
// other half of a node's rays.
struct MazePolyhedra {
  skelgraph::detail::PolyhedronStore store;
  std::vector<Vec3> origins;
  skelgraph::detail::DirectionMesh mesh;

  MazePolyhedra()
      : store(skelgraph::detail::PolyhedronStore::forBuild(maze().scene.bounds,
                                                           maze().params.max_ray_length)),
        mesh(skelgraph::detail::makeDirectionMesh(maze().params.sampling_density)) {
    const skelgraph::BuildResult& built = mazeBuild();
    for (const auto& p : built.polyhedra) {
      skelgraph::detail::Polyhedron poly;
      poly.center = p.center;
      poly.vertices = p.vertices;
      poly.facets = p.facets;
      poly.finalize();
      store.add(std::move(poly));
    }
    for (const auto& v : built.graph.vertices) origins.push_back(v.position);
  }
};

void BM_PolyhedronRays(benchmark::State& state) {
  static const MazePolyhedra s;
  skelgraph::detail::PolyhedronStore::RayScratch scratch;
  const double length = maze().params.max_ray_length;
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const Vec3& origin = s.origins[i++ % s.origins.size()];
    for (const Vec3& dir : s.mesh.directions)
      hits += s.store.castRay(origin, dir, length, scratch) ? 1 : 0;
  }
  state.counters["polyhedra"] = double(s.store.size());
  state.counters["hits_per_node"] = double(hits) / double(std::max<std::size_t>(1, i));
}
BENCHMARK(BM_PolyhedronRays)->Unit(benchmark::kMicrosecond);

// A node's hull: the directions of its black rays (here 80 of 100) on the unit sphere.
std::vector<Vec3> nodeHullDirections() {
  auto dirs = skelgraph::detail::fibonacciDirections(maze().params.sampling_density);
  std::vector<Vec3> kept;
  for (std::size_t i = 0; i < dirs.size(); ++i)
    if (i % 5 != 0) kept.push_back(dirs[i]);
  return kept;
}

void BM_SphereHull(benchmark::State& state) {  // the fast path: our incremental hull
  const auto kept = nodeHullDirections();
  for (auto _ : state) benchmark::DoNotOptimize(skelgraph::detail::sphereHull(kept));
}
BENCHMARK(BM_SphereHull)->Unit(benchmark::kMicrosecond);

void BM_SphereHullQhull(benchmark::State& state) {  // the fallback on the same directions
  const auto kept = nodeHullDirections();
  for (auto _ : state) benchmark::DoNotOptimize(skelgraph::detail::qhullHull(kept));
}
BENCHMARK(BM_SphereHullQhull)->Unit(benchmark::kMicrosecond);

void BM_NodeShapeAndFrontiers(benchmark::State& state) {
  const Maze& m = maze();
  const skelgraph::detail::ObstacleField field(m.map, m.scene.bounds, m.params);
  const skelgraph::detail::PolyhedronStore none(1.0);
  const auto mesh = skelgraph::detail::makeDirectionMesh(m.params.sampling_density);
  std::vector<skelgraph::detail::NodeRays> rays;
  for (int i = 0; i < 64; ++i) {
    rays.push_back(skelgraph::detail::castNodeRays(
        field, none, mesh, m.free_points[std::size_t(i)], m.params.max_ray_length,
        m.params.open_plane_hit_fraction * m.params.max_ray_length));
  }
  const double margin = m.params.search_margin;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(skelgraph::detail::buildNodeShape(
        rays[i++ % rays.size()], mesh, m.params,
        [&](const Vec3& p) { return field.distance(p) > 2 * margin; }));
  }
}
BENCHMARK(BM_NodeShapeAndFrontiers)->Unit(benchmark::kMicrosecond);

// The re-seeding's occupancy grid as the builder makes it: the lattice splat (which cells are
// free) and the open-move masks, over the maze's bounds at the margin, with the floor and
// ceiling planes.
skelgraph::map_detail::OccupancyGrid reseedGrid(const skelgraph::detail::ObstacleField& field,
                                                const skelgraph::SkeletonParams& params) {
  const double margin = params.search_margin;
  return skelgraph::map_detail::OccupancyGrid(field, field.bounds(), margin, margin,
                                              std::size_t(1) << 31);
}

void BM_OccupancyGrid(benchmark::State& state) {
  const Maze& m = maze();
  const skelgraph::detail::ObstacleField field(m.map, m.scene.bounds, m.params);
  std::size_t free = 0;
  for (auto _ : state) free = reseedGrid(field, m.params).freeCount();
  state.counters["free_cells"] = double(free);
}
BENCHMARK(BM_OccupancyGrid)->Unit(benchmark::kMillisecond);

// The re-seeding's grid of the maze and the cell of each vertex of the maze's graph (built
// once), for the passes over that grid that start from the vertices.
struct MazeGrid {
  skelgraph::detail::ObstacleField field{maze().map, maze().scene.bounds, maze().params};
  skelgraph::map_detail::OccupancyGrid grid = reseedGrid(field, maze().params);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> vertex_cells;  ///< (cell, vertex)

  MazeGrid() {
    const skelgraph::BuildResult& built = mazeBuild();
    for (std::uint32_t v = 0; v < built.graph.vertices.size(); ++v) {
      if (const auto cell = grid.cellOf(built.graph.vertices[v].position))
        vertex_cells.emplace_back(std::uint32_t(*cell), v);
    }
  }
};

const MazeGrid& mazeGrid() {
  static const MazeGrid grid;
  return grid;
}

// Grid cycle closing's Voronoi partition of that grid among the vertices of the maze's graph:
// the breadth-first search and the meeting scan, one thread.
void BM_GridVoronoi(benchmark::State& state) {
  const MazeGrid& g = mazeGrid();
  std::size_t meetings = 0;
  for (auto _ : state) {
    const skelgraph::detail::GridVoronoi voronoi(g.grid, g.vertex_cells);
    meetings = voronoi.meetings().size();
  }
  state.counters["free_cells"] = double(g.grid.freeCount());
  state.counters["cells"] = double(g.grid.cellCount());
  state.counters["meetings"] = double(meetings);
}
BENCHMARK(BM_GridVoronoi)->Unit(benchmark::kMillisecond);

// Re-seeding's flood fill of that grid from the cells of the maze graph's vertices (the
// scanline fill, one thread).
void BM_ReachableFrom(benchmark::State& state) {
  const MazeGrid& g = mazeGrid();
  std::vector<std::size_t> seeds;
  for (const auto& [cell, vertex] : g.vertex_cells) seeds.push_back(cell);
  std::size_t reached = 0;
  for (auto _ : state) {
    const auto flags = g.grid.reachableFrom(seeds);
    reached = std::size_t(std::count(flags.begin(), flags.end(), std::uint8_t{1}));
  }
  state.counters["reached"] = double(reached);
}
BENCHMARK(BM_ReachableFrom)->Unit(benchmark::kMillisecond);

void BM_Expansion(benchmark::State& state) {
  const Maze& m = maze();
  skelgraph::BuildOptions options;
  options.threads = int(state.range(0));
  std::size_t vertices = 0;
  for (auto _ : state) {
    const auto result = skelgraph::buildSkeleton(m.map, m.scene.bounds, m.start, m.params, options);
    vertices = result.graph.vertices.size();
  }
  state.counters["vertices"] = double(vertices);
}
BENCHMARK(BM_Expansion)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
