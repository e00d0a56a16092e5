// SPDX-License-Identifier: BSD-3-Clause
/// @file svg.hpp
/// @brief A minimal SVG writer: lines, polylines, polygons, circles, rectangles, text,
/// embedded PNG images, and simple line plots with axes, ticks and a legend.
///
/// Coordinates are SVG user units (pixels), x to the right, y down, as in an
/// image. Numbers are written locale-independently. Text is XML-escaped.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../core/config.hpp"
#include "error.hpp"
#include "png.hpp"

namespace abcm {
namespace io {

/// @brief Stroke and fill of an SVG shape. Colours are any SVG colour ("red", "#1f77b4").
struct SvgStyle {
  std::string stroke = "black";  ///< outline colour ("none" for no outline)
  double stroke_width = 1.0;     ///< outline width in pixels
  std::string fill = "none";     ///< fill colour ("none" for no fill)
  double opacity = 1.0;          ///< 0 transparent .. 1 opaque
  std::string dash;              ///< stroke-dasharray, e.g. "4 2" ("" = solid)
};

/// @brief Font size, colour and anchoring of SVG text.
struct SvgTextStyle {
  double size = 12.0;            ///< font size in pixels
  std::string fill = "black";    ///< text colour
  std::string anchor = "start";  ///< "start", "middle" or "end"
  double rotate = 0.0;           ///< rotation in degrees about the anchor point
};

namespace detail {

/// Locale-independent number with up to 6 significant digits.
inline std::string svg_number(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("abcm::io::Svg: non-finite coordinate");
  if (std::abs(v) < 1e-9) v = 0.0;
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

/// XML-escapes text and attribute values.
inline std::string svg_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n')
          break;  // invalid in XML
        out += c;
    }
  }
  return out;
}

inline std::string base64(const std::vector<std::uint8_t>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t a = in[i], b = i + 1 < in.size() ? in[i + 1] : 0u,
                        c = i + 2 < in.size() ? in[i + 2] : 0u;
    const std::uint32_t v = (a << 16) | (b << 8) | c;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? t[v & 63] : '=';
  }
  return out;
}

}  // namespace detail

/// @brief An SVG document built shape by shape; str() or save() writes it.
class Svg {
 public:
  /// @brief An empty picture of `width x height` pixels with an optional background colour.
  /// @throws std::invalid_argument for a non-positive or non-finite size.
  Svg(double width, double height, const std::string& background = "")
      : width_(width), height_(height) {
    if (!(width > 0 && height > 0 && std::isfinite(width) && std::isfinite(height)))
      throw std::invalid_argument("abcm::io::Svg: size must be positive and finite");
    if (!background.empty()) {
      SvgStyle s;
      s.stroke = "none";
      s.fill = background;
      rect(0, 0, width, height, s);
    }
  }

  /// Width in pixels.
  double width() const { return width_; }
  /// Height in pixels.
  double height() const { return height_; }

  /// @brief A straight line. @throws std::invalid_argument for non-finite coordinates.
  Svg& line(double x0, double y0, double x1, double y1, const SvgStyle& style = {}) {
    body_ += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(x1) + "\" y2=\"" +
             num(y1) + "\"" + attributes(style) + "/>\n";
    return *this;
  }

  /// @brief An open polyline through the columns of a 2 x N matrix (x row 0, y row 1).
  /// Non-finite points split it into separate pieces (gaps), as for missing samples.
  template <class Derived>
  Svg& polyline(const Eigen::MatrixBase<Derived>& points, const SvgStyle& style = {}) {
    return path_pieces(points, style, false);
  }

  /// @brief A closed polygon through the columns of a 2 x N matrix.
  /// @throws std::invalid_argument if a point is not finite.
  template <class Derived>
  Svg& polygon(const Eigen::MatrixBase<Derived>& points, const SvgStyle& style = {}) {
    return path_pieces(points, style, true);
  }

  /// @brief A circle. @throws std::invalid_argument for non-finite values or a negative radius.
  Svg& circle(double cx, double cy, double r, const SvgStyle& style = {}) {
    if (!(r >= 0)) throw std::invalid_argument("abcm::io::Svg::circle: negative radius");
    body_ += "<circle cx=\"" + num(cx) + "\" cy=\"" + num(cy) + "\" r=\"" + num(r) + "\"" +
             attributes(style) + "/>\n";
    return *this;
  }

