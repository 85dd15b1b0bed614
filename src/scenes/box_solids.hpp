#pragma once
// Buildings made of axis-aligned solid boxes (walls, slabs, lintels). Each box's faces are
// sampled and points that are not on the outside of the union are dropped, so touching and
// overlapping walls give one clean surface: no points hidden inside a wall or under it.

#include "skelgraph/types.hpp"

#include <cstdint>
#include <vector>

namespace skelgraph::scenes_detail {

enum BoxFace : std::uint8_t {
  kFaceXMin = 1,
  kFaceXMax = 2,
  kFaceYMin = 4,
  kFaceYMax = 8,
  kFaceZMin = 16,
  kFaceZMax = 32,
  kSideFaces = kFaceXMin | kFaceXMax | kFaceYMin | kFaceYMax,
  kAllFaces = kSideFaces | kFaceZMin | kFaceZMax,
};

struct SolidBox {
  Vec3 min;
  Vec3 max;
  std::uint8_t faces = kAllFaces;  ///< faces to sample; a box blocks others whatever this says
};

/// Samples the outer surface of the union of the boxes (only the faces each box asks for).
void sampleBoxUnion(const std::vector<SolidBox>& boxes, double spacing, PointCloud& out);

/// A wall of the given thickness along the axis-aligned horizontal segment a-b, from z0 to z1.
/// With extend_ends it reaches half the thickness past both ends, so that walls meeting at a
/// corner close it; without, it ends exactly at a and b (the jambs of a door).
SolidBox wallBox(const Vec3& a, const Vec3& b, double thickness, double z0, double z1,
                 bool extend_ends = true);

}  // namespace skelgraph::scenes_detail
