#include "skeleton/block_depth.hpp"

#include <algorithm>
#include <cstdlib>

namespace skelgraph::detail {

namespace {

// The least city-block distance from `cell` to an occupied cell of the box [lo, hi] (255 if
// none is), by shells of growing distance.
std::uint8_t cityBlockDepth(const map_detail::OccupancyGrid& grid,
                            const std::array<std::size_t, 3>& lo,
                            const std::array<std::size_t, 3>& hi, std::size_t cell) {
  const auto at = grid.coords(cell);
  std::array<long, 3> c{}, l{}, h{};
  long farthest = 0;
  for (std::size_t a = 0; a < 3; ++a) {
    c[a] = long(at[a]);
    l[a] = long(lo[a]);
    h[a] = long(hi[a]);
    farthest += std::max(c[a] - l[a], h[a] - c[a]);
  }
  const auto occupied = [&](long x, long y, long z) {
    return x >= l[0] && x <= h[0] &&
           !grid.isFree(grid.index(std::size_t(x), std::size_t(y), std::size_t(z)));
  };
  for (long r = 1; r <= std::min(farthest, 254L); ++r) {
    for (long z = std::max(l[2], c[2] - r); z <= std::min(h[2], c[2] + r); ++z) {
      const long rz = r - std::abs(z - c[2]);
      for (long y = std::max(l[1], c[1] - rz); y <= std::min(h[1], c[1] + rz); ++y) {
        const long rx = rz - std::abs(y - c[1]);
        if (occupied(c[0] - rx, y, z) || (rx > 0 && occupied(c[0] + rx, y, z)))
          return std::uint8_t(r);
      }
    }
  }
  return 255;
}

}  // namespace

void rankByDepth(const map_detail::OccupancyGrid& grid, const std::array<std::size_t, 3>& lo,
                 const std::array<std::size_t, 3>& hi, const std::vector<std::size_t>& cells,
                 std::vector<std::uint8_t>& depth,
                 std::vector<std::pair<std::uint8_t, std::size_t>>& ranked) {
  const auto& dims = grid.dims();
  const auto face_neighbours_free = [&](std::size_t cell) {
    const auto at = grid.coords(cell);
    for (std::size_t a = 0; a < 3; ++a)
      for (const int s : {-1, 1}) {
        auto n = at;
        if ((s < 0 && n[a] == 0) || (s > 0 && n[a] + 1 == dims[a])) continue;
        n[a] = std::size_t(std::ptrdiff_t(n[a]) + s);
        if (!grid.isFree(grid.index(n[0], n[1], n[2]))) return false;
      }
    return true;
  };
  ranked.clear();
  std::size_t box_cells = 1;
  for (std::size_t a = 0; a < 3; ++a) box_cells *= hi[a] - lo[a] + 1;
  if (std::none_of(cells.begin(), cells.end(), face_neighbours_free)) {
    // Every cell is one step from the occupied cells: no raster needed.
    for (const std::size_t cell : cells) ranked.emplace_back(1, cell);
  } else if (cells.size() * kCellsPerDirectDepth <= box_cells) {
    // Few cells (the edge of the enclosed space, the usual online case): each one's shells
    // of equal city-block distance, nearest first, up to the first that meets an occupied
    // cell of the box. The raster's sweeps give that same least distance.
    for (const std::size_t cell : cells)
      ranked.emplace_back(cityBlockDepth(grid, lo, hi, cell), cell);
  } else {
    // Two sweeps of the city-block distance, each taking the three neighbours it has passed.
    const std::size_t px = hi[0] - lo[0] + 3, py = hi[1] - lo[1] + 3, pz = hi[2] - lo[2] + 3;
    const auto pxy = std::ptrdiff_t(px * py);
    const auto local = [&](std::size_t x, std::size_t y, std::size_t z) {
      return (x - lo[0] + 1) + px * ((y - lo[1] + 1) + py * (z - lo[2] + 1));
    };
    depth.assign(px * py * pz, 255);
    for (std::size_t z = lo[2]; z <= hi[2]; ++z)
      for (std::size_t y = lo[1]; y <= hi[1]; ++y) {
        std::uint8_t* row = depth.data() + local(lo[0], y, z);
        for (std::size_t x = lo[0]; x <= hi[0]; ++x)
          if (!grid.isFree(grid.index(x, y, z))) row[x - lo[0]] = 0;
      }
    const auto sweep = [&](std::ptrdiff_t step) {
      const std::array<std::ptrdiff_t, 3> back{-step, -step * std::ptrdiff_t(px), -step * pxy};
      for (std::size_t iz = 0; iz + 2 < pz; ++iz)
        for (std::size_t iy = 0; iy + 2 < py; ++iy) {
          const std::size_t z = step > 0 ? lo[2] + iz : hi[2] - iz;
          const std::size_t y = step > 0 ? lo[1] + iy : hi[1] - iy;
          std::uint8_t* d = depth.data() + local(step > 0 ? lo[0] : hi[0], y, z);
          for (std::size_t ix = 0; ix + 2 < px; ++ix, d += step) {
            if (*d == 0) continue;
            unsigned best = *d;
            for (const std::ptrdiff_t o : back) best = std::min(best, unsigned(d[o]) + 1u);
            *d = std::uint8_t(std::min(best, 255u));
          }
        }
    };
    sweep(1);
    sweep(-1);
    for (const std::size_t cell : cells) {
      const auto at = grid.coords(cell);
      ranked.emplace_back(depth[local(at[0], at[1], at[2])], cell);
    }
  }
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
}

}  // namespace skelgraph::detail
