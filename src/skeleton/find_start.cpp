#include "map/enclosure.hpp"
#include "skeleton/floor_check.hpp"
#include "skeleton/obstacle_field.hpp"
#include "skelgraph/skeleton.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace skelgraph {

namespace {

// The 26 directions of the axes, edge and corner diagonals.
std::vector<Vec3> compassDirections() {
  std::vector<Vec3> dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x != 0 || y != 0 || z != 0) dirs.push_back(Vec3(x, y, z).normalized());
  return dirs;
}

}  // namespace

namespace detail {

// More than the ray's stopping distance (a margin and 5 %).
constexpr double kStartClearance = 1.1;
// Lattice points the start search may hold (8 bytes each).
constexpr double kMaxStartLattice = 5e7;

bool enclosedByMap(const ObstacleField& field, const Vec3& p, double reach, int min_hits) {
  static const std::vector<Vec3> dirs = compassDirections();
  const auto allowed_misses = dirs.size() - std::size_t(std::clamp(min_hits, 0, int(dirs.size())));
  std::size_t misses = 0;
  for (const Vec3& dir : dirs) {
    if (field.castRay(p, dir, reach).target == HitTarget::None && ++misses > allowed_misses) {
      return false;
    }
  }
  return true;
}

}  // namespace detail

// Automatic start: the lattice point with the largest clearance, among those that are
// enclosed by the map and (with floor checks on) have a floor below. Largest clearance puts
// the root in the middle of a room or junction, where the first polyhedron sees the most.
//
// Candidates are taken in order of decreasing clearance (ties: lattice order) until one
// passes the ray tests, but only the first few are ever needed, so not every clearance is
// computed: those of every second lattice point in x and y are, and the others get an upper
// bound from them (clearance is 1-Lipschitz: d(p) <= d(q) + |p - q|) and the bounding
// planes, and are computed only when their bound could put them ahead of the best known
// one. The order taken is exactly that of sorting all clearances (about 4x fewer queries).
std::optional<Vec3> detail::findStartWhere(const DistanceMap& map, const Aabb& bounds,
                                           const SkeletonParams& params,
                                           const std::function<bool(const Vec3&)>& accept,
                                           const std::function<bool(const Vec3&)>& accept_late) {
  params.validate();
  const detail::ObstacleField field(map, bounds, params);
  const double spacing = std::max(0.5, 2 * params.resolution);
  const Vec3 size = bounds.extent();
  // One clearance per lattice point: a city's bounds at half a metre would not fit.
  const double lattice = std::max(1.0, std::floor(size.x() / spacing)) *
                         std::max(1.0, std::floor(size.y() / spacing)) *
                         std::max(1.0, std::floor(size.z() / spacing));
  if (!(lattice <= kMaxStartLattice)) {
    std::ostringstream s;
    s << "the automatic start search would test " << lattice << " lattice points (bounds "
      << size.x() << " x " << size.y() << " x " << size.z() << " m, at " << spacing
      << " m), more than " << kMaxStartLattice << "; give a start position";
    throw std::invalid_argument(s.str());
  }
  const int nx = std::max(1, int(size.x() / spacing));
  const int ny = std::max(1, int(size.y() / spacing));
  const int nz = std::max(1, int(size.z() / spacing));
  // A ray stops a little short of the margin (castRay's tolerance): from a point closer
  // than that to an obstacle every ray ends at once, and would count as a hit.
  const double min_clearance = kStartClearance * params.search_margin;
  const auto index = [&](int ix, int iy, int iz) { return std::size_t(ix + nx * (iy + ny * iz)); };
  // Cell centres of a lattice spread evenly over the bounds.
  const auto point = [&](int ix, int iy, int iz) {
    return Vec3(bounds.min + Vec3((ix + 0.5) * size.x() / nx, (iy + 0.5) * size.y() / ny,
                                  (iz + 0.5) * size.z() / nz));
  };
  // The bounding planes alone bound the clearance from above.
  const auto plane_bound = [&](const Vec3& p) {
    return std::min(bounds.max.z() - p.z(),
                    params.artificial_floor ? p.z() - bounds.min.z() : HUGE_VAL);
  };
  // Clearances from max_ray_length on exclude a point, so the searches stop there (most of
  // the lattice of an open or cave map is far from everything). A capped value is still a
  // valid Lipschitz bound for every candidate, whose clearance is below the cap.
  const auto clearance = [&](const Vec3& p) {
    return field.distanceUpTo(p, params.max_ray_length);
  };
  const std::size_t count = std::size_t(nx) * std::size_t(ny) * std::size_t(nz);
  std::vector<double> exact(count, std::nan(""));
  const auto coarse = [](int i) { return i % 2 == 0; };
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; iy += 2)
      for (int ix = 0; ix < nx; ix += 2) {
        const Vec3 p = point(ix, iy, iz);
        // A point the extra test refuses is never taken: no query for it (the bounds of
        // its neighbours use the others, still upper bounds).
        if (plane_bound(p) > min_clearance && (!accept || accept(p)))
          exact[index(ix, iy, iz)] = clearance(p);
      }

  struct Entry {
    double key;  // exact clearance, or an upper bound of it
    std::size_t index;
  };
  // Largest key first; among equal keys the lower lattice index (the sort's tie order).
  const auto before = [](const Entry& a, const Entry& b) {
    return a.key < b.key || (a.key == b.key && a.index > b.index);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(before)> known(before), bounded(before);
  const auto admit = [&](std::size_t i, double value) {
    if (value > min_clearance && value < params.max_ray_length) known.push({value, i});
  };
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const std::size_t i = index(ix, iy, iz);
        const Vec3 p = point(ix, iy, iz);
        if (coarse(ix) && coarse(iy)) {
          if (!std::isnan(exact[i])) admit(i, exact[i]);
          continue;
        }
        double bound = plane_bound(p);
        for (int jy = iy - 1; jy <= iy + 1; ++jy)
          for (int jx = ix - 1; jx <= ix + 1; ++jx) {
            if (jx < 0 || jy < 0 || jx >= nx || jy >= ny || !coarse(jx) || !coarse(jy)) continue;
            const double d = exact[index(jx, jy, iz)];
            if (!std::isnan(d)) bound = std::min(bound, d + (p - point(jx, jy, iz)).norm());
          }
        if (bound > min_clearance && (!accept || accept(p))) bounded.push({bound, i});
      }

  const auto coords = [&](std::size_t i) {
    return std::array<int, 3>{int(i % std::size_t(nx)),
                              int((i / std::size_t(nx)) % std::size_t(ny)),
                              int(i / (std::size_t(nx) * std::size_t(ny)))};
  };
  for (;;) {
    // A bounded point whose bound is not below the best known clearance may come first.
    while (!bounded.empty() && (known.empty() || bounded.top().key >= known.top().key)) {
      const std::size_t i = bounded.top().index;
      bounded.pop();
      const auto c = coords(i);
      admit(i, clearance(point(c[0], c[1], c[2])));
    }
    if (known.empty()) return std::nullopt;
    const auto c = coords(known.top().index);
    known.pop();
    const Vec3 p = point(c[0], c[1], c[2]);
    if (params.floor_check && !detail::floorHeightBelow(field, p, params.max_ray_length)) {
      continue;
    }
    if (accept_late && !accept_late(p)) continue;
    // Without the inside restriction the start may stand in the open, as the growth may.
    const int min_hits = map_detail::enclosureHitsFor(params.inside_fraction);
    if (min_hits == 0 || detail::enclosedByMap(field, p, params.max_ray_length, min_hits)) return p;
  }
}

