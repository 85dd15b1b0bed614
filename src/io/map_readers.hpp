#pragma once
// Readers that loadMap dispatches to besides PCD/PLY clouds and meshes. Messages are
// without the path (loadMap adds it).

#include "skelgraph/io.hpp"

#include <string>

namespace skelgraph::io_detail {

/// Plain text, one point a line: x y z separated by spaces, tabs or commas (further columns
/// ignored); '#' starts a comment; blank lines skipped; NaN/inf points skipped and counted.
/// Throws "line N: ..." for a line that does not start with three numbers.
PointCloud readXyz(const std::string& path, LoadReport& report);

/// OctoMap .bt (binary) or .ot (full) file: see loadMap and read_octomap.cpp.
PointCloud readOctomap(const std::string& path, const LoadOptions& options, LoadReport& report);
/// The same file as loadOctomapObservation reads it.
OctomapObservation readOctomapObservation(const std::string& path, const LoadOptions& options,
                                          LoadReport& report);

}  // namespace skelgraph::io_detail
