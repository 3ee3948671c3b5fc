// svg.hpp - dependency-free pictures for the tools: a flat-shaded, depth-sorted
// orthographic view of a mesh, with markers, paths, bar charts, line plots and text.

#ifndef BILATERAL_MAP_SUPPORT_SVG_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_SVG_HPP_INCLUDED

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "mesh_io.hpp"

namespace svg {

struct Color {
  double r = 0.6, g = 0.6, b = 0.6;
};

inline std::string hex(Color c) {
  char buffer[8];
  auto byte = [](double x) { return static_cast<int>(std::lround(std::clamp(x, 0.0, 1.0) * 255)); };
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return buffer;
}

inline Color grey() { return {0.78, 0.78, 0.76}; }

// Distinct colours for k of n items (hues around the wheel).
inline Color palette(std::size_t k, std::size_t n) {
  const double h = 6.0 * static_cast<double>(k) / static_cast<double>(std::max<std::size_t>(n, 1));
  const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  const int i = static_cast<int>(h) % 6;
  const double rgb[6][3] = {{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}};
  return {0.15 + 0.75 * rgb[i][0], 0.15 + 0.75 * rgb[i][1], 0.15 + 0.75 * rgb[i][2]};
}

// Bin b of n: a ramp from blue to orange, alternately lighter and darker so that neighbouring
// bins stay apart (the paper's figures alternate colours the same way).
inline Color bin_color(std::size_t b, std::size_t n) {
  const double t = n > 1 ? static_cast<double>(b) / static_cast<double>(n - 1) : 0;
  const double shade = b % 2 == 0 ? 1.0 : 0.78;
  return {shade * (0.15 + 0.85 * t), shade * (0.35 + 0.35 * std::sin(3.14159 * t)),
          shade * (0.95 - 0.8 * t)};
}

// Bin `bin` of an oriented layout (along x sides x across, as the maps store it): the along
// bin's colour, darker on the right of the path, paler away from it (four tints for 2 x 2).
inline Color layout_color(std::size_t bin, std::size_t along, std::size_t sides,
                          std::size_t across) {
  const std::size_t a = bin / (sides * across), side = bin / across % sides, c = bin % across;
  Color base = bin_color(a, along);
  const double dark = side == 1 ? 0.55 : 1.0;
  const double pale =
      across > 1 ? 0.55 * static_cast<double>(c) / static_cast<double>(across - 1) : 0.0;
  for (double* x : {&base.r, &base.g, &base.b}) *x = (1 - pale) * dark * *x + pale;
  return base;
}

// An orthographic view: rotate by yaw (about y) then pitch (about x), fit into a frame.
class View {
 public:
  View(const mesh_io::MeshData& mesh, double x, double y, double width, double height,
       double yaw = 0.0, double pitch = 0.0)
      : cy_(std::cos(yaw)), sy_(std::sin(yaw)), cp_(std::cos(pitch)), sp_(std::sin(pitch)) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const auto p = rotate(&mesh.positions[3 * v]);
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], p[static_cast<std::size_t>(k)]);
        hi[k] = std::max(hi[k], p[static_cast<std::size_t>(k)]);
      }
    }
    const double span_x = std::max(hi[0] - lo[0], 1e-12), span_y = std::max(hi[1] - lo[1], 1e-12);
    scale_ = 0.92 * std::min(width / span_x, height / span_y);
    ox_ = x + width / 2 - scale_ * (lo[0] + hi[0]) / 2;
    oy_ = y + height / 2 + scale_ * (lo[1] + hi[1]) / 2;
  }
  std::array<double, 3> rotate(const double* p) const {
    const double x = cy_ * p[0] + sy_ * p[2], z = -sy_ * p[0] + cy_ * p[2];
    return {x, cp_ * p[1] - sp_ * z, sp_ * p[1] + cp_ * z};
  }
  // Canvas coordinates (x right, y down) and depth (larger is nearer the viewer).
  std::array<double, 3> project(const double* p) const {
    const auto r = rotate(p);
    return {ox_ + scale_ * r[0], oy_ - scale_ * r[1], r[2]};
  }

 private:
  double cy_, sy_, cp_, sp_, scale_ = 1, ox_ = 0, oy_ = 0;
};

