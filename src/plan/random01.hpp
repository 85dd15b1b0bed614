#pragma once
// Uniform doubles from std::mt19937_64's raw output. std:: distributions are not specified
// bit for bit, so results would differ between standard libraries; this conversion is.

#include "skelgraph/types.hpp"

#include <cstdint>
#include <random>

namespace skelgraph::plan {

/// Uniform in [0, 1): the top 53 bits of one draw.
inline double uniform01(std::mt19937_64& rng) {
  return double(rng() >> 11) * 0x1.0p-53;
}

/// Uniform in the box [min, min + size).
inline Vec3 uniformInBox(std::mt19937_64& rng, const Vec3& min, const Vec3& size) {
  const double x = uniform01(rng);
  const double y = uniform01(rng);
  const double z = uniform01(rng);
  return min + Vec3(x * size.x(), y * size.y(), z * size.z());
}

}  // namespace skelgraph::plan
