#include "skelgraph/map_setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace skelgraph {

namespace {

constexpr double kColumn = 1.0;        // m, side of a column
constexpr double kSlice = 0.25;        // m, height of a slice of a column
constexpr double kCanopyShare = 0.3;   // of the columns hold foliage at the canopy's underside
constexpr double kOpenShare = 0.2;     // at most, of the columns hold points in the understorey
constexpr double kUnderstorey = 2.0;   // m of open space asked for below the canopy
constexpr double kGroundLayer = 0.5;   // m above the lowest point: the ground's own slices
constexpr double kFoliageDepth = 2.0;  // m above the underside in which foliage is counted
constexpr double kMinFilled = 0.75;    // m of it that a foliage column fills (median)

}  // namespace

std::optional<double> canopyBase(const PointCloud& cloud, double z_low, double z_high) {
  if (cloud.empty() || !(z_high > z_low)) return std::nullopt;
  const auto slices = std::size_t(std::floor((z_high - z_low) / kSlice)) + 1;
  const auto understorey = std::size_t(std::lround(kUnderstorey / kSlice));
  const auto ground = std::size_t(std::lround(kGroundLayer / kSlice));
  const auto depth = std::size_t(std::lround(kFoliageDepth / kSlice));
  const auto min_filled = std::size_t(std::ceil(kMinFilled / kSlice));
  if (slices < ground + understorey + min_filled) return std::nullopt;
  const Aabb box = boundingBox(cloud);
  // Per column the slices that hold a point, as bits (columns are a few hundred thousand at
  // most: a 500 m square).
  const std::size_t words = (slices + 63) / 64;
  std::unordered_map<std::uint64_t, std::size_t> column_of;
  std::vector<std::uint64_t> filled;
  for (const Vec3f& p : cloud.points) {
    if (p.z() < z_low || p.z() > z_high) continue;
    const auto cx = std::uint64_t(std::floor((p.x() - box.min.x()) / kColumn));
    const auto cy = std::uint64_t(std::floor((p.y() - box.min.y()) / kColumn));
    const auto [it, added] = column_of.try_emplace(cx << 32 | cy, filled.size() / words);
    if (added) filled.resize(filled.size() + words, 0);
    const auto s = std::min(slices - 1, std::size_t((p.z() - z_low) / kSlice));
    filled[it->second * words + s / 64] |= std::uint64_t(1) << (s % 64);
  }
  const std::size_t columns = column_of.size();
  const auto has = [&](std::size_t column, std::size_t s) {
    return (filled[column * words + s / 64] >> (s % 64) & 1) != 0;
  };
  std::vector<std::size_t> share(slices, 0);
  for (std::size_t c = 0; c < columns; ++c)
    for (std::size_t s = 0; s < slices; ++s) share[s] += has(c, s) ? 1 : 0;
  const auto open = [&](std::size_t s) { return double(share[s]) <= kOpenShare * double(columns); };

  // The lowest slice dense enough above an open understorey (the crowns thicken gradually
  // above it: the slices between need not be open). The ground's slices do not count
  // against the understorey (a forest with ground has them filled everywhere).
  std::size_t open_run = 0;
  bool open_below = false;
  for (std::size_t s = 0; s + min_filled <= slices; ++s) {
    if (double(share[s]) >= kCanopyShare * double(columns) && open_below) {
      // Foliage or a surface: how much of the depth above the columns here fill.
      std::vector<std::size_t> fill;
      for (std::size_t c = 0; c < columns; ++c) {
        if (!has(c, s)) continue;
        std::size_t n = 0;
        for (std::size_t k = s; k < std::min(slices, s + depth); ++k) n += has(c, k) ? 1 : 0;
        fill.push_back(n);
      }
      std::nth_element(fill.begin(), fill.begin() + std::ptrdiff_t(fill.size() / 2), fill.end());
      if (double(fill[fill.size() / 2]) * kSlice >= kMinFilled) return z_low + double(s) * kSlice;
      return std::nullopt;  // a roof over open space: not a canopy
    }
    if (s >= ground) open_run = open(s) ? open_run + 1 : 0;
    open_below = open_below || open_run >= understorey;
  }
  return std::nullopt;
}

}  // namespace skelgraph