class Canvas {
 public:
  Canvas(double width, double height) : width_(width), height_(height) {}

  // Faces far to near, each shaded by how squarely it faces the viewer. A face looking away
  // is drawn darker (the inside of a cut shape) unless cull_back is set.
  void mesh(const mesh_io::MeshData& m, const std::vector<Color>& face_color, const View& view,
            bool cull_back = false) {
    std::vector<std::tuple<double, std::size_t>> order;
    std::vector<std::array<double, 3>> p(m.vertex_count());
    for (std::size_t v = 0; v < m.vertex_count(); ++v) p[v] = view.project(&m.positions[3 * v]);
    for (std::size_t f = 0; f < m.triangles.size() / 3; ++f) {
      const auto& a = p[m.triangles[3 * f]];
      const auto& b = p[m.triangles[3 * f + 1]];
      const auto& c = p[m.triangles[3 * f + 2]];
      order.push_back({(a[2] + b[2] + c[2]) / 3, f});
    }
    std::sort(order.begin(), order.end());
    for (const auto& [depth, f] : order) {
      (void)depth;
      const auto& a = p[m.triangles[3 * f]];
      const auto& b = p[m.triangles[3 * f + 1]];
      const auto& c = p[m.triangles[3 * f + 2]];
      // Screen-space normal: y is down, so a positive cross product faces the viewer.
      const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2], vx = c[0] - a[0],
                   vy = c[1] - a[1], vz = c[2] - a[2];
      const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
      const double facing = len > 0 ? -nz / len : 0;
      if (cull_back && facing < 0) continue;
      const double light = len > 0 ? std::abs(0.3 * nx - 0.5 * ny - 0.8 * nz) / len : 0.5;
      const double shade = (facing >= 0 ? 0.45 : 0.3) + 0.55 * light;
      const Color base = f < face_color.size() ? face_color[f] : grey();
      const std::string fill = hex({base.r * shade, base.g * shade, base.b * shade});
      char buffer[200];
      std::snprintf(buffer, sizeof buffer,
                    "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"%s\" stroke=\"%s\" "
                    "stroke-width=\"0.4\"/>\n",
                    a[0], a[1], b[0], b[1], c[0], c[1], fill.c_str(), fill.c_str());
      body_ += buffer;
    }
  }
  void circle(double x, double y, double r, Color fill, Color stroke = {0.1, 0.1, 0.1}) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer,
                  "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"%s\" stroke=\"%s\" "
                  "stroke-width=\"1.2\"/>\n",
                  x, y, r, hex(fill).c_str(), hex(stroke).c_str());
    body_ += buffer;
  }
  void polyline(const std::vector<std::array<double, 2>>& points, Color stroke, double width,
                const std::string& dash = "") {
    if (points.empty()) return;
    body_ += "<polyline fill=\"none\" stroke=\"" + hex(stroke) + "\" stroke-width=\"" +
             number(width) + "\" stroke-linejoin=\"round\"" +
             (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") + " points=\"";
    for (const auto& p : points) body_ += number(p[0]) + "," + number(p[1]) + " ";
    body_ += "\"/>\n";
  }
  void line(double x1, double y1, double x2, double y2, Color stroke, double width = 1,
            double opacity = 1) {
    char buffer[240];
    std::snprintf(buffer, sizeof buffer,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                  "stroke-width=\"%.2f\" stroke-opacity=\"%.2f\"/>\n",
                  x1, y1, x2, y2, hex(stroke).c_str(), width, opacity);
    body_ += buffer;
  }
  void rect(double x, double y, double w, double h, Color fill, Color stroke = {-1, -1, -1}) {
    char buffer[240];
    std::snprintf(buffer, sizeof buffer,
                  "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"%s/>\n", x,
                  y, w, h, fill.r < 0 ? "none" : hex(fill).c_str(),
                  stroke.r < 0 ? "" : (" stroke=\"" + hex(stroke) + "\"").c_str());
    body_ += buffer;
  }
  void text(double x, double y, const std::string& s, double size = 13,
            const char* anchor = "start", bool bold = false) {
    std::string escaped;
    for (char c : s)
      escaped += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    char buffer[120];
    std::snprintf(buffer, sizeof buffer,
                  "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%.1f\" text-anchor=\"%s\"%s>", x, y,
                  size, anchor, bold ? " font-weight=\"bold\"" : "");
    body_ += buffer + escaped + "</text>\n";
  }
  // A histogram: bars coloured by bin, with a frame and a caption.
  void histogram(double x, double y, double w, double h, const std::vector<double>& bins,
                 const std::string& caption) {
    rect(x, y, w, h, {1, 1, 1}, {0.4, 0.4, 0.4});
    double top = 1e-12;
    for (double b : bins) top = std::max(top, b);
    const double bar = w / static_cast<double>(std::max<std::size_t>(bins.size(), 1));
    for (std::size_t k = 0; k < bins.size(); ++k) {
      const double bh = (h - 4) * bins[k] / top;
      rect(x + static_cast<double>(k) * bar + 1, y + h - bh, bar - 2, bh,
           bin_color(k, bins.size()));
    }
    text(x + w / 2, y + h + 16, caption, 12, "middle");
  }
  // The histogram of an oriented map as a grid: one column per along bin, one row per
  // (side, across) pair, each cell as dark as its share of the largest value.
  void grid_histogram(double x, double y, double w, double h, const std::vector<double>& bins,
                      std::size_t along, std::size_t sides, std::size_t across,
                      const std::string& caption) {
    const std::size_t rows = sides * across;
    double top = 1e-12;
    for (double b : bins) top = std::max(top, b);
    const double cw = w / static_cast<double>(along), ch = h / static_cast<double>(rows);
    for (std::size_t k = 0; k < bins.size(); ++k) {
      const std::size_t column = k / rows, row = k % rows;
      const Color full = layout_color(k, along, sides, across);
      const double t = bins[k] / top;
      rect(x + static_cast<double>(column) * cw, y + static_cast<double>(row) * ch, cw, ch,
           {1 - t * (1 - full.r), 1 - t * (1 - full.g), 1 - t * (1 - full.b)}, {0.85, 0.85, 0.85});
    }
    rect(x, y, w, h, {-1, -1, -1}, {0.4, 0.4, 0.4});
    for (std::size_t row = 0; row < rows; ++row) {
      const std::size_t side = row / across, c = row % across;
      const std::string label = std::string(side == 0 ? "left" : "right") +
                                (across > 1 ? ", across " + std::to_string(c + 1) : "");
      text(x - 6, y + (static_cast<double>(row) + 0.65) * ch, label, 11, "end");
    }
    text(x + w / 2, y + h + 16, caption, 12, "middle");
  }
  bool save(const std::string& path) const {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return false;
    std::fprintf(f,
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                 "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\">\n",
                 width_, height_, width_, height_);
    std::fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    std::fputs(body_.c_str(), f);
    std::fputs("</svg>\n", f);
    return std::fclose(f) == 0;
  }

 private:
  static std::string number(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", x);
    return buffer;
  }
  double width_, height_;
  std::string body_;
};

