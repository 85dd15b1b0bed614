#include "tiles/tile_pieces.hpp"

#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>

namespace skelgraph::detail {

namespace {

// Points per axis: one in the middle of each step of the extent.
std::size_t stepsAlong(double extent, double spacing) {
  return std::size_t(std::max(1.0, std::floor(extent / spacing)));
}

// Vertices bucketed in cubes one ray long: those a point can see lie in the 27 cubes
// around its own.
class VertexBuckets {
 public:
  VertexBuckets(const std::vector<Vertex>& vertices, std::size_t first, double cube) : cube_(cube) {
    for (std::size_t i = first; i < vertices.size(); ++i) {
      buckets_[key(cellOf(vertices[i].position))].push_back(vertices[i].position);
    }
  }

  // The vertices within `reach` of p, nearest first: a near one is likelier to be seen.
  std::vector<Vec3> near(const Vec3& p, double reach) const {
    std::vector<std::pair<double, Vec3>> found;
    const std::array<std::int64_t, 3> c = cellOf(p);
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = buckets_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == buckets_.end()) continue;
          for (const Vec3& v : it->second) {
            const double d = (v - p).norm();
            if (d <= reach) found.emplace_back(d, v);
          }
        }
      }
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
      return a.first < b.first ||
             (a.first == b.first && std::lexicographical_compare(a.second.begin(), a.second.end(),
                                                                 b.second.begin(), b.second.end()));
    });
    std::vector<Vec3> out;
    out.reserve(found.size());
    for (const auto& entry : found) out.push_back(entry.second);
    return out;
  }

 private:
  std::array<std::int64_t, 3> cellOf(const Vec3& p) const {
    return {std::int64_t(std::floor(p.x() / cube_)), std::int64_t(std::floor(p.y() / cube_)),
            std::int64_t(std::floor(p.z() / cube_))};
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    // 21 bits an axis: cubes of a metre or more span any map a tile can come from.
    constexpr std::uint64_t mask = (std::uint64_t(1) << 21) - 1;
    return (std::uint64_t(c[0]) & mask) | ((std::uint64_t(c[1]) & mask) << 21) |
           ((std::uint64_t(c[2]) & mask) << 42);
  }

  double cube_;
  std::unordered_map<std::uint64_t, std::vector<Vec3>> buckets_;
};

}  // namespace

UnseenPoints::UnseenPoints(const DistanceMap& field, const Aabb& own, const SkeletonParams& params)
    : field_(field), ray_(params.max_ray_length), margin_(params.search_margin) {
  const double spacing = std::max(1.0, params.reseed_spacing);
  const Vec3 extent = own.extent();
  std::size_t n[3];
  Vec3 step;
  for (int axis = 0; axis < 3; ++axis) {
    n[axis] = stepsAlong(extent[axis], spacing);
    step[axis] = extent[axis] / double(n[axis]);
  }
  std::vector<std::pair<double, Vec3>> free;
  for (std::size_t k = 0; k < n[2]; ++k) {
    for (std::size_t j = 0; j < n[1]; ++j) {
      for (std::size_t i = 0; i < n[0]; ++i) {
        const Vec3 p =
            own.min + step.cwiseProduct(Vec3(double(i) + 0.5, double(j) + 0.5, double(k) + 0.5));
        const double clearance = field.distance(p);
        if (clearance >= 2 * params.search_margin) free.emplace_back(clearance, p);
      }
    }
  }
  std::stable_sort(free.begin(), free.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  unseen_.reserve(free.size());
  for (const auto& entry : free) unseen_.push_back(entry.second);
}

std::vector<Vec3> UnseenPoints::update(const SkeletonGraph& graph) {
  if (graph.vertices.size() > vertices_checked_ && !unseen_.empty()) {
    const VertexBuckets added(graph.vertices, vertices_checked_, std::max(ray_, 1e-3));
    std::erase_if(unseen_, [&](const Vec3& p) {
      for (const Vec3& v : added.near(p, ray_)) {
        if (segmentClear(field_, p, v, margin_)) return true;
      }
      return false;
    });
  }
  vertices_checked_ = graph.vertices.size();
  return unseen_;
}

void addStats(std::vector<std::pair<std::string, double>>& into,
              const std::vector<std::pair<std::string, double>>& from) {
  for (const auto& [name, value] : from) {
    auto it = std::find_if(into.begin(), into.end(),
                           [&](const auto& entry) { return entry.first == name; });
    if (it == into.end()) {
      into.emplace_back(name, value);
    } else {
      it->second += value;
    }
  }
}

void appendPiece(SkeletonGraph& into, const SkeletonGraph& piece) {
  const auto offset = std::uint32_t(into.vertices.size());
  into.vertices.insert(into.vertices.end(), piece.vertices.begin(), piece.vertices.end());
  for (Edge e : piece.edges) {
    e.source += offset;
    e.target += offset;
    into.edges.push_back(e);
  }
  into.meta.complete = into.meta.complete && piece.meta.complete;
  addStats(into.meta.stats, piece.meta.stats);
}

}  // namespace skelgraph::detail
