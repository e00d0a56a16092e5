// SPDX-License-Identifier: BSD-3-Clause
/// @file renderer.hpp
/// @brief Z-buffer rasterisation of registered depth, colour and labels: a table (black, a
/// multicoloured table cloth, or a wooden floor) and triangle meshes seen by a pinhole Camera.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "camera.hpp"
#include "image.hpp"

namespace abcm::sim {

/// Table top appearance.
enum class Background {
  Black,       ///< a black table top
  Multicolor,  ///< a multicoloured, patterned table cloth
  /// light wooden floor boards (CloPeMa-like photographs): planks 11-16 cm wide of slightly
  /// different tones, staggered joints, dark gaps and wavy grain along each plank
  Wood
};

/// The name of a background as the command line and files spell it: "black",
/// "multicolor" or "wood".
inline const char* background_name(Background b) {
  return b == Background::Black ? "black" : b == Background::Multicolor ? "multicolor" : "wood";
}

/// @brief The table: a rectangle centred at the table-frame origin in the plane z = 0.
template <class Scalar>
struct TableSettings {
  Scalar half_x = Scalar(0.8);                ///< half extent along x, metres
  Scalar half_y = Scalar(0.6);                ///< half extent along y, metres
  Background background = Background::Black;  ///< appearance
  std::uint64_t seed = 1;                     ///< seed of the table cloth pattern
};

/// @brief The noise-free images of one rendering.
struct RenderBuffers {
  DepthImage depth;  ///< camera z in metres, NaN where nothing was hit
  ColorImage color;  ///< RGB
  LabelImage label;  ///< PixelLabel per pixel
};

namespace detail {
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace detail

/// @brief Rasteriser for one camera and table. The table images are computed once in the
/// constructor; each frame copies them and draws meshes over them with a z-buffer.
template <class Scalar>
class Renderer {
 public:
  /// @brief Prepares the table images for `camera`.
  Renderer(const Camera<Scalar>& camera, const TableSettings<Scalar>& table = {})
      : camera_(camera), table_(table) {
    const int w = camera.intrinsics.width, h = camera.intrinsics.height;
    table_depth_ = DepthImage::Constant(h, w, std::numeric_limits<float>::infinity());
    table_color_ = ColorImage(w, h, 3, 0);
    table_label_ = LabelImage(w, h, 1, kLabelNone);
    const auto plane = camera.table_plane_in_camera();
    const Vec3<Scalar> n = plane.template head<3>();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Vec3<Scalar> r = camera.unproject(Scalar(x), Scalar(y), Scalar(1));
        const Scalar nr = n.dot(r);
        if (!(std::abs(nr) > Scalar(1e-9))) continue;
        const Scalar t = -plane[3] / nr;
        if (!(t > Scalar(0))) continue;
        const Vec3<Scalar> pt = camera.to_table(t * r);
        if (std::abs(pt.x()) > table.half_x || std::abs(pt.y()) > table.half_y) continue;
        table_depth_(y, x) = static_cast<float>(t);
        table_label_(x, y) = kLabelTable;
        const auto c = table_color(pt.x(), pt.y(), x, y);
        for (int k = 0; k < 3; ++k)
          table_color_(x, y, k) = c[static_cast<std::size_t>(k)];
      }
  }

  /// The camera.
  const Camera<Scalar>& camera() const { return camera_; }
  /// The table.
  const TableSettings<Scalar>& table() const { return table_; }

  /// @brief Starts a frame: `out` becomes the table alone (depth +inf where empty until
  /// finish()).
  void begin(RenderBuffers& out) const {
    out.depth = table_depth_;
    out.color = table_color_;
    out.label = table_label_;
  }

  /// @brief Draws a triangle mesh (both faces) with Lambertian shading of `albedo`
  /// (RGB in [0, 1]).
  /// @param vertices 3 x V table-frame positions.
  /// @param triangles index triples into `vertices`.
  /// @param label PixelLabel written where the mesh is visible.
  void draw(RenderBuffers& out, const Points3<Scalar>& vertices,
            const std::vector<std::array<Index, 3>>& triangles, const Vec3<Scalar>& albedo,
            std::uint8_t label) {
    const Index nv = vertices.cols();
    // per-vertex normals (area weighted) in the table frame, for shading
    normals_.setZero(3, nv);
    for (const auto& t : triangles) {
      const Vec3<Scalar> a = vertices.col(t[0]), b = vertices.col(t[1]), c = vertices.col(t[2]);
      Vec3<Scalar> fn = (b - a).cross(c - a);
      if (fn.dot(a - camera_.translation) > Scalar(0)) fn = -fn;  // two-sided: face the camera
      normals_.col(t[0]) += fn;
      normals_.col(t[1]) += fn;
      normals_.col(t[2]) += fn;
    }
    const Vec3<Scalar> light = Vec3<Scalar>(Scalar(0.3), Scalar(-0.4), Scalar(1)).normalized();
    screen_.resize(3, nv);
    shade_.resize(3, nv);
    const auto& k = camera_.intrinsics;
    const Eigen::Matrix<Scalar, 3, 3> rt = camera_.rotation.transpose();
    for (Index i = 0; i < nv; ++i) {
      const Vec3<Scalar> pc = rt * (vertices.col(i) - camera_.translation);
      if (pc.z() > kNear) {
        const Scalar iz = Scalar(1) / pc.z();
        screen_.col(i) << k.fx * pc.x() * iz + k.cx, k.fy * pc.y() * iz + k.cy, iz;
      } else {
        screen_.col(i) << Scalar(0), Scalar(0), Scalar(-1);
      }
      const Scalar nn = normals_.col(i).norm();
      const Scalar lambert = nn > Scalar(0) ? std::abs(normals_.col(i).dot(light)) / nn : Scalar(1);
      const Scalar s = Scalar(0.35) + Scalar(0.65) * lambert;
      shade_.col(i) = Scalar(255) * s * albedo;
    }
    for (const auto& t : triangles)
      raster(out, t, label);
  }