  /// @brief An axis-aligned rectangle with top-left corner (x, y).
  /// @throws std::invalid_argument for non-finite values or a negative size.
  Svg& rect(double x, double y, double w, double h, const SvgStyle& style = {}) {
    if (!(w >= 0 && h >= 0)) throw std::invalid_argument("abcm::io::Svg::rect: negative size");
    body_ += "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" +
             num(h) + "\"" + attributes(style) + "/>\n";
    return *this;
  }

  /// @brief Text at (x, y) (the baseline's anchor point); XML special characters are escaped.
  Svg& text(double x, double y, const std::string& content, const SvgTextStyle& style = {}) {
    body_ += "<text x=\"" + num(x) + "\" y=\"" + num(y) +
             "\" font-family=\"sans-serif\" font-size=\"" + num(style.size) + "\" fill=\"" +
             detail::svg_escape(style.fill) + "\" text-anchor=\"" +
             detail::svg_escape(style.anchor) + "\"";
    if (style.rotate != 0.0)
      body_ += " transform=\"rotate(" + num(style.rotate) + " " + num(x) + " " + num(y) + ")\"";
    body_ += ">" + detail::svg_escape(content) + "</text>\n";
    return *this;
  }

  /// @brief An 8-bit image (e.g. a camera frame) embedded as a PNG, stretched to w x h at (x, y).
  /// @throws IoError for an inconsistent image.
  Svg& image(double x, double y, double w, double h, const Image8& img) {
    const std::string data = detail::base64(encode_png(img));
    body_ += "<image x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" +
             num(h) + "\" preserveAspectRatio=\"none\" href=\"data:image/png;base64," + data +
             "\"/>\n";
    return *this;
  }

  /// The document text.
  std::string str() const {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
           "width=\"" +
           num(width_) + "\" height=\"" + num(height_) + "\" viewBox=\"0 0 " + num(width_) + " " +
           num(height_) + "\">\n" + body_ + "</svg>\n";
  }

  /// @brief Writes the document. @throws IoError naming the file on failure.
  void save(const std::string& path) const {
    const std::string s = str();
    detail::write_file_bytes(path, s.data(), s.size());
  }

 private:
  static std::string num(double v) { return detail::svg_number(v); }

  static std::string attributes(const SvgStyle& s) {
    std::string a = " stroke=\"" + detail::svg_escape(s.stroke) + "\" stroke-width=\"" +
                    num(s.stroke_width) + "\" fill=\"" + detail::svg_escape(s.fill) + "\"";
    if (s.opacity < 1.0) a += " opacity=\"" + num(std::max(0.0, s.opacity)) + "\"";
    if (!s.dash.empty()) a += " stroke-dasharray=\"" + detail::svg_escape(s.dash) + "\"";
    if (s.fill == "none") a += " stroke-linejoin=\"round\"";
    return a;
  }

  template <class Derived>
  Svg& path_pieces(const Eigen::MatrixBase<Derived>& p, const SvgStyle& style, bool closed) {
    if (p.rows() != 2) throw std::invalid_argument("abcm::io::Svg: points must be a 2 x N matrix");
    std::string pts;
    Index n = 0;
    auto flush = [&]() {
      if (n >= 2 || (closed && n >= 1))
        body_ += std::string(closed ? "<polygon" : "<polyline") + " points=\"" + pts + "\"" +
                 attributes(style) + "/>\n";
      pts.clear();
      n = 0;
    };
    for (Index i = 0; i < p.cols(); ++i) {
      const double x = double(p(0, i)), y = double(p(1, i));
      if (!std::isfinite(x) || !std::isfinite(y)) {
        if (closed) throw std::invalid_argument("abcm::io::Svg::polygon: non-finite point");
        flush();
        continue;
      }
      if (n > 0) pts += ' ';
      pts += num(x) + "," + num(y);
      ++n;
    }
    flush();
    return *this;
  }

  double width_, height_;
  std::string body_;
};

