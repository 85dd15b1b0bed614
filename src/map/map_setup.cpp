#include "skelgraph/map_setup.hpp"

#include "map/cloud_kdtree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace skelgraph {

namespace {

using detail::CloudAdaptor;
using Tree = detail::CloudKdTree;

// The lowest and highest z of the points that are not strays: a point counts when the
// 3 x 3 x 3 block of kStrayVoxel cells around it holds at least kStrayNeighbours points. A
// quantile cut off real structure that few points describe (a cave's deepest pocket, a roof
// rising at one end); a reflection or a speck of dust has no neighbours.
constexpr double kStrayVoxel = 0.5;
constexpr std::size_t kStrayNeighbours = 3;

std::pair<double, double> zExtremes(const PointCloud& cloud) {
  const Aabb box = boundingBox(cloud);
  const auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x & 0x1fffff) << 42) | (std::uint64_t(y & 0x1fffff) << 21) |
           std::uint64_t(z & 0x1fffff);
  };
  struct Cell {
    std::int64_t x, y, z;
    std::uint32_t points = 0;
    float low = 0, high = 0;
  };
  // Per cell its points and their z range; a point is a stray exactly when its cell's block
  // holds too few, so the cells decide for all their points at once.
  std::unordered_map<std::uint64_t, Cell> cells;
  cells.reserve(cloud.size() / 8 + 16);
  for (const Vec3f& p : cloud.points) {
    const auto c = [&](int a) {
      return std::int64_t(std::floor((double(p[a]) - box.min[a]) / kStrayVoxel));
    };
    Cell& cell = cells[key(c(0), c(1), c(2))];
    if (cell.points++ == 0) {
      cell.x = c(0);
      cell.y = c(1);
      cell.z = c(2);
      cell.low = cell.high = p.z();
    }
    cell.low = std::min(cell.low, p.z());
    cell.high = std::max(cell.high, p.z());
  }
  double low = HUGE_VAL, high = -HUGE_VAL;
  for (const auto& [k, cell] : cells) {
    if (cell.low >= low && cell.high <= high) continue;  // cannot move either extreme
    std::size_t n = 0;
    for (std::int64_t dz = -1; dz <= 1 && n < kStrayNeighbours; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = cells.find(key(cell.x + dx, cell.y + dy, cell.z + dz));
          if (it != cells.end()) n += it->second.points;
        }
    if (n < kStrayNeighbours) continue;
    low = std::min(low, double(cell.low));
    high = std::max(high, double(cell.high));
  }
  if (low > high) return {box.min.z(), box.max.z()};  // nothing but strays
  return {low, high};
}

}  // namespace

FloorCeiling detectFloorCeiling(const PointCloud& cloud, double bin) {
  if (cloud.empty()) throw std::invalid_argument("detectFloorCeiling: the cloud is empty");
  FloorCeiling out;
  std::tie(out.z_low, out.z_high) = zExtremes(cloud);
  const auto bins = std::size_t(std::floor((out.z_high - out.z_low) / bin)) + 1;
  if (bins < 4) return out;  // flat: no room for a floor below a ceiling
  std::vector<std::size_t> count(bins, 0);
  for (const Vec3f& p : cloud.points) {
    if (p.z() < out.z_low || p.z() > out.z_high) continue;
    ++count[std::min(bins - 1, std::size_t((p.z() - out.z_low) / bin))];
  }
  const double mean =
      double(std::accumulate(count.begin(), count.end(), std::size_t{0})) / double(bins);
  const double fullest = double(*std::max_element(count.begin(), count.end()));
  const double threshold = std::max(2.5 * mean, 0.25 * fullest);
  const auto centre = [&](std::size_t b) { return out.z_low + (double(b) + 0.5) * bin; };
  // A floor has (nearly) nothing below it and a ceiling nothing above: a dense layer in
  // the middle of a sloping mine or a mezzanine is neither, nor the flat part of a cave's
  // roof that rises at one end (its higher part, a few percent of the points, would be cut).
  const double total = double(cloud.size());
  constexpr double kBeyondLayer = 0.005;
  // The bin beside the layer is the layer's own spread (a noisy scan's floor is thicker
  // than a bin), not something beyond it.
  double below = 0;
  for (std::size_t b = 0; b < bins / 2; ++b) {
    if (double(count[b]) >= threshold) {
      const double spread = b > 0 ? double(count[b - 1]) : 0;
      if (below - spread <= kBeyondLayer * total) out.floor = centre(b);
      break;
    }
    below += double(count[b]);
  }
  double above = 0;
  for (std::size_t b = bins; b-- > bins / 2;) {
    if (double(count[b]) >= threshold) {
      const double spread = b + 1 < bins ? double(count[b + 1]) : 0;
      if (above - spread <= kBeyondLayer * total) out.ceiling = centre(b);
      break;
    }
    above += double(count[b]);
  }
  if (!out.ceiling) out.canopy = canopyBase(cloud, out.z_low, out.z_high);
  return out;
}

