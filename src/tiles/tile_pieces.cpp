#include "tiles/tile_pieces.hpp"

#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

namespace skelgraph::detail {

namespace {

bool seesAVertex(const DistanceMap& field, const Vec3& p, const SkeletonGraph& graph,
                 const SkeletonParams& params) {
  for (const Vertex& v : graph.vertices) {
    if ((v.position - p).norm() <= params.max_ray_length &&
        segmentClear(field, p, v.position, params.search_margin)) {
      return true;
    }
  }
  return false;
}

// Points per axis: one in the middle of each step of the extent.
std::size_t stepsAlong(double extent, double spacing) {
  return std::size_t(std::max(1.0, std::floor(extent / spacing)));
}

}  // namespace

std::vector<Vec3> unseenPoints(const DistanceMap& field, const Aabb& own,
                               const SkeletonGraph& graph, const SkeletonParams& params) {
  const double spacing = std::max(1.0, params.reseed_spacing);
  const Vec3 extent = own.extent();
  std::size_t n[3];
  Vec3 step;
  for (int axis = 0; axis < 3; ++axis) {
    n[axis] = stepsAlong(extent[axis], spacing);
    step[axis] = extent[axis] / double(n[axis]);
  }
  std::vector<std::pair<double, Vec3>> unseen;
  for (std::size_t k = 0; k < n[2]; ++k) {
    for (std::size_t j = 0; j < n[1]; ++j) {
      for (std::size_t i = 0; i < n[0]; ++i) {
        const Vec3 p =
            own.min + step.cwiseProduct(Vec3(double(i) + 0.5, double(j) + 0.5, double(k) + 0.5));
        const double clearance = field.distance(p);
        if (clearance < 2 * params.search_margin) continue;
        if (!seesAVertex(field, p, graph, params)) unseen.emplace_back(clearance, p);
      }
    }
  }
  std::stable_sort(unseen.begin(), unseen.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Vec3> out;
  out.reserve(unseen.size());
  for (const auto& entry : unseen) out.push_back(entry.second);
  return out;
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
