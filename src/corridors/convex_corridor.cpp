// Convex corridors by greedy separating half-spaces (the construction safe-flight-corridor
// planners use on point clouds): the nearest obstacle point left inside the polytope gets
// a plane through it, normal along centre -> point, which cuts away it and everything
// behind it; repeat until no point is left inside. Each plane lies at least the nearest
// obstacle distance from the centre, so the node's clearance ball stays inside.

#include "skelgraph/convex_corridor.hpp"

#include "skelgraph/file_util.hpp"
#include "skelgraph/meta_params.hpp"

#include "core/number_text.hpp"
#include "map/cloud_kdtree.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace skelgraph {
namespace {

using detail::CloudAdaptor;
using Tree = detail::CloudKdTree;

constexpr std::size_t kLeafSize = 16;
const double kSqrt3 = std::sqrt(3.0);

struct Candidate {
  double distance;
  std::uint32_t index;
  Vec3 point;
};

}  // namespace

struct CorridorBuilder::Index {
  const PointCloud* cloud;
  CloudAdaptor adaptor;
  Tree tree;
  explicit Index(const PointCloud& c)
      : cloud(&c),
        adaptor{&c},
        tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {
    if (!c.empty()) tree.buildIndex();
  }
};

CorridorBuilder::CorridorBuilder(const PointCloud& cloud, std::size_t memory_limit_bytes) {
  // nanoflann keeps one index per point and about two tree nodes per leaf.
  const std::size_t bytes = cloud.size() * (sizeof(std::uint32_t) + 2 * 64 / kLeafSize + 8);
  checkMemoryLimit("the corridor k-d tree over " + std::to_string(cloud.size()) + " points", bytes,
                   memory_limit_bytes);
  index_ = std::make_unique<Index>(cloud);
}

CorridorBuilder::~CorridorBuilder() = default;
CorridorBuilder::CorridorBuilder(CorridorBuilder&&) noexcept = default;
CorridorBuilder& CorridorBuilder::operator=(CorridorBuilder&&) noexcept = default;

ConvexCorridor CorridorBuilder::build(const Vec3& center, double radius_m,
                                      const std::optional<Aabb>& bounds,
                                      double min_half_width) const {
  if (!(radius_m > 0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("corridor radius must be a positive number of metres, got " +
                                std::to_string(radius_m));
  }
  if (!center.allFinite()) throw std::invalid_argument("corridor centre is not finite");
  // The cap cube lies inside the ball of radius half_width * sqrt(3): only the points in
  // that ball can be inside the polytope, so they are all the search needs.
  const double half_width = std::max(radius_m / kSqrt3, min_half_width);
  Vec3 upper = center.array() + half_width;
  Vec3 lower = center.array() - half_width;
  if (bounds) {
    upper = upper.cwiseMin(bounds->max);
    lower = lower.cwiseMax(bounds->min);
  }

  std::vector<Candidate> candidates;
  if (!index_->cloud->empty()) {
    const double search = half_width * kSqrt3;
    // The tree works in float: widen the radius by more than float rounding, so no point
    // of the ball is missed (extra points only cost a test).
    const auto search_sq = static_cast<float>(std::pow(search * (1 + 1e-5) + 1e-5, 2));
    const float query[3] = {float(center.x()), float(center.y()), float(center.z())};
    std::vector<std::pair<std::uint32_t, float>> matches;
    index_->tree.radiusSearch(query, search_sq, matches, nanoflann::SearchParams(32, 0, false));
    candidates.reserve(matches.size());
    for (const auto& [i, unused] : matches) {
      const Vec3 p = index_->cloud->points[i].cast<double>();
      // Points outside the box are cut away by it already.
      if ((p.array() >= upper.array()).any() || (p.array() <= lower.array()).any()) continue;
      candidates.push_back({(p - center).norm(), i, p});
    }
    // Nearest first; ties by index, so the result does not depend on the tree's order.
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
      return a.distance != b.distance ? a.distance < b.distance : a.index < b.index;
    });
  }

  std::vector<Vec3> normals;
  std::vector<double> offsets;
  for (const Candidate& c : candidates) {
    bool excluded = false;
    for (std::size_t k = 0; k < normals.size() && !excluded; ++k) {
      excluded = normals[k].dot(c.point) >= offsets[k];
    }
    if (excluded) continue;
    if (c.distance <= 0) {
      throw std::invalid_argument("corridor centre (" + numberText(center.x()) + ", " +
                                  numberText(center.y()) + ", " + numberText(center.z()) +
                                  ") is an obstacle point");
    }
    const Vec3 normal = (c.point - center) / c.distance;
    normals.push_back(normal);
    offsets.push_back(normal.dot(c.point));
  }

  ConvexCorridor out;
  out.center = center;
  out.obstacle_planes = normals.size();
  const auto rows = static_cast<Eigen::Index>(normals.size() + 6);
  out.A.resize(rows, 3);
  out.b.resize(rows);
  for (std::size_t k = 0; k < normals.size(); ++k) {
    out.A.row(static_cast<Eigen::Index>(k)) = normals[k].transpose();
    out.b[static_cast<Eigen::Index>(k)] = offsets[k];
  }
  for (int axis = 0; axis < 3; ++axis) {
    const auto row = static_cast<Eigen::Index>(normals.size()) + 2 * axis;
    out.A.row(row) = Vec3::Unit(axis).transpose();
    out.b[row] = upper[axis];
    out.A.row(row + 1) = -Vec3::Unit(axis).transpose();
    out.b[row + 1] = -lower[axis];
  }
  return out;
}