Aabb suggestBounds(const PointCloud& cloud, const FloorCeiling& layers, double margin) {
  Aabb box = boundingBox(cloud);
  box.min.z() = layers.floor.value_or(layers.z_low);
  box.max.z() = layers.ceiling.value_or(layers.z_high);
  box.min -= Vec3::Constant(margin);
  box.max += Vec3::Constant(margin);
  // Under a canopy, not in it: its leaves are not space a robot plans through.
  if (!layers.ceiling && layers.canopy) box.max.z() = *layers.canopy - margin;
  return box;
}

double groundCoverage(const PointCloud& cloud, double below) {
  if (cloud.empty()) return 0;
  constexpr double kColumn = 1.0, kSlab = 0.3, kFilled = 0.5, cell = 0.25;
  const auto per_column = std::int64_t(std::ceil(kColumn / cell));
  const Aabb box = boundingBox(cloud);
  const auto index = [&](double v, double lo, double side) {
    return std::int64_t(std::floor((v - lo) / side));
  };
  const auto key = [](std::int64_t x, std::int64_t y) {
    return (std::uint64_t(x) << 32) | std::uint64_t(std::uint32_t(y));
  };
  // Per column its kLowest lowest heights, the last of them taken as its bottom: a stray
  // point or two under a floor does not lift the slab off it.
  constexpr std::size_t kLowest = 4;
  struct Lowest {
    std::array<float, kLowest> z;
    std::size_t count = 0;
    float bottom() const { return z[count - 1]; }
  };
  std::unordered_map<std::uint64_t, Lowest> columns;
  for (const Vec3f& p : cloud.points) {
    if (p.z() >= below) continue;
    const auto k = key(index(p.x(), box.min.x(), kColumn), index(p.y(), box.min.y(), kColumn));
    Lowest& low = columns[k];
    if (low.count < kLowest) {
      low.z[low.count++] = p.z();
    } else if (p.z() < low.z[kLowest - 1]) {
      low.z[kLowest - 1] = p.z();
    } else {
      continue;
    }
    std::sort(low.z.begin(), low.z.begin() + std::ptrdiff_t(low.count));
  }
  // The cells of each column's bottom slab that hold a point.
  std::unordered_map<std::uint64_t, std::vector<bool>> filled;
  for (const Vec3f& p : cloud.points) {
    const std::int64_t cx = index(p.x(), box.min.x(), kColumn);
    const std::int64_t cy = index(p.y(), box.min.y(), kColumn);
    const auto k = key(cx, cy);
    if (p.z() >= below || p.z() > columns[k].bottom() + kSlab) continue;
    auto& cells = filled[k];
    if (cells.empty()) cells.assign(std::size_t(per_column * per_column), false);
    const std::int64_t sx = std::clamp<std::int64_t>(
        index(p.x(), box.min.x() + double(cx) * kColumn, cell), 0, per_column - 1);
    const std::int64_t sy = std::clamp<std::int64_t>(
        index(p.y(), box.min.y() + double(cy) * kColumn, cell), 0, per_column - 1);
    cells[std::size_t(sx + per_column * sy)] = true;
  }
  std::size_t ground = 0;
  for (const auto& [k, cells] : filled) {
    const auto n = std::size_t(std::count(cells.begin(), cells.end(), true));
    if (double(n) >= kFilled * double(cells.size())) ++ground;
  }
  return columns.empty() ? 0.0 : double(ground) / double(columns.size());
}