/// @brief One curve of a line plot.
struct PlotSeries {
  std::string label;      ///< legend text ("" = not in the legend)
  std::vector<double> x;  ///< abscissae
  std::vector<double> y;  ///< ordinates (same length; non-finite values leave gaps)
  std::string colour;     ///< "" = from the default palette
  bool markers = false;   ///< draw a small circle at every sample
};

/// @brief Layout of a line plot.
struct PlotOptions {
  double width = 640;                                       ///< picture width in pixels
  double height = 400;                                      ///< picture height in pixels
  std::string title;                                        ///< above the plot
  std::string x_label;                                      ///< below the x axis
  std::string y_label;                                      ///< left of the y axis, rotated
  double x_min = std::numeric_limits<double>::quiet_NaN();  ///< NaN: from the data
  double x_max = std::numeric_limits<double>::quiet_NaN();  ///< NaN: from the data
  double y_min = std::numeric_limits<double>::quiet_NaN();  ///< NaN: from the data
  double y_max = std::numeric_limits<double>::quiet_NaN();  ///< NaN: from the data
  /// Horizontal reference lines (e.g. a threshold such as S = 0.5), dashed.
  std::vector<double> y_lines;
};

/// @brief The axes of a line plot: data ranges, tick values and the mapping to pixels.
struct PlotFrame {
  double x0 = 0;                ///< smallest x shown (data units)
  double x1 = 1;                ///< largest x shown (data units)
  double y0 = 0;                ///< smallest y shown (data units)
  double y1 = 1;                ///< largest y shown (data units)
  double left = 0;              ///< left edge of the plot area (pixels)
  double right = 1;             ///< right edge of the plot area (pixels)
  double top = 0;               ///< top edge of the plot area (pixels)
  double bottom = 1;            ///< bottom edge of the plot area (pixels)
  std::vector<double> x_ticks;  ///< x tick values (data units)
  std::vector<double> y_ticks;  ///< y tick values (data units)
  /// Pixel x of data x.
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (right - left); }
  /// Pixel y of data y (up in data is up in the picture).
  double py(double y) const { return bottom - (y - y0) / (y1 - y0) * (bottom - top); }
};

