#pragma once
// A small software rasterizer for `skelgraph render`: an orthographic picture of a map, its
// skeleton graph and a planned path, with a scale bar and a legend, encoded as PNG (libpng).
// No browser, no GPU; the same inputs give the same bytes.

#include "skelgraph/graph.hpp"
#include "skelgraph/types.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace skelgraph::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// The picture's colours (tests look for them).
namespace palette {
inline constexpr Rgb background{255, 255, 255};
inline constexpr Rgb edge{71, 85, 105};    ///< slate
inline constexpr Rgb node{29, 78, 216};    ///< blue, filled squares
inline constexpr Rgb gate{234, 88, 12};    ///< orange, filled circles
inline constexpr Rgb path{219, 39, 119};   ///< magenta, thick line over a white halo
inline constexpr Rgb outline{17, 24, 39};  ///< rim of vertices, scale bar, text
}  // namespace palette

/// An 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3

  Image() = default;
  Image(int w, int h, Rgb fill);
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);
  /// c over the pixel with coverage alpha in [0, 1]; outside the image: nothing.
  void blend(int x, int y, Rgb c, double alpha);
};

enum class View { Top, Side };

/// "top" or "side"; throws std::invalid_argument otherwise.
View parseView(const std::string& name);

struct RenderOptions {
  View view = View::Top;
  int width = 1600;  ///< px; the height follows from the scene's aspect ratio
};

/// World to image: top view looks down -z (x right, y up), side view looks along +y
/// (x right, z up). Pixel (i, j) covers [i, i+1) x [j, j+1).
struct Projection {
  View view = View::Top;
  double scale = 1;  ///< px per m
  double u0 = 0;     ///< world u (x) at image x = 0
  double v0 = 0;     ///< world v (y or z) at image y = 0 (the top row)

  std::array<double, 2> toImage(const Vec3& p) const;
  /// Larger is nearer the viewer (z for top, -y for side).
  double depth(const Vec3& p) const;
};

struct RenderScene {
  const SkeletonGraph* graph = nullptr;  ///< required
  const PointCloud* cloud = nullptr;     ///< may be null or empty
  std::vector<Vec3> path;                ///< waypoints, may be empty
};

struct RenderOutput {
  Image image;
  Projection projection;
};

/// Draws points (dots coloured by height, lightened), edges, nodes (squares), gates
/// (circles), the path, a scale bar and a legend. Throws std::invalid_argument for a width
/// outside [200, 16384] or a scene with nothing to draw.
RenderOutput renderScene(const RenderScene& scene, const RenderOptions& options = {});

/// PNG bytes (8-bit RGB, fixed compression, no time stamp). Throws std::runtime_error.
std::string encodePng(const Image& image);

}  // namespace skelgraph::render
