#pragma once
// Basic geometric value types shared by every part of the library.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <vector>

namespace skelgraph {

using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;

/// Axis-aligned box [min, max] in metres.
struct Aabb {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();

  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  bool isValid() const { return (min.array() < max.array()).all(); }
  Vec3 extent() const { return max - min; }
  Vec3 center() const { return 0.5 * (min + max); }
  /// Euclidean distance from p to the box (0 inside it).
  double distanceTo(const Vec3& p) const {
    return (min - p).cwiseMax(p - max).cwiseMax(0.0).norm();
  }
};

/// A map given as obstacle points (metres). The points are stored as floats: maps come from
/// sensors with centimetre noise, and floats halve the memory of million-point clouds.
struct PointCloud {
  std::vector<Vec3f> points;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

/// Tight bounding box of a cloud. Precondition: the cloud is not empty.
Aabb boundingBox(const PointCloud& cloud);

}  // namespace skelgraph
