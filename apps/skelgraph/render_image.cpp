#include "render_image.hpp"

#include "render_font.hpp"

#include "skelgraph/planner.hpp"  // graphParam

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace skelgraph::render {

// ---------------------------------------------------------------- image

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(std::size_t(w) * h * 3) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

Rgb Image::at(int x, int y) const {
  const std::size_t i = (std::size_t(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (std::size_t(y) * width + x) * 3;
  rgb[i] = c.r;
  rgb[i + 1] = c.g;
  rgb[i + 2] = c.b;
}

void Image::blend(int x, int y, Rgb c, double alpha) {
  if (x < 0 || y < 0 || x >= width || y >= height || alpha <= 0) return;
  if (alpha >= 1) {
    set(x, y, c);
    return;
  }
  const std::size_t i = (std::size_t(y) * width + x) * 3;
  auto mix = [alpha](std::uint8_t under, std::uint8_t over) {
    return std::uint8_t(std::lround(under + (double(over) - under) * alpha));
  };
  rgb[i] = mix(rgb[i], c.r);
  rgb[i + 1] = mix(rgb[i + 1], c.g);
  rgb[i + 2] = mix(rgb[i + 2], c.b);
}

View parseView(const std::string& name) {
  if (name == "top") return View::Top;
  if (name == "side") return View::Side;
  throw std::invalid_argument("--view: expected 'top' or 'side', got '" + name + "'");
}

std::array<double, 2> Projection::toImage(const Vec3& p) const {
  const double v = view == View::Top ? p.y() : p.z();
  return {(p.x() - u0) * scale, (v0 - v) * scale};
}

double Projection::depth(const Vec3& p) const {
  return view == View::Top ? p.z() : -p.y();
}

// ---------------------------------------------------------------- drawing helpers

namespace {

using P2 = std::array<double, 2>;

Rgb lerp(Rgb a, Rgb b, double t) {
  auto m = [t](std::uint8_t x, std::uint8_t y) {
    return std::uint8_t(std::lround(x + (double(y) - x) * t));
  };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

/// Height ramp: blue, teal, green, yellow, red.
Rgb heightRamp(double t) {
  static constexpr Rgb stops[] = {
      {49, 54, 149}, {54, 144, 192}, {102, 189, 99}, {250, 200, 60}, {215, 48, 39}};
  constexpr int n = int(std::size(stops)) - 1;
  t = std::clamp(t, 0.0, 1.0) * n;
  const int i = std::min(int(t), n - 1);
  return lerp(stops[i], stops[i + 1], t - i);
}

/// A map point at relative height t drawn with strength in [0, 1]: always lighter than the
/// graph's colours.
Rgb pointColour(double t, double strength) {
  return lerp(palette::background, heightRamp(t), 0.12 + 0.58 * strength);
}

double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

double segmentDistance(const P2& p, const P2& a, const P2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0.0;
  t = clamp01(t);
  const double ex = a[0] + t * dx - p[0], ey = a[1] + t * dy - p[1];
  return std::sqrt(ex * ex + ey * ey);
}

struct PixelBox {
  int x0, y0, x1, y1;  // inclusive
};

PixelBox boxAround(const Image& img, double xmin, double ymin, double xmax, double ymax) {
  return {std::max(0, int(std::floor(xmin))), std::max(0, int(std::floor(ymin))),
          std::min(img.width - 1, int(std::floor(xmax))),
          std::min(img.height - 1, int(std::floor(ymax)))};
}

/// Round-capped line of `width` px, antialiased by distance to the segment.
void drawLine(Image& img, const P2& a, const P2& b, double width, Rgb c) {
  const double h = 0.5 * width;
  const PixelBox box = boxAround(img, std::min(a[0], b[0]) - h - 1, std::min(a[1], b[1]) - h - 1,
                                 std::max(a[0], b[0]) + h + 1, std::max(a[1], b[1]) + h + 1);
  for (int y = box.y0; y <= box.y1; ++y)
    for (int x = box.x0; x <= box.x1; ++x) {
      const double d = segmentDistance({x + 0.5, y + 0.5}, a, b);
      img.blend(x, y, c, clamp01(h + 0.5 - d));
    }
}

/// A polyline as one shape (joints are not blended twice).
void drawPolyline(Image& img, const std::vector<P2>& pts, double width, Rgb c) {
  if (pts.empty()) return;
  const double h = 0.5 * width;
  double xmin = pts[0][0], xmax = xmin, ymin = pts[0][1], ymax = ymin;
  for (const P2& p : pts) {
    xmin = std::min(xmin, p[0]);
    xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]);
    ymax = std::max(ymax, p[1]);
  }
  const PixelBox box = boxAround(img, xmin - h - 1, ymin - h - 1, xmax + h + 1, ymax + h + 1);
  if (box.x1 < box.x0 || box.y1 < box.y0) return;
  const int bw = box.x1 - box.x0 + 1;
  std::vector<float> coverage(std::size_t(bw) * (box.y1 - box.y0 + 1), 0.0f);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const P2& a = pts[i];
    const P2& b = pts[i + 1 < pts.size() ? i + 1 : i];
    const PixelBox sb = boxAround(img, std::min(a[0], b[0]) - h - 1, std::min(a[1], b[1]) - h - 1,
                                  std::max(a[0], b[0]) + h + 1, std::max(a[1], b[1]) + h + 1);
    for (int y = sb.y0; y <= sb.y1; ++y)
      for (int x = sb.x0; x <= sb.x1; ++x) {
        const double cov = clamp01(h + 0.5 - segmentDistance({x + 0.5, y + 0.5}, a, b));
        float& slot = coverage[std::size_t(y - box.y0) * bw + (x - box.x0)];
        slot = std::max(slot, float(cov));
      }
  }
  for (int y = box.y0; y <= box.y1; ++y)
    for (int x = box.x0; x <= box.x1; ++x)
      img.blend(x, y, c, coverage[std::size_t(y - box.y0) * bw + (x - box.x0)]);
}

void fillCircle(Image& img, const P2& c, double r, Rgb colour) {
  const PixelBox box = boxAround(img, c[0] - r - 1, c[1] - r - 1, c[0] + r + 1, c[1] + r + 1);
  for (int y = box.y0; y <= box.y1; ++y)
    for (int x = box.x0; x <= box.x1; ++x) {
      const double d = std::hypot(x + 0.5 - c[0], y + 0.5 - c[1]);
      img.blend(x, y, colour, clamp01(r + 0.5 - d));
    }
}

/// Axis-aligned square of half side h, antialiased by exact pixel overlap.
void fillSquare(Image& img, const P2& c, double h, Rgb colour) {
  const PixelBox box = boxAround(img, c[0] - h - 1, c[1] - h - 1, c[0] + h + 1, c[1] + h + 1);
  auto overlap = [](double lo, double hi, int px) {
    return std::max(0.0, std::min(hi, px + 1.0) - std::max(lo, double(px)));
  };
  for (int y = box.y0; y <= box.y1; ++y)
    for (int x = box.x0; x <= box.x1; ++x)
      img.blend(x, y, colour, overlap(c[0] - h, c[0] + h, x) * overlap(c[1] - h, c[1] + h, y));
}

void fillRect(Image& img, int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) img.set(x, y, c);
}

/// 1, 2 or 5 times a power of ten, at most `limit`.
double niceLength(double limit) {
  if (!(limit > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(limit)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= limit) return m * p;
  return p;
}

std::string formatMetres(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g m", v);
  return buf;
}

std::string formatRange(double lo, double hi) {
  char buf[80];
  const int digits = (hi - lo) < 10 ? 1 : 0;
  std::snprintf(buf, sizeof buf, "z %.*f to %.*f m", digits, lo, digits, hi);
  return buf;
}

struct Extent {
  double umin = std::numeric_limits<double>::infinity();
  double umax = -std::numeric_limits<double>::infinity();
  double vmin = std::numeric_limits<double>::infinity();
  double vmax = -std::numeric_limits<double>::infinity();
  void add(double u, double v) {
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  bool valid() const { return umin <= umax && vmin <= vmax; }
};

}  // namespace

// ---------------------------------------------------------------- the picture

RenderOutput renderScene(const RenderScene& scene, const RenderOptions& options) {
  if (scene.graph == nullptr) throw std::invalid_argument("render: no graph");
  if (options.width < 200 || options.width > 16384) {
    throw std::invalid_argument("--width: expected 200 to 16384 px, got " +
                                std::to_string(options.width));
  }
  const SkeletonGraph& graph = *scene.graph;
  const bool top = options.view == View::Top;
  auto uv = [top](const Vec3& p) { return P2{p.x(), top ? p.y() : p.z()}; };

  Extent ext;
  double zmin = std::numeric_limits<double>::infinity();
  double zmax = -zmin;
  const bool have_cloud = scene.cloud != nullptr && !scene.cloud->empty();
  if (have_cloud) {
    for (const Vec3f& q : scene.cloud->points) {
      const Vec3 p = q.cast<double>();
      const P2 w = uv(p);
      ext.add(w[0], w[1]);
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
  }
  for (const Vertex& v : graph.vertices) ext.add(uv(v.position)[0], uv(v.position)[1]);
  for (const Vec3& p : scene.path) ext.add(uv(p)[0], uv(p)[1]);
  if (!ext.valid()) throw std::invalid_argument("render: nothing to draw (empty map and graph)");

  // Layout: padding, the drawing, a footer with the scale bar and the legend.
  const int W = options.width;
  const int ts = std::max(1, int(std::lround(W / 800.0)));  // text magnification
  const int pad = std::max(12, W / 50);
  const int footer = textHeight(ts) + 2 * ts + pad;
  const double ext_u = std::max(ext.umax - ext.umin, 1e-3);
  const double ext_v = std::max(ext.vmax - ext.vmin, 1e-3);
  double scale = double(W - 2 * pad) / ext_u;
  const double max_content_h = 3.0 * W;
  if (ext_v * scale > max_content_h) scale = max_content_h / ext_v;
  const int content_h = std::max(1, int(std::ceil(ext_v * scale)));
  const int H = pad + content_h + pad + footer;

  Projection proj;
  proj.view = options.view;
  proj.scale = scale;
  const double left = 0.5 * (W - ext_u * scale);  // centre horizontally
  proj.u0 = ext.umin - left / scale;
  proj.v0 = ext.vmax + pad / scale;

  Image img(W, H, palette::background);

  // Points, all of them whatever their depth (every storey of a building seen from above):
  // each pixel's colour is the mean height of the points that fall in it, its strength how
  // much of the depth range they fill (up to 64 slices of about the map resolution). Walls,
  // which fill their whole height, come out strong; floors, ceilings and roofs, one thin
  // layer each, faint; and all of it lighter than the graph.
  if (have_cloud) {
    const double resolution = graphParam(graph, "resolution").value_or(0.2);
    // Dots of half the map resolution, 1 to 6 px.
    const int dot = std::clamp(int(std::lround(scale * 0.5 * resolution)), 1, 6);
    double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin;
    for (const Vec3f& q : scene.cloud->points) {
      const double d = proj.depth(q.cast<double>());
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    }
    const int slices = std::clamp(int(std::ceil((dmax - dmin) / resolution)), 1, 64);
    const double per_slice = slices / std::max(dmax - dmin, 1e-9);
    const std::size_t n = std::size_t(W) * H;
    std::vector<std::uint64_t> filled(n, 0);
    std::vector<float> zsum(n, 0.0f);
    std::vector<std::uint32_t> count(n, 0);
    for (const Vec3f& q : scene.cloud->points) {
      const Vec3 p = q.cast<double>();
      const P2 xy = proj.toImage(p);
      const int x0 = int(std::floor(xy[0] - 0.5 * (dot - 1)));
      const int y0 = int(std::floor(xy[1] - 0.5 * (dot - 1)));
      const int slice = std::clamp(int((proj.depth(p) - dmin) * per_slice), 0, slices - 1);
      for (int y = std::max(y0, 0); y < std::min(y0 + dot, H); ++y)
        for (int x = std::max(x0, 0); x < std::min(x0 + dot, W); ++x) {
          const std::size_t i = std::size_t(y) * W + x;
          filled[i] |= std::uint64_t{1} << slice;
          zsum[i] += q.z();
          ++count[i];
        }
    }
    // Full strength at the 99th percentile of the filled slice counts.
    std::vector<int> fills;
    for (std::size_t i = 0; i < n; ++i)
      if (count[i] > 0) fills.push_back(std::popcount(filled[i]));
    double full = 1;
    if (!fills.empty()) {
      const auto nth = fills.begin() + std::ptrdiff_t(0.99 * double(fills.size() - 1));
      std::nth_element(fills.begin(), nth, fills.end());
      full = std::max(1, *nth);
    }
    const double zr = zmax - zmin;
    for (std::size_t i = 0; i < n; ++i) {
      if (count[i] == 0) continue;
      const double z = double(zsum[i]) / double(count[i]);
      const double fill = std::min(1.0, std::popcount(filled[i]) / full);
      img.set(int(i % W), int(i / W),
              pointColour(zr > 1e-9 ? (z - zmin) / zr : 0.5, std::pow(fill, 0.7)));
    }
  }

  // Sizes scale with the picture, not with the map.
  const double unit = std::max(1.0, W / 1000.0);
  const double edge_w = std::max(2.0, 1.6 * unit);  // 2 px: a full-colour core
  const double node_h = 3.2 * unit;                 // half side of a node's square
  const double gate_r = 3.0 * unit;
  const double rim = std::max(1.0, 0.8 * unit);
  const double path_w = 4.5 * unit;
  const double halo = 2.0 * unit;

  // Edges, farthest first.
  std::vector<std::size_t> order(graph.edges.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto edgeDepth = [&](std::size_t i) {
    const Edge& e = graph.edges[i];
    return proj.depth(graph.vertices[e.source].position) +
           proj.depth(graph.vertices[e.target].position);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return edgeDepth(a) < edgeDepth(b); });
  for (std::size_t i : order) {
    const Edge& e = graph.edges[i];
    drawLine(img, proj.toImage(graph.vertices[e.source].position),
             proj.toImage(graph.vertices[e.target].position), edge_w, palette::edge);
  }

  // Vertices, farthest first: nodes as squares, gates as circles, each with a dark rim.
  order.resize(graph.vertices.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return proj.depth(graph.vertices[a].position) < proj.depth(graph.vertices[b].position);
  });
  for (std::size_t i : order) {
    const Vertex& v = graph.vertices[i];
    const P2 c = proj.toImage(v.position);
    if (v.kind == VertexKind::Node) {
      fillSquare(img, c, node_h + rim, palette::outline);
      fillSquare(img, c, node_h, palette::node);
    } else {
      fillCircle(img, c, gate_r + rim, palette::outline);
      fillCircle(img, c, gate_r, palette::gate);
    }
  }

  // The path on top: a white halo, the line, round ends at start and goal.
  if (!scene.path.empty()) {
    std::vector<P2> pts;
    for (const Vec3& p : scene.path) pts.push_back(proj.toImage(p));
    drawPolyline(img, pts, path_w + 2 * halo, palette::background);
    drawPolyline(img, pts, path_w, palette::path);
    for (const P2& end : {pts.front(), pts.back()}) {
      fillCircle(img, end, 1.3 * path_w + rim, palette::outline);
      fillCircle(img, end, 1.3 * path_w, palette::path);
    }
  }

  // Footer: scale bar, then the legend items that fit.
  const int th = textHeight(ts);
  const int fy = pad + content_h + pad;  // top of the footer
  const int cy = fy + th / 2;            // its centre line
  int x = pad;
  {
    const double len_m = niceLength(0.2 * (W - 2 * pad) / scale);
    const int len_px = std::max(1, int(std::lround(len_m * scale)));
    const int bar = std::max(2, 2 * ts);
    fillRect(img, x, cy - bar / 2, x + len_px, cy - bar / 2 + bar, palette::outline);
    fillRect(img, x, cy - th / 2, x + std::max(1, ts), cy + th / 2 + 1, palette::outline);
    fillRect(img, x + len_px - std::max(1, ts), cy - th / 2, x + len_px, cy + th / 2 + 1,
             palette::outline);
    x += len_px + 3 * ts;
    const std::string label = formatMetres(len_m);
    drawText(img, x, fy, label, ts, palette::outline);
    x += textWidth(label, ts) + 10 * ts;
  }
  const int sw = 8 * ts;  // swatch width
  auto fits = [&](int w) { return x + w <= W - pad; };
  auto label = [&](const std::string& text) {
    drawText(img, x, fy, text, ts, palette::outline);
    x += textWidth(text, ts) + 8 * ts;
  };
  const std::string view_label = top ? "top view" : "side view";
  const int view_w = textWidth(view_label, ts);
  auto room = [&](int w) { return fits(w + 8 * ts + view_w); };
  if (room(sw + 2 * ts + textWidth("node", ts))) {
    fillSquare(img, {x + sw / 2.0, double(cy)}, 3.2 * ts + 1, palette::outline);
    fillSquare(img, {x + sw / 2.0, double(cy)}, 3.2 * ts, palette::node);
    x += sw + 2 * ts;
    label("node");
  }
  if (room(sw + 2 * ts + textWidth("gate", ts))) {
    fillCircle(img, {x + sw / 2.0, cy + 0.5}, 3.2 * ts + 1, palette::outline);
    fillCircle(img, {x + sw / 2.0, cy + 0.5}, 3.2 * ts, palette::gate);
    x += sw + 2 * ts;
    label("gate");
  }
  if (room(2 * sw + 2 * ts + textWidth("edge", ts))) {
    drawLine(img, {double(x), cy + 0.5}, {double(x + 2 * sw), cy + 0.5}, 1.6 * ts, palette::edge);
    x += 2 * sw + 2 * ts;
    label("edge");
  }
  if (!scene.path.empty() && room(2 * sw + 2 * ts + textWidth("path", ts))) {
    drawLine(img, {double(x), cy + 0.5}, {double(x + 2 * sw), cy + 0.5}, 2.2 * ts, palette::path);
    x += 2 * sw + 2 * ts;
    label("path");
  }
  if (have_cloud) {
    const std::string range = formatRange(zmin, zmax);
    const int ramp_w = 12 * sw;
    if (room(ramp_w + 2 * ts + textWidth(range, ts))) {
      for (int i = 0; i < ramp_w; ++i) {
        fillRect(img, x + i, cy - th / 2, x + i + 1, cy + th / 2 + 1,
                 pointColour(double(i) / (ramp_w - 1), 1.0));
      }
      x += ramp_w + 2 * ts;
      label(range);
    }
  }
  drawText(img, W - pad - view_w, fy, view_label, ts, palette::outline);

  return {std::move(img), proj};
}

}  // namespace skelgraph::render
