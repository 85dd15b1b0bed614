// The maze: a square grid of 3 m cells, a perfect maze carved by randomised depth-first
// search, then some interior walls knocked out to make loops (the paper's 60x60x2.5 m maze).

#include "scenes/box_solids.hpp"
#include "scenes/scene_builders.hpp"
#include "scenes/scene_rng.hpp"

#include <cmath>
#include <vector>

namespace skelgraph::scenes_detail {

namespace {

constexpr double kCell = 3.0;        // m, target cell size (corridors about 3 m wide)
constexpr double kWallHeight = 2.5;  // m
constexpr double kWallThickness = 0.2;
constexpr double kLoopFraction = 0.1;  // of the walls left standing in the perfect maze

// Walls on the grid lines: vertical[i][j] separates cell (i,j) from (i+1,j) (x direction),
// horizontal[i][j] separates (i,j) from (i,j+1); the outer boundary is not stored (always on).
struct Grid {
  std::size_t n;
  std::vector<char> vertical, horizontal;  // (n-1) x n and n x (n-1), 1 = wall stands
  explicit Grid(std::size_t cells)
      : n(cells), vertical((cells - 1) * cells, 1), horizontal(cells * (cells - 1), 1) {}
  char& v(std::size_t i, std::size_t j) { return vertical[i * n + j]; }
  char& h(std::size_t i, std::size_t j) { return horizontal[i * (n - 1) + j]; }
};

void carvePerfectMaze(Grid& g, SceneRng& rng) {
  std::vector<char> seen(g.n * g.n, 0);
  std::vector<std::size_t> stack{rng.index(g.n * g.n)};
  seen[stack.back()] = 1;
  while (!stack.empty()) {
    const std::size_t c = stack.back(), i = c / g.n, j = c % g.n;
    std::vector<std::size_t> next;  // unvisited neighbours
    if (i > 0 && !seen[c - g.n]) next.push_back(c - g.n);
    if (i + 1 < g.n && !seen[c + g.n]) next.push_back(c + g.n);
    if (j > 0 && !seen[c - 1]) next.push_back(c - 1);
    if (j + 1 < g.n && !seen[c + 1]) next.push_back(c + 1);
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    const std::size_t d = next[rng.index(next.size())], di = d / g.n, dj = d % g.n;
    if (di != i)
      g.v(std::min(i, di), j) = 0;
    else
      g.h(i, std::min(j, dj)) = 0;
    seen[d] = 1;
    stack.push_back(d);
  }
}

// Walls touching interior grid node (a, b), 1 <= a, b <= n-1 (node a sits at x = a * cell).
int wallsAtNode(Grid& g, std::size_t a, std::size_t b) {
  return g.v(a - 1, b - 1) + g.v(a - 1, b) + g.h(a - 1, b - 1) + g.h(a, b - 1);
}

// Removes interior walls; returns how many. In a perfect maze every removal closes exactly
// one cycle of the cell graph. A removal that leaves a grid node with no wall at all would
// make that cycle contractible (it encloses nothing), so those are skipped: then each removal
// adds one loop of free space.
std::size_t openLoops(Grid& g, SceneRng& rng) {
  struct WallRef {
    bool is_vertical;
    std::size_t i, j;
  };
  std::vector<WallRef> standing;
  for (std::size_t i = 0; i + 1 < g.n; ++i)
    for (std::size_t j = 0; j < g.n; ++j) {
      if (g.v(i, j)) standing.push_back({true, i, j});
      if (g.h(j, i)) standing.push_back({false, j, i});
    }
  shuffle(standing, rng);
  const auto target = std::size_t(std::lround(kLoopFraction * double(standing.size())));
  std::size_t removed = 0;
  for (const WallRef& w : standing) {
    if (removed == target) break;
    // The wall's two end nodes; boundary nodes always keep the outer wall.
    const std::size_t a0 = w.is_vertical ? w.i + 1 : w.i, b0 = w.is_vertical ? w.j : w.j + 1;
    const std::size_t a1 = w.is_vertical ? a0 : a0 + 1, b1 = w.is_vertical ? b0 + 1 : b0;
    auto interior = [&](std::size_t a, std::size_t b) {
      return a > 0 && b > 0 && a < g.n && b < g.n;
    };
    if ((interior(a0, b0) && wallsAtNode(g, a0, b0) == 1) ||
        (interior(a1, b1) && wallsAtNode(g, a1, b1) == 1))
      continue;
    (w.is_vertical ? g.v(w.i, w.j) : g.h(w.i, w.j)) = 0;
    ++removed;
  }
  return removed;
}

std::vector<SolidBox> wallBoxes(Grid& g, double cell, double half) {
  std::vector<SolidBox> boxes;
  auto line = [&](std::size_t k) { return -half + double(k) * cell; };
  auto add = [&](double x0, double y0, double x1, double y1) {
    SolidBox b = wallBox(Vec3(x0, y0, 0), Vec3(x1, y1, 0), kWallThickness, 0, kWallHeight);
    // Keep the outer walls inside the square, so the cloud stays inside the bounds.
    b.min.x() = std::max(b.min.x(), -half);
    b.min.y() = std::max(b.min.y(), -half);
    b.max.x() = std::min(b.max.x(), half);
    b.max.y() = std::min(b.max.y(), half);
    boxes.push_back(b);
  };
  for (std::size_t k = 0; k < g.n; ++k) {  // the closed outer boundary
    add(-half, line(k), -half, line(k + 1));
    add(half, line(k), half, line(k + 1));
    add(line(k), -half, line(k + 1), -half);
    add(line(k), half, line(k + 1), half);
  }
  for (std::size_t i = 0; i + 1 < g.n; ++i)
    for (std::size_t j = 0; j < g.n; ++j) {
      if (g.v(i, j)) add(line(i + 1), line(j), line(i + 1), line(j + 1));
      if (g.h(j, i)) add(line(j), line(i + 1), line(j + 1), line(i + 1));
    }
  return boxes;
}

}  // namespace

Scene buildMaze(const SceneOptions& options) {
  SceneRng rng(options.seed);
  const double size = options.size, half = size / 2;
  const auto n = std::max<std::size_t>(2, std::size_t(std::floor(size / kCell + 1e-9)));
  const double cell = size / double(n);

  Grid grid(n);
  carvePerfectMaze(grid, rng);
  Scene scene;
  scene.loops = openLoops(grid, rng);

  std::vector<SolidBox> boxes = wallBoxes(grid, cell, half);
  if (options.with_floor)
    boxes.push_back({Vec3(-half, -half, -0.2), Vec3(half, half, 0), kFaceZMax});
  sampleBoxUnion(boxes, options.point_spacing, scene.cloud);

  scene.bounds = {Vec3(-half, -half, 0), Vec3(half, half, kWallHeight)};
  scene.preset = "maze";
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      scene.probes.emplace_back(-half + (double(i) + 0.5) * cell, -half + (double(j) + 0.5) * cell,
                                1.2);
  scene.start = scene.probes[(n / 2) * n + n / 2];
  scene.storey_floors = {0.0};
  return scene;
}

}  // namespace skelgraph::scenes_detail