double estimateResolution(const PointCloud& cloud, std::size_t samples) {
  if (cloud.size() < 2) return 0;
  const CloudAdaptor adaptor{&cloud};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const std::size_t step = std::max<std::size_t>(1, cloud.size() / samples);
  std::vector<float> spacing;
  for (std::size_t i = 0; i < cloud.size(); i += step) {
    std::uint32_t index[2];
    float squared[2];
    nanoflann::KNNResultSet<float, std::uint32_t> result(2);
    result.init(index, squared);
    tree.findNeighbors(result, cloud.points[i].data(), nanoflann::SearchParams());
    // Duplicates (distance 0) say nothing about the spacing.
    if (result.size() == 2 && squared[1] > 0) spacing.push_back(std::sqrt(squared[1]));
  }
  if (spacing.empty()) return 0;
  std::nth_element(spacing.begin(), spacing.begin() + std::ptrdiff_t(spacing.size() / 2),
                   spacing.end());
  return spacing[spacing.size() / 2];
}

PointCloud voxelDownsample(const PointCloud& cloud, double voxel) {
  if (!(voxel > 0)) throw std::invalid_argument("voxelDownsample: voxel size must be positive");
  // Voxel keys of 21 bits per axis around the box minimum (2 million voxels a side).
  const Aabb box = cloud.empty() ? Aabb{} : boundingBox(cloud);
  const double cells = (box.extent() / voxel).maxCoeff();
  if (cells >= double(1 << 21))
    throw std::invalid_argument("voxelDownsample: the cloud spans more than 2^21 voxels");
  // An open-addressing set of voxel keys (linear probing, at most half full): several
  // times faster than std::unordered_set on million-point clouds, where this runs for
  // every build to see whether thinning pays.
  std::size_t capacity = 16;
  while (capacity < 2 * cloud.size()) capacity *= 2;
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // keys use 63 bits at most
  std::vector<std::uint64_t> slots(capacity, kEmpty);
  PointCloud out;
  for (const Vec3f& p : cloud.points) {
    const Vec3 c = (p.cast<double>() - box.min) / voxel;
    const std::uint64_t key =
        (std::uint64_t(c.x()) << 42) | (std::uint64_t(c.y()) << 21) | std::uint64_t(c.z());
    std::size_t i = std::size_t((key * 0x9e3779b97f4a7c15ULL) >> 20) & (capacity - 1);
    while (slots[i] != kEmpty && slots[i] != key) i = (i + 1) & (capacity - 1);
    if (slots[i] == kEmpty) {
      slots[i] = key;
      out.points.push_back(p);
    }
  }
  return out;
}

PointCloud removeOutliers(const PointCloud& cloud, int k, double std_ratio, double median_factor) {
  if (k < 1) throw std::invalid_argument("removeOutliers: k must be at least 1");
  const auto n = std::size_t(k) + 1;  // the point itself comes first
  if (cloud.size() <= n) return cloud;
  const CloudAdaptor adaptor{&cloud};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<double> mean_distance(cloud.size());
  std::vector<std::uint32_t> index(n);
  std::vector<float> squared(n);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    nanoflann::KNNResultSet<float, std::uint32_t> result(n);
    result.init(index.data(), squared.data());
    tree.findNeighbors(result, cloud.points[i].data(), nanoflann::SearchParams());
    double sum = 0;
    for (std::size_t j = 1; j < result.size(); ++j) sum += std::sqrt(double(squared[j]));
    mean_distance[i] = sum / double(result.size() - 1);
  }
  const double mean =
      std::accumulate(mean_distance.begin(), mean_distance.end(), 0.0) / double(cloud.size());
  double variance = 0;
  for (double d : mean_distance) variance += (d - mean) * (d - mean);
  std::vector<double> sorted = mean_distance;
  const auto middle = sorted.begin() + std::ptrdiff_t(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  const double limit = std::max(mean + std_ratio * std::sqrt(variance / double(cloud.size())),
                                median_factor * *middle);
  PointCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (mean_distance[i] <= limit) out.points.push_back(cloud.points[i]);
  return out;
}

}  // namespace skelgraph
