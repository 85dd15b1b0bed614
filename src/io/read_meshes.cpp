// STL and OBJ readers (small, fully specified formats: read by hand), and PLY meshes through
// PCL. Every reader returns vertices and triangles; polygons are split into fans.

#include "io/cloud2_to_points.hpp"
#include "io/ply_header.hpp"
#include "io/triangle_mesh.hpp"

#include <pcl/PolygonMesh.h>
#include <pcl/io/ply_io.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace skelgraph::io_detail {

namespace {

Vec3f checkedVertex(double x, double y, double z, const std::string& where) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    throw std::runtime_error(where + ": vertex coordinates are not finite");
  if (std::abs(x) > kMaxCoordinate || std::abs(y) > kMaxCoordinate || std::abs(z) > kMaxCoordinate)
    throw std::runtime_error(where + ": vertex coordinate beyond 1e6 m" + io_detail::kOriginHint);
  return {float(x), float(y), float(z)};
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Binary STL: 80-byte header, uint32 count, then 50 bytes a triangle (normal, 3 vertices,
// attribute word), little endian. Ascii files also start with "solid", so the byte count
// decides: only a binary file has exactly 84 + 50 n bytes.
bool isBinaryStl(const std::string& data) {
  if (data.size() < 84) return false;
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  return data.size() == 84 + 50 * std::size_t(n);
}

TriangleMesh readBinaryStl(const std::string& data) {
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  TriangleMesh mesh;
  mesh.vertices.reserve(3 * std::size_t(n));
  mesh.triangles.reserve(n);
  for (std::size_t t = 0; t < n; ++t) {
    const char* facet = data.data() + 84 + 50 * t;
    for (std::size_t k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, facet + 12 + 12 * k, sizeof xyz);
      mesh.vertices.push_back(
          checkedVertex(xyz[0], xyz[1], xyz[2], "triangle " + std::to_string(t)));
    }
    const auto first = std::uint32_t(3 * t);
    mesh.triangles.push_back({first, first + 1, first + 2});
  }
  return mesh;
}

TriangleMesh readAsciiStl(const std::string& data) {
  std::istringstream in(data);
  std::string line;
  TriangleMesh mesh;
  std::size_t line_no = 0, in_facet = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    if (word == "vertex") {
      double x, y, z;
      if (!(words >> x >> y >> z))
        throw std::runtime_error("line " + std::to_string(line_no) + ": vertex needs 3 numbers");
      mesh.vertices.push_back(checkedVertex(x, y, z, "line " + std::to_string(line_no)));
      ++in_facet;
    } else if (word == "endfacet") {
      if (in_facet != 3)
        throw std::runtime_error("line " + std::to_string(line_no) + ": facet has " +
                                 std::to_string(in_facet) + " vertices, expected 3");
      const auto first = std::uint32_t(mesh.vertices.size() - 3);
      mesh.triangles.push_back({first, first + 1, first + 2});
      in_facet = 0;
    }
  }
  return mesh;
}

// OBJ face corner "v", "v/vt", "v//vn" or "v/vt/vn"; negative indices count from the end.
std::uint32_t objIndex(const std::string& corner, std::size_t vertices, std::size_t line_no) {
  const std::string head = corner.substr(0, corner.find('/'));
  long long index = 0;
  try {
    std::size_t used = 0;
    index = std::stoll(head, &used);
    if (used != head.size()) throw std::invalid_argument(head);
  } catch (const std::exception&) {
    throw std::runtime_error("line " + std::to_string(line_no) + ": bad face index '" + corner +
                             "'");
  }
  const long long resolved = index < 0 ? (long long)vertices + index : index - 1;
  if (index == 0 || resolved < 0 || resolved >= (long long)vertices)
    throw std::runtime_error("line " + std::to_string(line_no) + ": face index " + head +
                             " is outside the " + std::to_string(vertices) +
                             " vertices defined so far");
  return std::uint32_t(resolved);
}

}  // namespace

TriangleMesh readStl(const std::string& path, std::string& format) {
  const std::string data = readAll(path);
  TriangleMesh mesh;
  if (isBinaryStl(data)) {
    format = "stl-binary";
    mesh = readBinaryStl(data);
  } else if (data.compare(0, 5, "solid") == 0) {
    format = "stl-ascii";
    mesh = readAsciiStl(data);
  } else {
    throw std::runtime_error(
        "not an STL file (neither ascii 'solid ...' nor a binary file of 84 + 50 n bytes)");
  }
  if (mesh.triangles.empty()) throw std::runtime_error("the STL file has no triangles");
  return mesh;
}

TriangleMesh readObj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open for reading");
  TriangleMesh mesh;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    if (key == "v") {
      double x, y, z;
      if (!(words >> x >> y >> z))
        throw std::runtime_error("line " + std::to_string(line_no) + ": 'v' needs 3 numbers");
      mesh.vertices.push_back(checkedVertex(x, y, z, "line " + std::to_string(line_no)));
    } else if (key == "f") {
      std::vector<std::uint32_t> corners;
      for (std::string corner; words >> corner;)
        corners.push_back(objIndex(corner, mesh.vertices.size(), line_no));
      if (corners.size() < 3)
        throw std::runtime_error("line " + std::to_string(line_no) + ": a face needs 3 corners");
      for (std::size_t k = 1; k + 1 < corners.size(); ++k)
        mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
    }
  }
  if (mesh.triangles.empty())
    throw std::runtime_error("no faces ('f' lines): an OBJ map must be a triangle mesh");
  return mesh;
}

TriangleMesh readPlyMesh(const std::string& path) {
  pcl::PolygonMesh poly;
  if (pcl::PLYReader().read(path, poly) < 0)
    throw std::runtime_error("corrupt data (PCL could not decode the mesh)");
  LoadReport ignored;
  const std::size_t expected = std::size_t(poly.cloud.width) * poly.cloud.height;
  TriangleMesh mesh;
  mesh.vertices = cloud2ToPoints(poly.cloud, expected, ignored).points;
  if (ignored.points_skipped > 0)
    throw std::runtime_error(std::to_string(ignored.points_skipped) +
                             " mesh vertices are not finite");
  for (const pcl::Vertices& face : poly.polygons) {
    if (face.vertices.size() < 3) continue;
    std::vector<std::uint32_t> corners;
    for (const auto index : face.vertices) {
      if (index < 0) throw std::runtime_error("negative vertex index in a face");
      corners.push_back(std::uint32_t(index));
    }
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
      mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
  }
  if (mesh.triangles.empty()) throw std::runtime_error("the PLY mesh has no triangles");
  return mesh;
}

}  // namespace skelgraph::io_detail
