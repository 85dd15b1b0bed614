#include "map/distance_transform.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>

namespace skelgraph::map_detail {

namespace {

// Scratch space for one line, reused across lines (no allocation per line).
struct LineScratch {
  std::vector<std::int64_t> f;      // input squared distances of the line
  std::vector<std::uint32_t> feat;  // input features of the line
  std::vector<int> site;            // parabolas of the lower envelope (their positions)
  std::vector<double> from;         // where each envelope parabola starts to be the lowest

  explicit LineScratch(std::size_t n) : f(n), feat(n), site(n), from(n + 1) {}
};

// One line of n voxels starting at sq/ft with the given stride: replaces each value by the
// minimum over q of (p - q)^2 + f(q), and each feature by the minimising q's feature.
void transformLine(std::uint32_t* sq, std::uint32_t* ft, int n, std::size_t stride,
                   LineScratch& s) {
  int k = -1;  // last parabola of the envelope
  for (int q = 0; q < n; ++q) {
    const std::uint32_t value = sq[std::size_t(q) * stride];
    s.f[q] = value;
    s.feat[q] = ft[std::size_t(q) * stride];
    if (value == kInfiniteSquared) continue;  // no parabola: nothing to add
    const double fq = double(s.f[q]) + double(q) * q;
    double start = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      const int v = s.site[k];
      // Where the parabolas of q and v intersect; q wins to the right of it.
      start = (fq - (double(s.f[v]) + double(v) * v)) / (2.0 * (q - v));
      if (start > s.from[k]) break;
      --k;
    }
    if (k < 0) start = -std::numeric_limits<double>::infinity();
    ++k;
    s.site[k] = q;
    s.from[k] = start;
  }
  if (k < 0) return;  // the line has no finite value: it stays infinite
  s.from[k + 1] = std::numeric_limits<double>::infinity();
  int j = 0;
  for (int p = 0; p < n; ++p) {
    while (s.from[j + 1] < p) ++j;
    const int v = s.site[j];
    const std::int64_t d = std::int64_t(p - v) * (p - v) + s.f[v];
    sq[std::size_t(p) * stride] = std::uint32_t(d);
    ft[std::size_t(p) * stride] = s.feat[v];
  }
}

}  // namespace

void squaredDistanceTransform(const std::array<int, 3>& dims, std::vector<std::uint32_t>& squared,
                              std::vector<std::uint32_t>& feature) {
  const auto nx = std::size_t(dims[0]), ny = std::size_t(dims[1]), nz = std::size_t(dims[2]);
  LineScratch scratch(std::max({nx, ny, nz}));
  // x lines are contiguous; y and z lines are strided, but a z-slice (y pass) and the
  // x-neighbouring z lines (z pass) share cache lines, so the strides stay affordable.
  for (std::size_t z = 0; z < nz; ++z)
    for (std::size_t y = 0; y < ny; ++y) {
      const std::size_t at = nx * (y + ny * z);
      transformLine(&squared[at], &feature[at], int(nx), 1, scratch);
    }
  for (std::size_t z = 0; z < nz; ++z)
    for (std::size_t x = 0; x < nx; ++x) {
      const std::size_t at = x + nx * ny * z;
      transformLine(&squared[at], &feature[at], int(ny), nx, scratch);
    }
  for (std::size_t y = 0; y < ny; ++y)
    for (std::size_t x = 0; x < nx; ++x) {
      const std::size_t at = x + nx * y;
      transformLine(&squared[at], &feature[at], int(nz), nx * ny, scratch);
    }
}

}  // namespace skelgraph::map_detail
