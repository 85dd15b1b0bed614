#include "io/cloud2_to_points.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace skelgraph::io_detail {

namespace {

std::string typeName(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
      return "int8";
    case pcl::PCLPointField::UINT8:
      return "uint8";
    case pcl::PCLPointField::INT16:
      return "int16";
    case pcl::PCLPointField::UINT16:
      return "uint16";
    case pcl::PCLPointField::INT32:
      return "int32";
    case pcl::PCLPointField::UINT32:
      return "uint32";
    case pcl::PCLPointField::FLOAT32:
      return "float32";
    case pcl::PCLPointField::FLOAT64:
      return "float64";
    default:
      return "type " + std::to_string(int(datatype));
  }
}

std::array<CoordField, 3> findCoordinates(const pcl::PCLPointCloud2& blob) {
  static constexpr std::array<const char*, 3> names = {"x", "y", "z"};
  std::array<CoordField, 3> out;
  std::string missing;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const pcl::PCLPointField* found = nullptr;
    for (const pcl::PCLPointField& f : blob.fields)
      if (f.name == names[axis]) found = &f;
    if (!found) {
      missing += std::string(missing.empty() ? "" : ", ") + names[axis];
      continue;
    }
    if (found->datatype != pcl::PCLPointField::FLOAT32 &&
        found->datatype != pcl::PCLPointField::FLOAT64)
      throw std::runtime_error(std::string("field ") + names[axis] + " is " +
                               typeName(found->datatype) + "; x/y/z must be float32 or float64");
    out[axis].is_double = found->datatype == pcl::PCLPointField::FLOAT64;
    out[axis].offset = found->offset;
    if (out[axis].offset + (out[axis].is_double ? 8u : 4u) > blob.point_step)
      throw std::runtime_error(std::string("corrupt data: field ") + names[axis] +
                               " lies outside the point record");
  }
  if (!missing.empty()) {
    std::string have;
    for (const pcl::PCLPointField& f : blob.fields) have += (have.empty() ? "" : " ") + f.name;
    throw std::runtime_error("no x/y/z fields (missing " + missing +
                             "; the file has: " + (have.empty() ? "none" : have) + ")");
  }
  return out;
}

double readCoordinate(const std::uint8_t* record, const CoordField& f) {
  if (f.is_double) {
    double v;
    std::memcpy(&v, record + f.offset, sizeof v);
    return v;
  }
  float v;
  std::memcpy(&v, record + f.offset, sizeof v);
  return double(v);
}

}  // namespace

PointCloud cloud2ToPoints(const pcl::PCLPointCloud2& blob, std::size_t expected,
                          LoadReport& report) {
  const std::array<CoordField, 3> coords = findCoordinates(blob);
  const std::size_t width = blob.width, height = blob.height;
  const std::size_t total = width * height;
  // PCL can stop early on a damaged ascii body and still report success.
  if (total != expected)
    throw std::runtime_error("corrupt data: the header promises " + std::to_string(expected) +
                             " points but " + std::to_string(total) + " could be decoded");
  if (blob.row_step < width * blob.point_step || blob.data.size() < height * blob.row_step)
    throw std::runtime_error("corrupt data: " + std::to_string(blob.data.size()) +
                             " bytes decoded for " + std::to_string(total) + " points");

  report.points_read = total;
  report.points_skipped = 0;
  PointCloud cloud;
  cloud.points.reserve(total);
  appendRecords(blob.data.data(), height, width, blob.row_step, blob.point_step, coords, 0, cloud,
                report);
  if (cloud.empty()) throw noFinitePoints(total);
  return cloud;
}

void appendRecords(const std::uint8_t* data, std::size_t rows, std::size_t columns,
                   std::size_t row_step, std::size_t point_step,
                   const std::array<CoordField, 3>& coords, std::size_t first, PointCloud& cloud,
                   LoadReport& report) {
  for (std::size_t row = 0; row < rows; ++row) {
    for (std::size_t col = 0; col < columns; ++col) {
      const std::uint8_t* record = data + row * row_step + col * point_step;
      const Vec3 p(readCoordinate(record, coords[0]), readCoordinate(record, coords[1]),
                   readCoordinate(record, coords[2]));
      if (!p.allFinite()) {
        ++report.points_skipped;
        continue;
      }
      if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
        std::ostringstream msg;
        msg << "coordinate beyond 1e6 m at point " << first + row * columns + col << " (" << p.x()
            << ", " << p.y() << ", " << p.z() << "): corrupt data or wrong units" << kOriginHint;
        throw std::runtime_error(msg.str());
      }
      cloud.points.push_back(p.cast<float>());
    }
  }
}

std::runtime_error noFinitePoints(std::size_t total) {
  return std::runtime_error("no finite points (all " + std::to_string(total) + " are NaN or inf)");
}

}  // namespace skelgraph::io_detail
