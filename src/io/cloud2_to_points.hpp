#pragma once
// Conversion of PCL's untyped cloud (PCLPointCloud2) to our PointCloud. Done by hand rather
// than with pcl::fromPCLPointCloud2 so that any field layout works (x/y/z anywhere, float32
// or float64) and every bad value is reported rather than silently cast.

#include "skelgraph/io.hpp"

#include <pcl/PCLPointCloud2.h>

namespace skelgraph::io_detail {

/// Coordinates beyond this (m) are refused: they are corrupt data or unconverted units.
constexpr double kMaxCoordinate = 1e6;

/// Reads x/y/z of every point, dropping NaN/inf points (counted in report). `expected` is
/// the point count the file's header promised. Throws std::runtime_error (message without
/// the path) for missing or non-float x/y/z fields, a decoded count other than `expected`,
/// no finite points, a coordinate beyond kMaxCoordinate, or a data block shorter than the
/// cloud's dimensions.
PointCloud cloud2ToPoints(const pcl::PCLPointCloud2& blob, std::size_t expected,
                          LoadReport& report);

}  // namespace skelgraph::io_detail
