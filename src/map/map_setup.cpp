#include "skelgraph/map_setup.hpp"

#include "map/cloud_kdtree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

namespace skelgraph {

namespace {

using detail::CloudAdaptor;
using Tree = detail::CloudKdTree;

// The low and high quantiles of the cloud's z (nth_element on one copy: the second
// selection runs only on the part above the first).
std::pair<double, double> zQuantiles(const PointCloud& cloud, double low, double high) {
  std::vector<float> z(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) z[i] = cloud.points[i].z();
  const auto lo = std::ptrdiff_t(low * double(z.size() - 1));
  const auto hi = std::ptrdiff_t(high * double(z.size() - 1));
  std::nth_element(z.begin(), z.begin() + lo, z.end());
  const double z_low = z[std::size_t(lo)];
  std::nth_element(z.begin() + lo, z.begin() + hi, z.end());
  return {z_low, z[std::size_t(hi)]};
}

}  // namespace

FloorCeiling detectFloorCeiling(const PointCloud& cloud, double bin) {
  if (cloud.empty()) throw std::invalid_argument("detectFloorCeiling: the cloud is empty");
  FloorCeiling out;
  std::tie(out.z_low, out.z_high) = zQuantiles(cloud, 0.001, 0.999);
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
  // the middle of a sloping mine or a mezzanine is neither.
  const double total = double(cloud.size());
  double below = 0;
  for (std::size_t b = 0; b < bins / 2; ++b) {
    if (double(count[b]) >= threshold) {
      if (below <= 0.05 * total) out.floor = centre(b);
      break;
    }
    below += double(count[b]);
  }
  double above = 0;
  for (std::size_t b = bins; b-- > bins / 2;) {
    if (double(count[b]) >= threshold) {
      if (above <= 0.05 * total) out.ceiling = centre(b);
      break;
    }
    above += double(count[b]);
  }
  return out;
}

Aabb suggestBounds(const PointCloud& cloud, const FloorCeiling& layers, double margin) {
  Aabb box = boundingBox(cloud);
  box.min.z() = layers.floor.value_or(layers.z_low);
  box.max.z() = layers.ceiling.value_or(layers.z_high);
  box.min -= Vec3::Constant(margin);
  box.max += Vec3::Constant(margin);
  return box;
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

PointCloud removeOutliers(const PointCloud& cloud, int k, double std_ratio) {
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
  const double limit = mean + std_ratio * std::sqrt(variance / double(cloud.size()));
  PointCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (mean_distance[i] <= limit) out.points.push_back(cloud.points[i]);
  return out;
}

}  // namespace skelgraph
