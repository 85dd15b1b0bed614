#pragma once
// Conversion of PCL's untyped cloud (PCLPointCloud2) to our PointCloud. Done by hand rather
// than with pcl::fromPCLPointCloud2 so that any field layout works (x/y/z anywhere, float32
// or float64) and every bad value is reported rather than silently cast.

#include "skelgraph/io.hpp"

#include <pcl/PCLPointCloud2.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace skelgraph::io_detail {

/// Coordinates beyond this (m) are refused: they are corrupt data or unconverted units.
constexpr double kMaxCoordinate = 1e6;
/// Said with a refused coordinate: the usual reason, a georeferenced map.
constexpr const char* kOriginHint = "; a georeferenced map (UTM) needs its origin subtracted first";

/// Where a coordinate lies in a point's record.
struct CoordField {
  std::size_t offset = 0;
  bool is_double = false;
};

/// Reads x/y/z of every point, dropping NaN/inf points (counted in report). `expected` is
/// the point count the file's header promised. Throws std::runtime_error (message without
/// the path) for missing or non-float x/y/z fields, a decoded count other than `expected`,
/// no finite points, a coordinate beyond kMaxCoordinate, or a data block shorter than the
/// cloud's dimensions.
PointCloud cloud2ToPoints(const pcl::PCLPointCloud2& blob, std::size_t expected,
                          LoadReport& report);

/// Appends to `cloud` the points of `rows` x `columns` records (a row's records `point_step`
/// bytes apart, rows `row_step` apart) with cloud2ToPoints' checks of the values: NaN/inf
/// points dropped (counted in report.points_skipped), a coordinate beyond kMaxCoordinate
/// refused (the message numbers the point from `first`). The caller has checked that the
/// records lie within `data`.
void appendRecords(const std::uint8_t* data, std::size_t rows, std::size_t columns,
                   std::size_t row_step, std::size_t point_step,
                   const std::array<CoordField, 3>& coords, std::size_t first, PointCloud& cloud,
                   LoadReport& report);

/// The error for a cloud of `total` points none of which is finite.
std::runtime_error noFinitePoints(std::size_t total);

}  // namespace skelgraph::io_detail
