#pragma once
// Map loaders and writers. Point-cloud formats are read with PCL's io module and OctoMap
// files with liboctomap; both stay inside src/io (the core never sees them).

#include "skelgraph/memory_limit.hpp"
#include "skelgraph/types.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace skelgraph {

/// What unknown (never observed) space of an OctoMap counts as.
enum class UnknownSpace {
  Occupied,  ///< conservative: a robot may not fly where nobody looked
  Free,
};

/// Parses "occupied" or "free"; throws std::invalid_argument otherwise.
UnknownSpace parseUnknownSpace(const std::string& text);

struct LoadOptions {
  /// Spacing (m) of the points sampled on mesh surfaces (OBJ, STL, PLY with faces).
  double resolution = 0.1;
  UnknownSpace unknown = UnknownSpace::Occupied;
  /// m^3. With unknown space occupied, a pocket of unknown voxels that known voxels enclose
  /// and that holds at most this volume is a gap between the sensor's rays (the rays passed
  /// all around it), not unobserved space: it counts as free. Scattered through a scanned
  /// corridor, such gaps would make it impassable. 0: every unknown voxel is occupied.
  double unknown_gap_volume = 0.125;
  /// Cap on the points a mesh or an OctoMap may expand to (12 bytes each).
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;
};

/// What a loader found, for `skelgraph info` and the CLI's messages.
struct LoadReport {
  /// "pcd-ascii", "pcd-binary", "pcd-binary_compressed", "ply", "ply-mesh", "obj",
  /// "stl-ascii", "stl-binary", "xyz", "octomap-bt", "octomap-ot".
  std::string format;
  std::size_t points_read = 0;     ///< points (or mesh vertices) in the file
  std::size_t points_skipped = 0;  ///< NaN/inf points dropped
  std::size_t triangles = 0;       ///< mesh faces after triangulation (0 for clouds)
  double surface_area = 0;         ///< total triangle area (m^2), meshes only
  /// OctoMap only: leaf size (m), occupied leaves, free leaves, and the unknown voxels next
  /// to free space that became obstacles (UnknownSpace::Occupied).
  double octree_resolution = 0;
  std::size_t occupied_leaves = 0;
  std::size_t free_leaves = 0;
  std::size_t unknown_border_voxels = 0;
  /// Unknown voxels next to free space left free as gaps (LoadOptions::unknown_gap_volume).
  std::size_t unknown_gap_voxels = 0;
};

/// Loads any supported map as obstacle points, choosing the reader by extension and checking
/// that the content matches it:
/// - .pcd (ascii, binary, binary_compressed; any field layout with x y z);
/// - .ply: a point cloud, or a triangle mesh (faces present) sampled on its surface;
/// - .obj, .stl (ascii or binary): triangle meshes sampled on the surface, one point per
///   options.resolution along each edge direction (deterministic lattice);
/// - .xyz, .txt: one point per line, "x y z" (more columns ignored; '#' starts a comment);
/// - .bt, .ot: OctoMap; occupied leaves are obstacles, unknown space per options.unknown.
/// NaN/inf points are skipped and counted. Throws std::runtime_error "<path>: <problem>", or
/// MemoryLimitError when a mesh or octree would expand beyond the memory limit.
PointCloud loadMap(const std::string& path, const LoadOptions& options = {},
                   LoadReport* report = nullptr);

/// What an OctoMap observed: its occupied leaves as obstacle points (as loadMap reads them
/// with unknown space free) and its free leaves as boxes, for OnlineSkeleton::addObserved.
struct OctomapObservation {
  PointCloud occupied;
  std::vector<Aabb> free;
  double resolution = 0;  ///< m, the tree's leaf size
};

/// Reads a .bt or .ot OctoMap as what it observed (LoadOptions::unknown is not used: unknown
/// space is what neither list covers). Throws as loadMap does.
OctomapObservation loadOctomapObservation(const std::string& path, const LoadOptions& options = {},
                                          LoadReport* report = nullptr);

/// Loads a point cloud from PCD (ascii, binary, binary_compressed) or PLY, by extension.
/// NaN/inf points are skipped and counted. A PLY mesh gives its vertices (faces are ignored).
/// Throws std::runtime_error with a message naming the file and the problem (missing,
/// unreadable, empty, no x/y/z fields, no finite points, coordinates beyond 1e6 m).
PointCloud loadPointCloud(const std::string& path, LoadReport* report = nullptr);

/// Writes a binary PCD with fields x y z (float32), atomically.
void savePcd(const PointCloud& cloud, const std::string& path);

/// Writes a binary little-endian PLY with one vertex element (x y z, float32), atomically
/// (a temporary file next to `path`, then a rename). Throws std::runtime_error on failure.
void savePly(const PointCloud& cloud, const std::string& path);

}  // namespace skelgraph
