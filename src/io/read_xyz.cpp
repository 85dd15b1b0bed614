#include "io/cloud2_to_points.hpp"
#include "io/map_readers.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace skelgraph::io_detail {

namespace {

bool isSeparator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == '\r';
}

}  // namespace

PointCloud readXyz(const std::string& path, LoadReport& report) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open for reading");
  report.format = "xyz";
  PointCloud cloud;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    line = line.substr(0, line.find('#'));
    const char* s = line.c_str();
    double xyz[3];
    std::size_t got = 0;
    for (; got < 3; ++got) {
      while (*s && isSeparator(*s)) ++s;
      if (!*s) break;
      char* end = nullptr;
      errno = 0;
      xyz[got] = std::strtod(s, &end);
      if (end == s || (*end && !isSeparator(*end)) || errno == ERANGE) {
        const char* word_end = s;
        while (*word_end && !isSeparator(*word_end)) ++word_end;
        throw std::runtime_error("line " + std::to_string(line_no) + ": '" +
                                 std::string(s, word_end) + "' is not a number (expected x y z)");
      }
      s = end;
    }
    if (got == 0) continue;  // blank or comment
    if (got < 3)
      throw std::runtime_error("line " + std::to_string(line_no) + ": expected x y z, got " +
                               std::to_string(got) + " number" + (got == 1 ? "" : "s"));
    ++report.points_read;
    if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
      ++report.points_skipped;
      continue;
    }
    for (double v : xyz)
      if (std::abs(v) > kMaxCoordinate)
        throw std::runtime_error("line " + std::to_string(line_no) +
                                 ": coordinate beyond 1e6 m (corrupt data or unconverted units)" +
                                 std::string(io_detail::kOriginHint));
    cloud.points.emplace_back(float(xyz[0]), float(xyz[1]), float(xyz[2]));
  }
  if (report.points_read == 0) throw std::runtime_error("no points (no line holds x y z)");
  if (cloud.empty()) throw std::runtime_error("no finite points (all are NaN or inf)");
  return cloud;
}

}  // namespace skelgraph::io_detail