double defaultCorridorRadius(const SkeletonGraph& graph) {
  // The recorded max_ray_length (validated, so positive), else the default the build used.
  return paramsFromMeta(graph.meta.params).params.max_ray_length;
}

std::vector<ConvexCorridor> convexCorridors(const PointCloud& cloud, const SkeletonGraph& graph,
                                            const CorridorOptions& options) {
  const double radius = options.radius_m > 0 ? options.radius_m : defaultCorridorRadius(graph);
  std::optional<Aabb> bounds = options.bounds;
  if (!bounds && graph.meta.bounds.isValid()) bounds = graph.meta.bounds;
  const CorridorBuilder builder(cloud, options.memory_limit_bytes);
  std::vector<ConvexCorridor> corridors;
  for (std::uint32_t id = 0; id < graph.vertices.size(); ++id) {
    const Vertex& v = graph.vertices[id];
    if (v.kind != VertexKind::Node) continue;
    ConvexCorridor c = builder.build(v.position, radius, bounds, v.clearance);
    c.vertex_id = id;
    corridors.push_back(std::move(c));
  }
  return corridors;
}

std::string corridorsToJson(const std::vector<ConvexCorridor>& corridors) {
  std::string out = "{\"corridors\": [";
  for (std::size_t i = 0; i < corridors.size(); ++i) {
    const ConvexCorridor& c = corridors[i];
    out += i == 0 ? "\n " : ",\n ";
    out += "{\"id\": " + std::to_string(c.vertex_id) + ", \"center\": [";
    for (int axis = 0; axis < 3; ++axis) {
      if (axis > 0) out += ", ";
      appendNumber(out, c.center[axis]);
    }
    out += "], \"A\": [";
    for (Eigen::Index r = 0; r < c.A.rows(); ++r) {
      out += r == 0 ? "[" : ", [";
      for (int axis = 0; axis < 3; ++axis) {
        if (axis > 0) out += ", ";
        appendNumber(out, c.A(r, axis));
      }
      out += "]";
    }
    out += "], \"b\": [";
    for (Eigen::Index r = 0; r < c.b.size(); ++r) {
      if (r > 0) out += ", ";
      appendNumber(out, c.b[r]);
    }
    out += "]}";
  }
  out += corridors.empty() ? "]}\n" : "\n]}\n";
  return out;
}

void saveCorridors(const std::vector<ConvexCorridor>& corridors, const std::string& path) {
  std::string text;
  try {
    text = corridorsToJson(corridors);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  writeFileAtomically(path, text);
}

}  // namespace skelgraph