namespace detail {

/// "Nice" ticks (1, 2 or 5 times a power of ten) covering [lo, hi]; widens the range to them.
inline std::vector<double> nice_ticks(double& lo, double& hi, int target = 6) {
  if (!(hi > lo)) {
    const double pad = std::abs(lo) > 0 ? std::abs(lo) * 0.1 : 1.0;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / std::max(1, target - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0) * mag;
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
  std::vector<double> t;
  for (int k = 0;; ++k) {
    const double v = lo + k * step;
    if (v > hi + step * 1e-6 || k > 1000) break;
    t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return t;
}

}  // namespace detail

/// @brief Axes, ticks and mapping of a line plot of `series` (what line_plot() draws).
/// @throws std::invalid_argument if a series has x and y of different lengths.
inline PlotFrame plot_frame(const std::vector<PlotSeries>& series, const PlotOptions& opt = {}) {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("abcm::io::line_plot: series '" + s.label +
                                  "' has x and y of different lengths");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  for (const double y : opt.y_lines)
    if (std::isfinite(y)) {
      ylo = std::min(ylo, y);
      yhi = std::max(yhi, y);
    }
  if (!(xlo <= xhi)) {
    xlo = 0;
    xhi = 1;
  }
  if (!(ylo <= yhi)) {
    ylo = 0;
    yhi = 1;
  }
  if (std::isfinite(opt.x_min)) xlo = opt.x_min;
  if (std::isfinite(opt.x_max)) xhi = opt.x_max;
  if (std::isfinite(opt.y_min)) ylo = opt.y_min;
  if (std::isfinite(opt.y_max)) yhi = opt.y_max;
  PlotFrame f;
  f.x_ticks = detail::nice_ticks(xlo, xhi);
  f.y_ticks = detail::nice_ticks(ylo, yhi);
  f.x0 = xlo;
  f.x1 = xhi;
  f.y0 = ylo;
  f.y1 = yhi;
  f.left = 70;
  f.right = std::max(f.left + 10, opt.width - 20);
  f.top = opt.title.empty() ? 20 : 40;
  f.bottom = std::max(f.top + 10, opt.height - 50);
  return f;
}

/// @brief A line plot: frame, axes with "nice" ticks and labels, one polyline per series
/// (gaps at non-finite samples), dashed reference lines, a legend and a title.
/// @throws std::invalid_argument if a series has x and y of different lengths.
inline Svg line_plot(const std::vector<PlotSeries>& series, const PlotOptions& opt = {}) {
  static const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                  "#9467bd", "#8c564b", "#e377c2"};
  const PlotFrame f = plot_frame(series, opt);
  Svg svg(opt.width, opt.height, "white");
  SvgStyle grid;
  grid.stroke = "#dddddd";
  SvgTextStyle tick_text;
  tick_text.size = 11;
  tick_text.anchor = "middle";
  auto label = [](double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 4);
    return std::string(buf, r.ptr);
  };
  for (const double t : f.x_ticks) {
    svg.line(f.px(t), f.top, f.px(t), f.bottom, grid);
    svg.text(f.px(t), f.bottom + 16, label(t), tick_text);
  }
  tick_text.anchor = "end";
  for (const double t : f.y_ticks) {
    svg.line(f.left, f.py(t), f.right, f.py(t), grid);
    svg.text(f.left - 6, f.py(t) + 4, label(t), tick_text);
  }
  SvgStyle axis;
  axis.stroke_width = 1.2;
  svg.rect(f.left, f.top, f.right - f.left, f.bottom - f.top, axis);
  SvgStyle ref;
  ref.stroke = "#555555";
  ref.dash = "6 4";
  for (const double y : opt.y_lines)
    if (std::isfinite(y)) svg.line(f.left, f.py(y), f.right, f.py(y), ref);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    SvgStyle st;
    st.stroke = s.colour.empty() ? palette[k % 7] : s.colour;
    st.stroke_width = 1.5;
    Eigen::Matrix2Xd p(2, Index(s.x.size()));
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
      p(0, Index(i)) = ok ? f.px(s.x[i]) : std::numeric_limits<double>::quiet_NaN();
      p(1, Index(i)) = ok ? f.py(s.y[i]) : std::numeric_limits<double>::quiet_NaN();
    }
    svg.polyline(p, st);
    if (s.markers) {
      SvgStyle m = st;
      m.fill = st.stroke;
      for (Index i = 0; i < p.cols(); ++i)
        if (std::isfinite(p(0, i))) svg.circle(p(0, i), p(1, i), 2.5, m);
    }
  }
  // Legend, top right inside the plot area, on a translucent white box.
  std::size_t labelled = 0, longest = 0;
  for (const PlotSeries& s : series)
    if (!s.label.empty()) {
      ++labelled;
      longest = std::max(longest, s.label.size());
    }
  if (labelled > 0) {
    SvgStyle box;
    box.stroke = "#999999";
    box.fill = "white";
    box.opacity = 0.85;
    const double w = 44 + 7.0 * double(longest);
    svg.rect(f.right - w - 4, f.top + 4, w, 16.0 * double(labelled) + 6, box);
  }
  double ly = f.top + 16;
  SvgTextStyle legend_text;
  legend_text.size = 12;
  legend_text.anchor = "end";
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (series[k].label.empty()) continue;
    SvgStyle st;
    st.stroke = series[k].colour.empty() ? palette[k % 7] : series[k].colour;
    st.stroke_width = 2.5;
    svg.line(f.right - 30, ly - 4, f.right - 10, ly - 4, st);
    svg.text(f.right - 36, ly, series[k].label, legend_text);
    ly += 16;
  }
  SvgTextStyle t;
  t.anchor = "middle";
  if (!opt.title.empty()) {
    t.size = 15;
    svg.text(0.5 * (f.left + f.right), 24, opt.title, t);
  }
  t.size = 13;
  if (!opt.x_label.empty()) svg.text(0.5 * (f.left + f.right), opt.height - 12, opt.x_label, t);
  if (!opt.y_label.empty()) {
    t.rotate = -90;
    svg.text(18, 0.5 * (f.top + f.bottom), opt.y_label, t);
  }
  return svg;
}

}  // namespace io
}  // namespace abcm
