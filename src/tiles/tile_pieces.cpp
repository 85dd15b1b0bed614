#include "tiles/tile_pieces.hpp"

#include "skeleton/vertex_buckets.hpp"
#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

namespace skelgraph::detail {

namespace {

// Points per axis: one in the middle of each step of the extent.
std::size_t stepsAlong(double extent, double spacing) {
  return std::size_t(std::max(1.0, std::floor(extent / spacing)));
}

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
        if (!(clearance < 2 * params.search_margin)) free.emplace_back(clearance, p);
      }
    }
  }
  std::stable_sort(free.begin(), free.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  unseen_.reserve(free.size());
  for (const auto& entry : free) unseen_.push_back(entry.second);
}

std::vector<Vec3> UnseenPoints::update(const SkeletonGraph& graph) {
  assert(graph.vertices.size() >= vertices_checked_);
  if (graph.vertices.size() > vertices_checked_ && !unseen_.empty()) {
    // Cubes a little longer than the ray: a vertex exactly a ray away, whose distance rounds
    // down to the ray, still lies in the 27 cubes around the point.
    VertexBuckets added(ray_ * (1 + 1e-9));
    for (std::size_t i = vertices_checked_; i < graph.vertices.size(); ++i) {
      added.add(graph.vertices[i].position, std::uint32_t(i));
    }
    std::vector<std::pair<double, std::uint32_t>> near;
    std::erase_if(unseen_, [&](const Vec3& p) {
      near.clear();
      added.forEachNear(p, [&](std::uint32_t id) {
        const double d = (graph.vertices[id].position - p).norm();
        if (d <= ray_) near.emplace_back(d, id);
      });
      // Nearest first: a near vertex is the likeliest to be seen, and the test stops there.
      std::sort(near.begin(), near.end());
      for (const auto& [d, id] : near) {
        if (segmentClear(field_, p, graph.vertices[id].position, margin_)) return true;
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
