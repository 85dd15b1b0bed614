#include "skeleton/sphere_hull.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace skelgraph::detail {

namespace {

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};

// Qhull reports to a FILE*; the library never prints, so its messages go to /dev/null and we
// turn the exit code into an exception.
FILE* silentStream() {
  static std::unique_ptr<FILE, FileCloser> sink(std::fopen("/dev/null", "w"));
  return sink.get();
}

}  // namespace

void canonicalOrder(HullTriangles& triangles) {
  std::uint32_t largest = 0;
  for (auto& t : triangles) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    largest = std::max({largest, t[1], t[2]});
  }
  if (largest >= (1u << 21)) {
    std::sort(triangles.begin(), triangles.end());
    return;
  }
  // One 64-bit key per triangle (21 bits an index) sorts as the triples do, and faster.
  thread_local std::vector<std::uint64_t> keys;
  keys.clear();
  for (const auto& t : triangles)
    keys.push_back(std::uint64_t(t[0]) << 42 | std::uint64_t(t[1]) << 21 | t[2]);
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    triangles[i] = {std::uint32_t(keys[i] >> 42), std::uint32_t(keys[i] >> 21 & 0x1fffff),
                    std::uint32_t(keys[i] & 0x1fffff)};
  }
}

HullTriangles sphereHull(const std::vector<Vec3>& points) {
  if (points.size() < 4) throw std::runtime_error("convex hull needs at least 4 points");
  std::optional<HullTriangles> fast = incrementalSphereHull(points);
  HullTriangles triangles = fast ? std::move(*fast) : qhullHull(points);
  canonicalOrder(triangles);
  return triangles;
}

HullTriangles qhullHull(const std::vector<Vec3>& points) {
  if (points.size() < 4) throw std::runtime_error("convex hull needs at least 4 points");
  std::vector<coordT> coords(points.size() * 3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) coords[3 * i + std::size_t(k)] = points[i][k];
  }
  qhT qh_storage;
  qhT* qh = &qh_storage;
  FILE* sink = silentStream();
  qh_zero(qh, sink);
  // "Qt": triangulated output; the points are on a sphere so every one is a hull vertex.
  char options[] = "qhull Qt";
  const int exit_code =
      qh_new_qhull(qh, 3, int(points.size()), coords.data(), False, options, sink, sink);
  HullTriangles triangles;
  if (exit_code == 0) {
    facetT* facet;
    FORALLfacets {
      std::array<std::uint32_t, 3> tri{};
      int n = 0;
      vertexT* vertex;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        if (n < 3) tri[std::size_t(n)] = std::uint32_t(qh_pointid(qh, vertex->point));
        ++n;
      }
      if (n != 3) continue;
      const Vec3& a = points[tri[0]];
      const Vec3 normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      if ((points[tri[1]] - a).cross(points[tri[2]] - a).dot(normal) < 0) std::swap(tri[1], tri[2]);
      triangles.push_back(tri);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (exit_code != 0 || triangles.size() < 4) {
    throw std::runtime_error("convex hull failed (qhull exit code " + std::to_string(exit_code) +
                             ")");
  }
  return triangles;
}

}  // namespace skelgraph::detail
