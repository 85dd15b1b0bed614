#pragma once
// Map loaders and writers. Point-cloud formats are read with PCL's io module, which stays
// inside src/io (the core never sees PCL).

#include "skelgraph/types.hpp"

#include <cstddef>
#include <string>

namespace skelgraph {

/// What a loader found, for `skelgraph info` and the CLI's messages.
struct LoadReport {
  std::string format;             ///< "pcd-binary", "pcd-ascii", "pcd-binary_compressed", "ply", ...
  std::size_t points_read = 0;    ///< points in the file
  std::size_t points_skipped = 0; ///< NaN/inf points dropped
};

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