  /// @brief Ends a frame: empty depth (+inf) becomes NaN. Needed only for exact images:
  /// apply_kinect_noise() does the same on the way.
  void finish(RenderBuffers& out) const {
    float* d = out.depth.data();
    for (Index i = 0; i < out.depth.size(); ++i)
      if (!(d[i] < std::numeric_limits<float>::infinity()))
        d[i] = std::numeric_limits<float>::quiet_NaN();
  }

 private:
  static constexpr Scalar kNear = Scalar(0.05);

  std::array<std::uint8_t, 3> table_color(Scalar tx, Scalar ty, int px, int py) const {
    const std::uint64_t pix =
        detail::mix64(table_.seed * 1000003ULL + static_cast<std::uint64_t>(py) * 7919ULL +
                      static_cast<std::uint64_t>(px));
    const int grain = static_cast<int>(pix % 7) - 3;
    if (table_.background == Background::Black) {
      const int v = 16 + grain;
      return {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v),
              static_cast<std::uint8_t>(v + 2)};
    }
    if (table_.background == Background::Wood) return wood_color(tx, ty, grain);
    // a patchwork of coloured squares (6 cm) with thin white lines and diagonal stripes
    static const std::uint8_t palette[8][3] = {{220, 40, 40},  {250, 190, 30},  {40, 150, 60},
                                               {30, 90, 200},  {240, 240, 235}, {200, 60, 160},
                                               {250, 120, 30}, {60, 190, 200}};
    const Scalar cell = Scalar(0.06);
    const auto ix = static_cast<std::int64_t>(std::floor(tx / cell));
    const auto iy = static_cast<std::int64_t>(std::floor(ty / cell));
    const Scalar fx = tx / cell - Scalar(ix), fy = ty / cell - Scalar(iy);
    if (fx < Scalar(0.06) || fy < Scalar(0.06)) return {235, 235, 230};
    const std::uint64_t hsh =
        detail::mix64(table_.seed ^ (static_cast<std::uint64_t>(ix) * 73856093ULL) ^
                      (static_cast<std::uint64_t>(iy) * 19349663ULL));
    const auto* c = palette[hsh % 8];
    const bool stripe = ((hsh >> 8) & 1) && std::fmod(fx + fy, Scalar(0.5)) < Scalar(0.18);
    std::array<std::uint8_t, 3> out{};
    for (int q = 0; q < 3; ++q) {
      int v = (stripe ? c[q] / 2 + 20 : c[q]) + grain;
      out[static_cast<std::size_t>(q)] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
    return out;
  }

  // Floor boards along x: rows of planks (width from the row's hash), plank joints staggered
  // per row, a dark 1.5 mm gap around each plank, a tone per plank and grain lines that run
  // along the plank and waver (two sines of the position along it).
  std::array<std::uint8_t, 3> wood_color(Scalar tx, Scalar ty, int noise) const {
    const double row_width = 0.135;
    const auto row = static_cast<std::int64_t>(std::floor(double(ty) / row_width));
    const std::uint64_t rh = detail::mix64(table_.seed * 31ULL ^ static_cast<std::uint64_t>(row));
    const double unit = 1.0 / double(std::uint64_t(1) << 53);
    auto uniform = [&](std::uint64_t h) { return double(h >> 11) * unit; };
    const double fy = double(ty) / row_width - double(row);  // across the plank, [0, 1)
    const double length = 0.9 + 0.5 * uniform(rh);           // plank length in this row, m
    const double shifted = double(tx) + length * uniform(detail::mix64(rh + 1));
    const auto col = static_cast<std::int64_t>(std::floor(shifted / length));
    const double fx = shifted / length - double(col);  // along the plank, [0, 1)
    const std::uint64_t ph = detail::mix64(rh ^ (static_cast<std::uint64_t>(col) * 0x9e37ULL));
    const double gap = 0.0015;
    const bool joint = fy * row_width < gap || (1 - fy) * row_width < gap || fx * length < gap ||
                       (1 - fx) * length < gap;
    // plank tone: pale oak to light honey, +-8 % brightness
    const double tone = 0.92 + 0.16 * uniform(ph);
    const double warm = uniform(detail::mix64(ph + 7));
    double r = 212 * tone, g = (194 - 8 * warm) * tone, b = (172 - 14 * warm) * tone;
    // grain: stripes along the plank, bent by two slow sines, stronger in "cathedral" planks
    const double along = double(tx) + 7.0 * uniform(ph >> 3);
    const double across = fy * row_width +
                          0.012 * std::sin(along * (3.0 + 4.0 * uniform(ph >> 5)) + 6.0 * warm) +
                          0.006 * std::sin(along * 11.0 + 3.0 * tone);
    const double stripes = std::sin(across * 2.0 * 3.14159265358979 * (90.0 + 60.0 * warm));
    const double grain_depth = 0.04 + 0.06 * uniform(ph >> 9);
    const double gshade = 1.0 - grain_depth * (0.5 + 0.5 * stripes) * (0.5 + 0.5 * stripes);
    r *= gshade;
    g *= gshade;
    b *= gshade;
    if (joint) {
      r *= 0.55;
      g *= 0.5;
      b *= 0.45;
    }
    auto byte = [&](double v) {
      return static_cast<std::uint8_t>(std::clamp(int(std::lround(v)) + noise, 0, 255));
    };
    return {byte(r), byte(g), byte(b)};
  }