// A line plot with axes, ticks, labels and a legend. Each series: name, colour, dash, points.
struct Series {
  std::string name;
  Color color;
  std::string dash;
  std::vector<std::array<double, 2>> points;
};

inline void plot(Canvas& canvas, double x, double y, double w, double h,
                 const std::vector<Series>& series, double x_max, double y_max,
                 const std::string& title, const std::string& x_label, const std::string& y_label,
                 int x_ticks = 5, bool percent_y = true, bool legend = true) {
  const double left = x + 48, bottom = y + h - 36, right = x + w - 8, top = y + 22;
  canvas.text((left + right) / 2, y + 14, title, 14, "middle", true);
  canvas.rect(left, top, right - left, bottom - top, {1, 1, 1}, {0.3, 0.3, 0.3});
  for (int t = 0; t <= x_ticks; ++t) {
    const double v = x_max * t / x_ticks, px = left + (right - left) * t / x_ticks;
    canvas.line(px, bottom, px, bottom + 4, {0.3, 0.3, 0.3});
    char label[32];
    std::snprintf(label, sizeof label, "%g", v);
    canvas.text(px, bottom + 16, label, 11, "middle");
  }
  for (int t = 0; t <= 5; ++t) {
    const double v = y_max * t / 5, py = bottom - (bottom - top) * t / 5;
    canvas.line(left - 4, py, left, py, {0.3, 0.3, 0.3});
    if (t > 0) canvas.line(left, py, right, py, {0.85, 0.85, 0.85}, 0.6);
    char label[32];
    std::snprintf(label, sizeof label, percent_y ? "%.0f%%" : "%g", percent_y ? 100 * v : v);
    canvas.text(left - 6, py + 4, label, 11, "end");
  }
  canvas.text((left + right) / 2, bottom + 32, x_label, 12, "middle");
  canvas.text(x + 12, (top + bottom) / 2, y_label, 12, "middle");
  for (const auto& s : series) {
    std::vector<std::array<double, 2>> points;
    for (const auto& p : s.points)
      points.push_back(
          {left + (right - left) * p[0] / x_max, bottom - (bottom - top) * p[1] / y_max});
    canvas.polyline(points, s.color, 2, s.dash);
  }
  if (!legend) return;
  // The legend in the top-left corner (rising curves leave it empty), on white.
  const double legend_height = 6 + 13 * static_cast<double>(series.size());
  canvas.rect(left + 6, top + 4, 132, legend_height, {1, 1, 1}, {0.75, 0.75, 0.75});
  for (std::size_t s = 0; s < series.size(); ++s) {
    const double ly = top + 15 + 13 * static_cast<double>(s);
    canvas.polyline({{left + 12, ly - 4}, {left + 34, ly - 4}}, series[s].color, 2, series[s].dash);
    canvas.text(left + 40, ly, series[s].name, 10);
  }
}

