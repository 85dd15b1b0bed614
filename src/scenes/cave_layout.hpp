#pragma once
// The cave's plan: chambers in 3D and the tunnels between them (a tree plus loop-closing
// extras), with wiggly axes. Kept apart from the surface sampling in cave.cpp.

#include "scenes/scene_rng.hpp"
#include "skelgraph/types.hpp"

#include <cstddef>
#include <vector>

namespace skelgraph::scenes_detail {

constexpr double kCaveMaxRadius = 2.5;  // m, tunnel radii are drawn in [1.5, this]

struct Tunnel {
  std::size_t a, b;  ///< the chambers it joins
  double radius;
  std::vector<Vec3> axis;  ///< from chamber a to chamber b, a point every axis_step metres
};

struct CaveLayout {
  std::vector<Vec3> chambers;
  std::vector<double> chamber_radius;  ///< the widest tunnel that meets the chamber
  std::vector<Tunnel> tunnels;
};

/// Chambers inside [-half, half]^2 x [-3, 3] with tunnels that keep clear of each other, at
/// least one loop among them. Throws std::runtime_error if no layout fits (size too small).
CaveLayout layOutCave(double half, double axis_step, SceneRng& rng);

double pointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace skelgraph::scenes_detail
