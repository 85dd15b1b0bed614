// savePcd / savePly: a short text header and the raw little-endian floats, written to a
// temporary file and renamed so that a reader never sees a half-written map.

#include "skelgraph/io.hpp"

#include "skelgraph/file_util.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <string>

namespace skelgraph {

namespace {

// PCD "binary" is the writer's memory order in practice (PCL assumes little-endian); PLY says
// so explicitly. Writing the bytes ourselves makes both independent of the host.
void appendLe(std::string& out, float v) {
  const auto bits = std::bit_cast<std::uint32_t>(v);
  for (int shift = 0; shift < 32; shift += 8) out.push_back(char((bits >> shift) & 0xffu));
}

// The header followed by the points' raw coordinates, in one buffer for one atomic write.
std::string withRawXyz(std::string header, const PointCloud& cloud) {
  header.reserve(header.size() + cloud.size() * 12);
  for (const Vec3f& p : cloud.points)
    for (int axis = 0; axis < 3; ++axis) appendLe(header, p[axis]);
  return header;
}

}  // namespace

void savePcd(const PointCloud& cloud, const std::string& path) {
  const std::string n = std::to_string(cloud.size());
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "VERSION 0.7\n"
      "FIELDS x y z\n"
      "SIZE 4 4 4\n"
      "TYPE F F F\n"
      "COUNT 1 1 1\n"
      "WIDTH " +
      n +
      "\n"
      "HEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS " +
      n +
      "\n"
      "DATA binary\n";
  writeFileAtomically(path, withRawXyz(header, cloud));
}

void savePly(const PointCloud& cloud, const std::string& path) {
  const std::string header =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment written by skelgraph\n"
      "element vertex " +
      std::to_string(cloud.size()) +
      "\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "end_header\n";
  writeFileAtomically(path, withRawXyz(header, cloud));
}

}  // namespace skelgraph