  void raster(RenderBuffers& out, const std::array<Index, 3>& t, std::uint8_t label) {
    const Scalar iz0 = screen_(2, t[0]), iz1 = screen_(2, t[1]), iz2 = screen_(2, t[2]);
    if (!(iz0 > Scalar(0)) || !(iz1 > Scalar(0)) || !(iz2 > Scalar(0))) return;
    const Scalar x0 = screen_(0, t[0]), y0 = screen_(1, t[0]);
    const Scalar x1 = screen_(0, t[1]), y1 = screen_(1, t[1]);
    const Scalar x2 = screen_(0, t[2]), y2 = screen_(1, t[2]);
    const Scalar area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    if (!(std::abs(area) > Scalar(1e-12))) return;
    const int w = static_cast<int>(out.depth.cols()), h = static_cast<int>(out.depth.rows());
    const int xmin = std::max(0, static_cast<int>(std::ceil(std::min({x0, x1, x2}))));
    const int xmax = std::min(w - 1, static_cast<int>(std::floor(std::max({x0, x1, x2}))));
    const int ymin = std::max(0, static_cast<int>(std::ceil(std::min({y0, y1, y2}))));
    const int ymax = std::min(h - 1, static_cast<int>(std::floor(std::max({y0, y1, y2}))));
    if (xmin > xmax || ymin > ymax) return;
    const Scalar inv = Scalar(1) / area;
    // barycentric b1, b2 are affine in (x, y): b = b(xmin, y) + dx * db/dx
    const Scalar db1dx = (y2 - y0) * inv, db1dy = -(x2 - x0) * inv;
    const Scalar db2dx = -(y1 - y0) * inv, db2dy = (x1 - x0) * inv;
    const Vec3<Scalar> c0 = shade_.col(t[0]), c1 = shade_.col(t[1]), c2 = shade_.col(t[2]);
    const Scalar eps = Scalar(-1e-7);
    for (int y = ymin; y <= ymax; ++y) {
      const Scalar dy = Scalar(y) - y0, dx0 = Scalar(xmin) - x0;
      Scalar b1 = db1dx * dx0 + db1dy * dy;
      Scalar b2 = db2dx * dx0 + db2dy * dy;
      float* drow = out.depth.data() + static_cast<Index>(y) * out.depth.cols();
      for (int x = xmin; x <= xmax; ++x, b1 += db1dx, b2 += db2dx) {
        const Scalar b0 = Scalar(1) - b1 - b2;
        if (b0 < eps || b1 < eps || b2 < eps) continue;
        const Scalar iz = b0 * iz0 + b1 * iz1 + b2 * iz2;
        const float z = static_cast<float>(Scalar(1) / iz);
        if (!(z < drow[x])) continue;
        drow[x] = z;
        out.label(x, y) = label;
        const Vec3<Scalar> c = b0 * c0 + b1 * c1 + b2 * c2;
        std::uint8_t* px = &out.color(x, y);
        px[0] = static_cast<std::uint8_t>(std::clamp(c.x(), Scalar(0), Scalar(255)));
        px[1] = static_cast<std::uint8_t>(std::clamp(c.y(), Scalar(0), Scalar(255)));
        px[2] = static_cast<std::uint8_t>(std::clamp(c.z(), Scalar(0), Scalar(255)));
      }
    }
  }

  Camera<Scalar> camera_;
  TableSettings<Scalar> table_;
  DepthImage table_depth_;
  ColorImage table_color_;
  LabelImage table_label_;
  Points3<Scalar> normals_, screen_, shade_;
};

}  // namespace abcm::sim