// One row of legend entries, for several plots that share their series.
inline void legend_row(Canvas& canvas, double x, double y, const std::vector<Series>& series,
                       double step = 140) {
  for (std::size_t s = 0; s < series.size(); ++s) {
    const double lx = x + step * static_cast<double>(s);
    canvas.polyline({{lx, y - 4}, {lx + 24, y - 4}}, series[s].color, 2, series[s].dash);
    canvas.text(lx + 30, y, series[s].name, 11);
  }
}

// A coarse copy for thumbnails: vertices clustered on a grid of `cells` along the longest side.
inline mesh_io::MeshData simplify(const mesh_io::MeshData& m, int cells) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], m.positions[3 * v + k]);
      hi[k] = std::max(hi[k], m.positions[3 * v + k]);
    }
  const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-12}) / cells;
  std::map<std::array<long, 3>, std::uint32_t> cluster;
  std::vector<std::uint32_t> of(m.vertex_count());
  std::vector<std::array<double, 4>> sum;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    std::array<long, 3> key{};
    for (std::size_t k = 0; k < 3; ++k)
      key[k] = static_cast<long>((m.positions[3 * v + k] - lo[k]) / size);
    auto [it, inserted] = cluster.emplace(key, static_cast<std::uint32_t>(sum.size()));
    if (inserted) sum.push_back({0, 0, 0, 0});
    of[v] = it->second;
    for (std::size_t k = 0; k < 3; ++k) sum[it->second][k] += m.positions[3 * v + k];
    sum[it->second][3] += 1;
  }
  mesh_io::MeshData out;
  for (const auto& s : sum)
    out.positions.insert(out.positions.end(), {s[0] / s[3], s[1] / s[3], s[2] / s[3]});
  for (std::size_t f = 0; f + 2 < m.triangles.size(); f += 3) {
    const std::uint32_t a = of[m.triangles[f]], b = of[m.triangles[f + 1]],
                        c = of[m.triangles[f + 2]];
    if (a != b && b != c && a != c) out.triangles.insert(out.triangles.end(), {a, b, c});
  }
  return out;
}