std::optional<Vec3> detail::findStartInside(const DistanceMap& map, const Aabb& bounds,
                                            const SkeletonParams& params,
                                            const map_detail::OccupancyGrid& grid,
                                            const std::vector<std::uint64_t>& inside) {
  // In the largest piece: an OctoMap's free space, bounded by unknown voxels, falls into
  // pieces, and a start in a small one would leave the rest without a graph.
  const std::vector<std::uint64_t> largest = grid.largestComponent(inside);
  return findStartWhere(map, bounds, params,
                        [&](const Vec3& p) { return map_detail::testPointBit(grid, largest, p); });
}

std::optional<Vec3> findStart(const DistanceMap& map, const Aabb& bounds,
                              const SkeletonParams& params) {
  params.validate();
  if (!(params.inside_fraction > 0)) return detail::findStartWhere(map, bounds, params, {});
  // The build's own test of the enclosed space, on the grid the build makes.
  const detail::ObstacleField field(map, bounds, params);
  const map_detail::OccupancyGrid grid(field, bounds, params.search_margin, params.search_margin,
                                       std::size_t(1) << 31);
  return detail::findStartInside(
      map, bounds, params, grid,
      map_detail::enclosedCells(
          grid, map_detail::enclosureHitsFor(params.inside_fraction),
          map_detail::EnclosureFaces::ofBuild(bounds, params.artificial_floor, std::nullopt, 0)));
}

}  // namespace skelgraph
