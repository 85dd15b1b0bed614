#include "cloud_points.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

namespace skelgraph::ros_node {

namespace {

// The library's loaders refuse coordinates beyond this (m) too (src/io/cloud2_to_points.hpp).
constexpr double kMaxCoordinate = 1e6;
constexpr const char* kOriginHint = "; a georeferenced map (UTM) needs its origin subtracted first";

struct CoordinateField {
  std::size_t offset = 0;
  bool is_double = false;
};

CoordinateField findField(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const sensor_msgs::PointField& field : msg.fields) {
    if (field.name != name) continue;
    if (field.datatype != sensor_msgs::PointField::FLOAT32 &&
        field.datatype != sensor_msgs::PointField::FLOAT64) {
      throw std::invalid_argument("field " + name + " is not float32 or float64");
    }
    CoordinateField result{field.offset, field.datatype == sensor_msgs::PointField::FLOAT64};
    if (result.offset + (result.is_double ? 8 : 4) > msg.point_step) {
      throw std::invalid_argument("field " + name + " lies beyond the point step");
    }
    return result;
  }
  throw std::invalid_argument("the cloud has no " + name + " field");
}

double readCoordinate(const std::uint8_t* point, const CoordinateField& field) {
  if (field.is_double) {
    double v = 0;
    std::memcpy(&v, point + field.offset, sizeof v);
    return v;
  }
  float v = 0;
  std::memcpy(&v, point + field.offset, sizeof v);
  return v;
}

bool hostIsBigEndian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

}  // namespace

CloudPoints cloudPoints(const sensor_msgs::PointCloud2& msg) {
  if (bool(msg.is_bigendian) != hostIsBigEndian()) {
    throw std::invalid_argument("the cloud's byte order is not this machine's");
  }
  const std::array<CoordinateField, 3> fields = {findField(msg, "x"), findField(msg, "y"),
                                                 findField(msg, "z")};
  const std::size_t width = msg.width;
  const std::size_t height = msg.height;
  const std::size_t point_step = msg.point_step;
  const std::size_t row_step = msg.row_step;
  if (width * point_step > row_step) {
    throw std::invalid_argument("row_step is shorter than width x point_step");
  }
  if (height > 0 && msg.data.size() < (height - 1) * row_step + width * point_step) {
    throw std::invalid_argument("the data holds fewer bytes than width x height points need");
  }

  CloudPoints result;
  result.cloud.points.reserve(width * height);
  for (std::size_t row = 0; row < height; ++row) {
    const std::uint8_t* point = msg.data.data() + row * row_step;
    for (std::size_t column = 0; column < width; ++column, point += point_step) {
      const double x = readCoordinate(point, fields[0]);
      const double y = readCoordinate(point, fields[1]);
      const double z = readCoordinate(point, fields[2]);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        ++result.skipped;
        continue;
      }
      // As the library's loaders: beyond this a float64 value would not even fit a float.
      if (std::max({std::fabs(x), std::fabs(y), std::fabs(z)}) > kMaxCoordinate) {
        std::ostringstream message;
        message << "coordinate beyond 1e6 m at point " << row * width + column << " (" << x << ", "
                << y << ", " << z << "): corrupt data or wrong units" << kOriginHint;
        throw std::invalid_argument(message.str());
      }
      result.cloud.points.emplace_back(float(x), float(y), float(z));
    }
  }
  return result;
}

}  // namespace skelgraph::ros_node