// A coloured PLY (per-vertex colours; each face gets its own three vertices so that colours
// stay flat) for MeshLab or Blender.
inline bool write_colored_ply(const std::string& path, const mesh_io::MeshData& m,
                              const std::vector<Color>& face_color) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  const std::size_t faces = m.triangles.size() / 3;
  std::fprintf(f,
               "ply\nformat ascii 1.0\ncomment bilateral_map demo\nelement vertex %zu\nproperty "
               "float x\nproperty float y\nproperty float z\n"
               "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face "
               "%zu\nproperty list uchar int vertex_indices\nend_header\n",
               3 * faces, faces);
  auto byte = [](double x) { return static_cast<int>(std::lround(std::clamp(x, 0.0, 1.0) * 255)); };
  for (std::size_t t = 0; t < faces; ++t) {
    const Color c = t < face_color.size() ? face_color[t] : grey();
    for (std::size_t k = 0; k < 3; ++k) {
      const double* p = &m.positions[3 * std::size_t{m.triangles[3 * t + k]}];
      std::fprintf(f, "%.6g %.6g %.6g %d %d %d\n", p[0], p[1], p[2], byte(c.r), byte(c.g),
                   byte(c.b));
    }
  }
  for (std::size_t t = 0; t < faces; ++t)
    std::fprintf(f, "3 %zu %zu %zu\n", 3 * t, 3 * t + 1, 3 * t + 2);
  return std::fclose(f) == 0;
}

// The colours of a dense map (image[v]: the vertex of B for vertex v of A, or `unmatched`): B's
// faces by position (its bounding box to RGB), A's by the colours of their corners' images
// (grey where unmatched); each face takes the mean of its corners' colours.
struct DenseColors {
  std::vector<Color> a, b;
};

template <class Image>
DenseColors dense_colors(const mesh_io::MeshData& a, const mesh_io::MeshData& b, const Image& image,
                         typename Image::value_type unmatched) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < b.positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], b.positions[i]);
    hi[i % 3] = std::max(hi[i % 3], b.positions[i]);
  }
  auto color_of_b = [&](std::size_t w) {
    double c[3];
    for (std::size_t k = 0; k < 3; ++k)
      c[k] = 0.15 + 0.8 * (b.positions[3 * w + k] - lo[k]) / std::max(hi[k] - lo[k], 1e-12);
    return Color{c[0], c[1], c[2]};
  };
  auto face_colors = [](const mesh_io::MeshData& m, auto&& vertex_color) {
    std::vector<Color> out;
    for (std::size_t f = 0; f + 2 < m.triangles.size(); f += 3) {
      Color sum{0, 0, 0};
      for (std::size_t k = 0; k < 3; ++k) {
        const Color c = vertex_color(m.triangles[f + k]);
        sum = {sum.r + c.r / 3, sum.g + c.g / 3, sum.b + c.b / 3};
      }
      out.push_back(sum);
    }
    return out;
  };
  DenseColors out;
  out.b = face_colors(b, color_of_b);
  out.a = face_colors(a, [&](std::size_t v) {
    return image[v] == unmatched ? Color{0.6, 0.6, 0.6} : color_of_b(image[v]);
  });
  return out;
}

// A and B side by side in those colours, under `title`.
inline bool draw_dense(const std::string& path, const mesh_io::MeshData& a,
                       const mesh_io::MeshData& b, const DenseColors& colors,
                       const std::string& title) {
  Canvas canvas(1000, 540);
  canvas.text(500, 26, title, 15, "middle", true);
  canvas.mesh(a, colors.a, View(a, 20, 50, 470, 470, 0.4, -0.25));
  canvas.mesh(b, colors.b, View(b, 510, 50, 470, 470, 0.4, -0.25));
  return canvas.save(path);
}

}  // namespace svg

#endif  // BILATERAL_MAP_SUPPORT_SVG_HPP_INCLUDED
