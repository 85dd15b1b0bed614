#pragma once
// Triangle meshes as the mesh readers return them, and their conversion to obstacle points:
// the distance backends work on points, so a surface is sampled densely enough that no part
// of it is farther than the map resolution from a sample.

#include "skelgraph/io.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace skelgraph::io_detail {

struct TriangleMesh {
  std::vector<Vec3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Lattice steps used on one triangle: ceil(longest edge / spacing), at least 1.
std::size_t triangleSteps(const Vec3& a, const Vec3& b, const Vec3& c, double spacing);

/// Points a + (i/n)(b - a) + (j/n)(c - a), i + j <= n, n = triangleSteps(): the corners of a
/// subdivision into n^2 triangles similar to the original, whose edges are all at most
/// `spacing`; so every point of the triangle is within `spacing` of a sample (within the
/// longest edge of its sub-triangle's corners). Deterministic; vertices and edges included.
void sampleTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double spacing,
                    std::vector<Vec3f>& out);

/// Samples every triangle (sampleTriangle). The sample count is computed first and checked
/// against memory_limit_bytes (12 bytes a point): MemoryLimitError if over. Shared edges
/// are sampled once per triangle; the CLI's voxel downsampling merges such duplicates.
/// Fills report.triangles and report.surface_area. Throws std::runtime_error for a face
/// index beyond the vertex list or a mesh without triangles.
PointCloud sampleMeshSurface(const TriangleMesh& mesh, double spacing,
                             std::size_t memory_limit_bytes, LoadReport& report);

/// Readers; messages without the path (loadMap adds it).
TriangleMesh readStl(const std::string& path, std::string& format);
TriangleMesh readObj(const std::string& path);
/// A PLY whose header has faces (PCL decodes it).
TriangleMesh readPlyMesh(const std::string& path);

}  // namespace skelgraph::io_detail
