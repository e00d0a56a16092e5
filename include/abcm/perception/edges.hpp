// SPDX-License-Identifier: BSD-3-Clause
/// @file edges.hpp
/// @brief Per-pixel normals and 3D edge points of organized clouds: the
/// normal-angle-difference detector of Ueckermann et al. used in Sec. VII, with
/// depth-discontinuity edges, a second parameter set near the table plane and a
/// region-of-interest mode.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "../core/geometry/polygon.hpp"
#include "detail/edge_kernels.hpp"
#include "detail/worker.hpp"
#include "organized_cloud.hpp"

namespace abcm::perception {

/// Bits of an edge label (EdgeDetector::label()).
enum EdgeLabel : std::uint8_t {
  kNoEdge = 0,        ///< not an edge (or no data)
  kNormalEdge = 1,    ///< normal-angle difference above the threshold (a crease or rim)
  kDepthEdge = 2,     ///< occluding side of a depth discontinuity (or of missing depth)
  kHasNormal = 4,     ///< the pixel has a valid normal
  kNearTable = 8,     ///< the pixel used the near-table parameter set
  kContourEdge = 16,  ///< garment side of the outline of a flat garment (height above the table)
};

/// @brief One parameter set of the edge detector; every length in metres, so the same
/// values work at any distance from the camera (pixel steps follow from depth and focal length).
template <class Scalar>
struct EdgeParameters {
  /// Half baseline of the neighbour differences whose cross product is the normal.
  Scalar normal_radius = Scalar(0.012);
  /// Distance of the neighbours whose normals are compared with the pixel's.
  Scalar edge_radius = Scalar(0.012);
  /// Normal-angle difference (radians) above which a pixel is a normal edge.
  Scalar max_angle = Scalar(0.45);
  /// Depth jump (m) at depth z = 0 that makes a depth discontinuity...
  Scalar depth_jump = Scalar(0.012);
  /// ...plus this times z^2 (Kinect noise grows with the square of the depth).
  Scalar depth_jump_quadratic = Scalar(0.01);
  /// Pixels next to missing depth count as depth edges (silhouettes often lose depth).
  bool missing_is_edge = true;
  bool normal_edges = true;  ///< detect normal-angle edges
  bool depth_edges = true;   ///< detect depth-discontinuity edges
  /// Contour edges (used only near the table, 0 = off): a pixel at least this high above
  /// the table plane with a 4-neighbour below that height is on the outline of the cloth
  /// lying there. A flat garment's rim is a step of a few millimetres; normal-angle
  /// differences find it twice, `edge_radius` to either side of the step (table side and
  /// cloth side), which pulls the two layers of a flat opening apart. The contour lies on
  /// the step itself.
  Scalar contour_height = Scalar(0);

  /// Parameters for the weak edges of a garment lying flat on the table (Sec. VII):
  /// a smaller angle threshold and depth jump.
  static EdgeParameters near_table() {
    EdgeParameters p;
    p.max_angle = Scalar(0.2);
    p.depth_jump = Scalar(0.003);
    p.depth_jump_quadratic = Scalar(0.002);
    p.normal_edges = false;  // the contour replaces the two straddling normal edges
    p.contour_height = Scalar(0.0025);
    return p;
  }
};

/// @brief Settings of an EdgeDetector.
template <class Scalar>
struct EdgeDetectorSettings {
  EdgeParameters<Scalar> general;  ///< away from the table
  EdgeParameters<Scalar> near_table = EdgeParameters<Scalar>::near_table();  ///< near the table
  bool use_table = false;  ///< apply `near_table` within `table_band` of `table`
  /// Table plane in the camera frame (the detector orients its normal toward the camera).
  Plane<Scalar> table{Vec3<Scalar>::Zero(), Vec3<Scalar>::UnitZ(), Scalar(0)};
  Scalar table_band = Scalar(0.03);  ///< distance (m) to the table below which `near_table` applies
  int max_step = 8;                  ///< largest pixel step of any neighbourhood
  /// Half width (pixels) of the depth-aware box filter applied to depth before normals
  /// (points move along their rays; neighbours across a depth jump are ignored); 0 = off.
  int smoothing = 2;
  /// Thin normal edges to one pixel: keep a pixel only where the normal angle is a local
  /// maximum across the edge (non-maximum suppression).
  bool thin_edges = true;
  /// edge_point() of a contour edge lies on the step of the outline, not at the centre of
  /// the last pixel of the cloth (half a pixel inside it).
  bool subpixel_contour = true;
  /// With `subpixel_contour`: edge_point() of a contour edge takes the height of the cloth
  /// two pixels inside the outline, raised by at most this (m; 0 = the pixel's own height).
  /// The depth smoothing blends the outline's last pixels with the table: the top layer of a
  /// flat leg was seen 1 mm low. The bound keeps a fold rising behind the outline from
  /// lifting it (2.5 mm: the waist of `dress` was then seen lifted too early and opened late).
  Scalar contour_max_raise = Scalar(0.0015);
  int threads = 1;  ///< 1 or 2 (a persistent helper thread)
};

/// @brief An axis-aligned pixel rectangle [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0;  ///< first column
  int y0 = 0;  ///< first row
  int x1 = 0;  ///< one past the last column
  int y1 = 0;  ///< one past the last row
  /// Empty when it has no pixel.
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

/// @brief Normals and edge points of organized clouds, with buffers kept between frames
/// (no allocation once a frame of the largest size has been seen).
///
/// A pixel's normal is the cross product of the differences of its horizontal and
/// vertical neighbours at `normal_radius` (converted to pixels with its depth and the
/// focal length; one-sided where a neighbour is missing or across a depth jump),
/// oriented toward the camera. A pixel is a *normal edge* when the angle between its
/// normal and the normal of a neighbour at `edge_radius` (left, right, up or down) exceeds
/// `max_angle` (Ueckermann et al.) and, with `thin_edges`, is a local maximum across the
/// edge; and a *depth edge* when a neighbour is
/// farther by more than \f$ j_0 + j_2 z^2 \f$ (the occluding side of a discontinuity) or has no
/// depth. Pixels within `table_band` of the table plane use the second parameter set.
///
/// Each pass runs over rows in branch-free kernels (detail/edge_kernels.hpp) that the
/// compiler vectorises; with `threads = 2` the rows are shared in chunks with one
/// persistent helper thread. Results do not depend on the number of threads or on the
/// rectangles a pixel's neighbourhood lies in.
template <class Scalar_>
class EdgeDetector {
 public:
  using Scalar = Scalar_;  ///< the scalar type of the points and the table plane
  /// @brief Precision of the per-pixel work: single precision also for `Scalar = double`
  /// (depth sensors resolve about a millimetre, float better than a micrometre at 10 m);
  /// half the memory traffic and twice the SIMD lanes. Points and normals are returned as
  /// Scalar.
  using Real = std::conditional_t<std::is_same_v<Scalar, double>, float, Scalar>;

  /// @throws std::invalid_argument for non-positive radii or thresholds.
  explicit EdgeDetector(const EdgeDetectorSettings<Scalar>& settings = {}) {
    set_settings(settings);
  }

  /// Replaces the settings. @throws std::invalid_argument for bad values.
  void set_settings(const EdgeDetectorSettings<Scalar>& s) {
    for (const auto* p : {&s.general, &s.near_table})
      if (!(p->normal_radius > Scalar(0)) || !(p->edge_radius > Scalar(0)) ||
          !(p->max_angle > Scalar(0)) || !(p->depth_jump > Scalar(0)) ||
          !(p->depth_jump_quadratic >= Scalar(0)) || !(p->contour_height >= Scalar(0)))
        throw std::invalid_argument(
            "abcm::perception::EdgeDetector: radii and thresholds must be > 0");
    if (s.max_step < 2 || s.max_step > 64 || s.threads < 1 || !(s.table_band >= Scalar(0)) ||
        s.smoothing < 0 || s.smoothing > 16 || !(s.contour_max_raise >= Scalar(0)))
      throw std::invalid_argument(
          "abcm::perception::EdgeDetector: max_step in [2,64], smoothing in [0,16], threads >= "
          "1, contour_max_raise >= 0");
    settings_ = s;
    // heights are measured toward the camera (the origin), whichever way the normal was given
    const Vec3<Scalar>& n = s.table.normal;
    if (n.dot(-s.table.point) < Scalar(0)) settings_.table.normal = -n;
    const EdgeParameters<Scalar>* sets[2] = {&s.general, &s.near_table};
    for (int k = 0; k < 2; ++k) {
      const EdgeParameters<Scalar>& p = *sets[k];
      EdgeParameters<Real>& r = real_[k];
      r.normal_radius = Real(p.normal_radius);
      r.edge_radius = Real(p.edge_radius);
      r.max_angle = Real(p.max_angle);
      r.depth_jump = Real(p.depth_jump);
      r.depth_jump_quadratic = Real(p.depth_jump_quadratic);
      r.missing_is_edge = p.missing_is_edge;
      r.normal_edges = p.normal_edges;
      r.depth_edges = p.depth_edges;
      r.contour_height = Real(p.contour_height);
      cos_max_[k] = Real(std::cos(p.max_angle));
    }
    for (int k = 0; k < 3; ++k) {
      table_normal_[k] = Real(settings_.table.normal(k));
      table_point_[k] = Real(settings_.table.point(k));
    }
    table_band_ = Real(s.table_band);
    if (s.threads > 1 && !worker_) worker_ = std::make_unique<detail::WorkerPair>();
  }
  /// The current settings.
  const EdgeDetectorSettings<Scalar>& settings() const { return settings_; }

  /// @brief Computes normals and edges over the whole frame.
  /// @param cloud any organized cloud (OrganizedCloud, DepthImageCloud, ...).
  /// @param intrinsics the camera (its focal length converts metric radii to pixels).
  template <class Cloud>
  void detect(const Cloud& cloud, const PinholeIntrinsics<Scalar>& intrinsics) {
    static_assert(check_cloud<Cloud>());
    PixelRect all{0, 0, int(cloud_width(cloud)), int(cloud_height(cloud))};
    detect(cloud, intrinsics, &all, 1);
  }

  /// @brief Region-of-interest mode: computes normals and edges only inside `rects`
  /// (plus the margin their neighbourhoods need). Edge pixels are listed per rectangle;
  /// labels, points and normals are defined only inside the rectangles of this frame.
  template <class Cloud>
  void detect(const Cloud& cloud, const PinholeIntrinsics<Scalar>& intrinsics,
              const PixelRect* rects, std::size_t count) {
    static_assert(check_cloud<Cloud>());
    if (!(intrinsics.fx > Scalar(0)) || !(intrinsics.fy > Scalar(0)))
      throw std::invalid_argument(
          "abcm::perception::EdgeDetector::detect: focal lengths must be > 0");
    resize(cloud_width(cloud), cloud_height(cloud));
    focal_ = Real(Scalar(0.5) * (intrinsics.fx + intrinsics.fy));
    inv_focal_ = Real(1) / focal_;
    rect_count_ = 0;
    edge_count_ = 0;
    if (rects_.size() < count) rects_.resize(count);
    if (offsets_.size() < count + 1) offsets_.resize(count + 1);
    offsets_[0] = 0;
    const int m1 = settings_.max_step, m2 = 2 * settings_.max_step + 2, sm = settings_.smoothing;
    const std::size_t ring = std::size_t(2 * sm + 1) * std::size_t(width_);
    for (auto& s : scratch_)
      s.fit(ring, std::size_t(width_));
    for (std::size_t r = 0; r < count; ++r) {
      const PixelRect e = clip(rects[r], 0);
      rects_[r] = e;
      if (!e.empty()) {
        const std::size_t area = std::size_t(e.x1 - e.x0) * std::size_t(e.y1 - e.y0);
        if (edges_.size() < edge_count_ + area) edges_.resize(edge_count_ + area);
        // margins: each pass computes what the next one reads around the rectangle
        const PixelRect fetch = clip(rects[r], m2 + 2 * sm), sums = clip(rects[r], m2 + sm),
                        smooth = clip(rects[r], m2), normals = clip(rects[r], m1 + 1);
        parallel_rows(smooth, [&](int part, int y0, int y1) {
          smooth_rows(cloud, scratch_[part], y0, y1, fetch, sums, smooth);
        });
        parallel_rows(normals, [&](int part, int y0, int y1) {
          normal_rows(scratch_[part], y0, y1, normals.x0, normals.x1);
        });
        edge_rows(rects[r]);
      }
      offsets_[r + 1] = edge_count_;
    }
    rect_count_ = count;
  }

  Index width() const { return width_; }    ///< width of the last frame
  Index height() const { return height_; }  ///< height of the last frame

  /// Number of edge pixels found (all rectangles) in the last frame.
  std::size_t edge_count() const { return edge_count_; }
  /// Number of edge pixels in rectangle r of the last frame.
  std::size_t edge_count(std::size_t r) const { return offsets_[r + 1] - offsets_[r]; }
  /// Pixel indices (v * width + u) of the edge pixels in rectangle r.
  const std::int32_t* edges(std::size_t r) const { return edges_.data() + offsets_[r]; }
  /// Pixel indices of all edge pixels of the last frame.
  const std::int32_t* edges() const { return edges_.data(); }

  /// Label bits (EdgeLabel) of pixel index i.
  std::uint8_t label(Index i) const { return labels_[std::size_t(i)]; }
  /// Point of pixel index i after depth smoothing (NaN when missing).
  Vec3<Scalar> point(Index i) const {
    const std::size_t k = padded(i);
    return Vec3<Scalar>(Scalar(x_[k]), Scalar(y_[k]), Scalar(z_[k]));
  }
  /// @brief The position of the edge at edge pixel i: point(i), except for a contour edge
  /// (kContourEdge, with `subpixel_contour`), where it is moved half way toward its
  /// 4-neighbours below the contour height, along the table plane, and given the height of
  /// the cloth two pixels inside the outline (raised by at most `contour_max_raise`).
  ///
  /// The last pixel of the cloth lies on average half a pixel inside the step of its
  /// outline (0.9 mm at 1 m with a Kinect): point(i) alone puts the rim of a flat opening
  /// that far inside the garment in every frame. The step lies between the pixel and its
  /// neighbours beyond it.
  Vec3<Scalar> edge_point(Index i) const {
    const std::size_t k = padded(i);
    Eigen::Matrix<Real, 3, 1> p(x_[k], y_[k], z_[k]);
    if (!settings_.subpixel_contour || !(labels_[std::size_t(i)] & kContourEdge) || !p.allFinite())
      return p.template cast<Scalar>();
    Eigen::Matrix<Real, 3, 1> step = Eigen::Matrix<Real, 3, 1>::Zero();
    int count = 0, du = 0, dv = 0;
    const std::ptrdiff_t offsets[4] = {-1, 1, -padded_width_, padded_width_};
    const int pu[4] = {-1, 1, 0, 0}, pv[4] = {0, 0, -1, 1};
    for (int a = 0; a < 4; ++a) {
      const std::size_t j = std::size_t(std::ptrdiff_t(k) + offsets[a]);
      if (!(table_[j] & detail::kTableBelow)) continue;
      const Eigen::Matrix<Real, 3, 1> q(x_[j], y_[j], z_[j]);
      if (!q.allFinite()) continue;
      step += q - p;
      du += pu[a];
      dv += pv[a];
      ++count;
    }
    if (count == 0) return p.template cast<Scalar>();
    const Eigen::Map<const Eigen::Matrix<Real, 3, 1>> n(table_normal_), o(table_point_);
    step /= Real(count);
    step -= n * n.dot(step);  // along the table: the cloth's height is kept
    Eigen::Matrix<Real, 3, 1> e = p + Real(0.5) * step;
    // the height: that of the cloth 2 pixels inside (the box filter of the depth blends the
    // outline's last pixels with the table), raised by at most contour_max_raise
    const int u = int(i % Index(width_)), v = int(i / Index(width_));
    const int ui = u - 2 * (du > 0) + 2 * (du < 0), vi = v - 2 * (dv > 0) + 2 * (dv < 0);
    const Real max_raise = Real(settings_.contour_max_raise);
    if (max_raise > Real(0) && (du != 0 || dv != 0) && ui >= 0 && vi >= 0 && ui < int(width_) &&
        vi < int(height_)) {
      const std::size_t j = padded(ui, vi);
      const Eigen::Matrix<Real, 3, 1> q(x_[j], y_[j], z_[j]);
      const Real raise = n.dot(q - o) - n.dot(p - o);
      if (q.allFinite() && raise > Real(0)) e += n * std::min(raise, max_raise);
    }
    return e.template cast<Scalar>();
  }
  /// Unit normal of pixel index i, oriented toward the camera (NaN when undefined).
  Vec3<Scalar> normal(Index i) const {
    const std::size_t k = padded(i);
    return Vec3<Scalar>(Scalar(nx_[k]), Scalar(ny_[k]), Scalar(nz_[k]));
  }
  /// Number of pixels with a valid normal inside the rectangles of the last frame.
  std::size_t normal_count() const {
    std::size_t n = 0;
    for (std::size_t r = 0; r < rect_count_; ++r) {
      const PixelRect& e = rects_[r];
      for (int y = e.y0; y < e.y1; ++y)
        for (int x = e.x0; x < e.x1; ++x)
          n += (labels_[std::size_t(y * width_ + x)] & kHasNormal) ? 1 : 0;
    }
    return n;
  }

 private:
  static constexpr Real nan() { return std::numeric_limits<Real>::quiet_NaN(); }
  using Mask = typename detail::EdgeKernels<Real>::Mask;
  using Kernels = detail::EdgeKernels<Real>;

  // Buffers of one thread: a ring of the 2 s + 1 fetched rows (and their horizontal sums)
  // that the depth smoothing needs, and temporaries of one row.
  struct Scratch {
    std::vector<Real> rx, ry, rz, hs, hc;
    std::vector<Real> r0, r1, r2;
    std::vector<std::int32_t> steps;
    std::vector<std::uint8_t> flags;
    std::vector<Mask> m0, m1, m2;
    void fit(std::size_t ring, std::size_t w) {
      for (auto* b : {&rx, &ry, &rz, &hs, &hc})
        if (b->size() < ring) b->resize(ring, nan());
      for (auto* b : {&r0, &r1, &r2})
        if (b->size() < w) b->resize(w, Real(0));
      if (steps.size() < w) steps.resize(w, 1);
      if (flags.size() < w) flags.resize(w, 0);
      for (auto* b : {&m0, &m1, &m2})
        if (b->size() < w) b->resize(w, 0);
    }
  };

  // Buffers for a w x h frame. Points, normals and table bits have a border of `max_step`
  // pixels of depth -infinity, which every test treats as outside the image (no
  // difference, no depth edge, no score there), so that no neighbourhood needs a bounds
  // check.
  void resize(Index w, Index h) {
    const int pad = settings_.max_step;
    if (w == width_ && h == height_ && pad == pad_) return;
    width_ = w;
    height_ = h;
    pad_ = pad;
    padded_width_ = std::ptrdiff_t(w) + 2 * pad;
    const std::size_t n = std::size_t(w * h),
                      np = std::size_t(padded_width_) * std::size_t(h + 2 * pad);
    for (auto* b : {&x_, &y_, &z_, &nx_, &ny_, &nz_})
      b->assign(np, nan());
    table_.assign(np, 0);
    for (std::size_t i = 0; i < np; ++i) {
      const std::ptrdiff_t u = std::ptrdiff_t(i) % padded_width_ - pad,
                           v = std::ptrdiff_t(i) / padded_width_ - pad;
      if (u < 0 || v < 0 || u >= w || v >= h) z_[i] = -std::numeric_limits<Real>::infinity();
    }
    labels_.assign(n, 0);
    axis_.assign(n, 0);
    score_.assign(n, Real(1));
    edges_.resize(n);
    chunk_edges_.resize(n);
    chunk_counts_.resize(std::size_t(h));
  }

  // Index of pixel (x, y) in the padded buffers.
  std::size_t padded(int x, int y) const {
    return std::size_t((std::ptrdiff_t(y) + pad_) * padded_width_ + x + pad_);
  }
  std::size_t padded(Index i) const { return padded(int(i % width_), int(i / width_)); }

  PixelRect clip(const PixelRect& r, int margin) const {
    PixelRect c{std::max(0, r.x0 - margin), std::max(0, r.y0 - margin),
                std::min(int(width_), r.x1 + margin), std::min(int(height_), r.y1 + margin)};
    if (c.empty()) c = PixelRect{};
    return c;
  }

  // Large rectangles go to both threads, in chunks of rows.
  bool parallel(const PixelRect& r) const {
    return worker_ && settings_.threads > 1 && (r.y1 - r.y0) * (r.x1 - r.x0) > 40000;
  }
  static int chunk_rows(int rows) { return std::max(8, (rows + 11) / 12); }

  // f(part, y0, y1) over the rows of r (part: the thread, whose scratch to use).
  template <class F>
  void parallel_rows(const PixelRect& r, F&& f) {
    if (r.empty()) return;
    if (!parallel(r)) {
      f(0, r.y0, r.y1);
      return;
    }
    const int rows = r.y1 - r.y0, size = chunk_rows(rows);
    auto job = [&](int part, int c) {
      const int a = r.y0 + c * size;
      f(part, a, std::min(r.y1, a + size));
    };
    worker_->run(job, (rows + size - 1) / size);
  }

  // Row y of a ring buffer (2 s + 1 rows of the frame width).
  Real* ring(std::vector<Real>& b, int y) const {
    const int rows = 2 * settings_.smoothing + 1;
    return b.data() + std::size_t(y % rows) * std::size_t(width_);
  }

  // Smoothed points of rows [y0, y1) (columns of `out`), fetching the rows they need.
  template <class Cloud>
  void smooth_rows(const Cloud& cloud, Scratch& s, int y0, int y1, const PixelRect& fetch,
                   const PixelRect& sums, const PixelRect& out) {
    const int sm = settings_.smoothing, H = int(height_);
    int next = std::max(0, y0 - sm);
    for (int y = y0; y < y1; ++y) {
      const int lo = std::max(0, y - sm), hi = std::min(H - 1, y + sm);
      for (; next <= hi; ++next)
        fetch_row(cloud, s, next, fetch.x0, fetch.x1, sums.x0, sums.x1);
      smooth_v_row(s, y, lo, hi, out.x0, out.x1);
    }
  }

  // Fetches row y (columns [fx0, fx1)) into the ring, NaN where invalid, and the
  // depth-aware horizontal box sums and counts of columns [hx0, hx1).
  template <class Cloud>
  void fetch_row(const Cloud& cloud, Scratch& s, int y, int fx0, int fx1, int hx0, int hx1) {
    Real *rx = ring(s.rx, y), *ry = ring(s.ry, y), *rz = ring(s.rz, y);
    if constexpr (detail::is_organized_cloud_view<Cloud>::value) {  // strided memory, any scalar
      Kernels::fetch(cloud.data(0, y), std::ptrdiff_t(cloud.point_stride()), rx, ry, rz, fx0, fx1);
    } else {
      for (int x = fx0; x < fx1; ++x) {
        const Eigen::Matrix<Real, 3, 1> q = cloud_point<Real>(cloud, x, y);
        const Real px = Real(q(0)), py = Real(q(1)), pz = Real(q(2));
        const bool ok = std::isfinite(px) && std::isfinite(py) && pz > Real(0) && std::isfinite(pz);
        rx[x] = ok ? px : nan();
        ry[x] = ok ? py : nan();
        rz[x] = ok ? pz : nan();
      }
    }
    const int sm = settings_.smoothing, W = int(width_);
    Real *hs = ring(s.hs, y), *hc = ring(s.hc, y), *lim = s.r0.data();
    const Real j0 = real_[0].depth_jump, j2 = real_[0].depth_jump_quadratic;
    // columns whose whole window is inside the row in one pass (common widths), the rest
    // neighbour by neighbour
    const int ia = std::min(std::max(hx0, sm), hx1), ib = std::max(std::min(hx1, W - sm), ia);
    auto sums = [&](int a, int b) {
      Kernels::start_sums(rz, lim, hs, hc, j0, j2, a, b);
      for (int d = -sm; d <= sm; ++d)
        Kernels::add_row_neighbour(rz, lim, hs, hc, d, std::max(a, -d), std::min(b, W - d));
    };
    switch (sm) {
      case 1:
        Kernels::template box_sums<1>(rz, hs, hc, j0, j2, ia, ib);
        break;
      case 2:
        Kernels::template box_sums<2>(rz, hs, hc, j0, j2, ia, ib);
        break;
      case 3:
        Kernels::template box_sums<3>(rz, hs, hc, j0, j2, ia, ib);
        break;
      default:
        sums(ia, ib);
    }
    sums(hx0, ia);
    sums(ib, hx1);
  }

  // Vertical pass: the smoothed depth of row y, the point moved along its ray to it, and
  // the pixel's position relative to the table.
  void smooth_v_row(Scratch& s, int y, int lo, int hi, int x0, int x1) {
    const Real* zc = ring(s.rz, y);
    Real *lim = s.r0.data(), *sum = s.r1.data(), *cnt = s.r2.data();
    const EdgeParameters<Real>& g = real_[0];
    Kernels::start_sums(zc, lim, sum, cnt, g.depth_jump, g.depth_jump_quadratic, x0, x1);
    for (int j = lo; j <= hi; ++j)
      Kernels::add_rows(ring(s.rz, j), zc, lim, ring(s.hs, j), ring(s.hc, j), sum, cnt, x0, x1);
    const std::size_t base = padded(0, y);
    Real *X = x_.data() + base, *Y = y_.data() + base, *Z = z_.data() + base;
    Kernels::finish_smoothing(ring(s.rx, y), ring(s.ry, y), zc, sum, cnt, X, Y, Z, x0, x1);
    std::uint8_t* T = table_.data() + base;
    if (settings_.use_table) {
      Kernels::table_flags(X, Y, Z, T, table_normal_, table_point_, table_band_,
                           real_[1].contour_height, x0, x1);
    } else {
      std::fill(T + x0, T + x1, std::uint8_t(0));
    }
  }

  // Per pixel of padded row `base` in [x0, x1): the step of `radius` (0 without depth), the
  // depth jump threshold and the depth limit of neighbours at that step, from its
  // parameter set.
  template <class Radius>
  void row_steps(std::size_t base, int x0, int x1, Radius radius, Scratch& s) const {
    const EdgeParameters<Real>&g = real_[0], &n = real_[1];
    typename Kernels::StepParameters sp{};
    sp.rf[0] = radius(g) * focal_;
    sp.rf[1] = radius(n) * focal_;
    sp.j0[0] = g.depth_jump;
    sp.j0[1] = n.depth_jump;
    sp.j2[0] = g.depth_jump_quadratic;
    sp.j2[1] = n.depth_jump_quadratic;
    sp.max_step = Real(settings_.max_step);
    sp.inv_focal = inv_focal_;
    if (settings_.use_table)
      Kernels::template steps<true>(z_.data() + base, table_.data() + base, sp, s.steps.data(),
                                    s.r0.data(), s.r1.data(), x0, x1);
    else
      Kernels::template steps<false>(z_.data() + base, table_.data() + base, sp, s.steps.data(),
                                     s.r0.data(), s.r1.data(), x0, x1);
  }

  // Normals of rows [y0, y1), columns [x0, x1), in runs of pixels with the same step.
  void normal_rows(Scratch& s, int y0, int y1, int x0, int x1) {
    const std::ptrdiff_t w = padded_width_;
    const Real tiny = abcm::detail::tiny_squared_norm<Real>() * Real(1e-6);
    for (int y = y0; y < y1; ++y) {
      const std::size_t base = padded(0, y);
      row_steps(
          base, x0, x1, [](const EdgeParameters<Real>& p) { return p.normal_radius; }, s);
      const Real *X = x_.data() + base, *Y = y_.data() + base, *Z = z_.data() + base;
      Real *NX = nx_.data() + base, *NY = ny_.data() + base, *NZ = nz_.data() + base;
      Real* len = s.r2.data();
      Kernels::for_runs(s.steps.data(), x0, x1, [&](int a, int b, int k) {
        Kernels::normal_run(X, Y, Z, s.r1.data(), NX, NY, NZ, len, std::ptrdiff_t(k),
                            std::ptrdiff_t(k) * w, tiny, a, b);
      });
      Kernels::inverse_sqrt(len, x0, x1);
      Kernels::orient_normals(X, Y, Z, len, NX, NY, NZ, x0, x1);
    }
  }

  // Pass 1 of the edges: depth edges, normal, near-table and contour flags, and the
  // normal-angle score (the smallest cosine between opposite neighbours' normals) with its
  // axis, for rows [y0, y1) and columns [x0, x1).
  void score_rows(Scratch& s, int y0, int y1, int x0, int x1) {
    const std::ptrdiff_t w = padded_width_;
    const EdgeParameters<Real>&g = real_[0], &n = real_[1];
    auto enable = [](const EdgeParameters<Real>& p) {
      return std::uint8_t((p.depth_edges ? detail::kDepthOn : 0) |
                          (p.missing_is_edge ? detail::kMissingOn : 0) |
                          (p.normal_edges ? detail::kNormalOn : 0));
    };
    const std::uint8_t on[2] = {enable(g), std::uint8_t(enable(n) | kNearTable)};
    const std::uint8_t contour = n.contour_height > Real(0) ? kContourEdge : 0;
    for (int y = y0; y < y1; ++y) {
      const std::size_t base = padded(0, y), out = std::size_t(y) * std::size_t(width_);
      row_steps(
          base, x0, x1, [](const EdgeParameters<Real>& p) { return p.edge_radius; }, s);
      const Real* Z = z_.data() + base;
      Kernels::score_flags(table_.data() + base, w, on, contour, s.flags.data(), x0, x1);
      Kernels::widen(s.flags.data(), s.m0.data(), x0, x1);
      const Real *NX = nx_.data() + base, *NY = ny_.data() + base, *NZ = nz_.data() + base;
      Kernels::for_runs(s.steps.data(), x0, x1, [&](int a, int b, int k) {
        Kernels::score_run(Z, NX, NY, NZ, s.r1.data(), s.r0.data(), s.m0.data(), w,
                           std::ptrdiff_t(k), score_.data() + out, s.m1.data(), s.m2.data(),
                           Mask(kNearTable | kContourEdge), Mask(kHasNormal), Mask(kDepthEdge), a,
                           b);
      });
      Kernels::narrow(s.m2.data(), labels_.data() + out, x0, x1);
      Kernels::narrow(s.m1.data(), axis_.data() + out, x0, x1);
    }
  }

  // Pass 2: normal edges where the score passes the threshold (and, thinned, is a local
  // maximum of the angle across the edge); lists the edge pixels.
  void edge_row(int y, int x0, int x1, std::int32_t* out, std::size_t& count) {
    const std::size_t w = std::size_t(width_);
    const int W = int(width_), H = int(height_);
    const bool thin = settings_.thin_edges;
    const Real c_max = std::max(cos_max_[0], cos_max_[1]);
    for (int x = x0; x < x1; ++x) {
      std::size_t i = std::size_t(y) * w + std::size_t(x);
#ifdef ABCM_PERCEPTION_SSE2
      if constexpr (std::is_same_v<Real, float>) {
        // most pixels are no edge: skip four at a time when none is an edge candidate
        // (score at least both thresholds) and none has an edge bit
        for (; x + 4 <= x1; x += 4, i += 4) {
          const __m128 c4 = _mm_loadu_ps(score_.data() + i);
          std::uint32_t lab4;
          std::memcpy(&lab4, labels_.data() + i, 4);
          const std::uint32_t bits = kNormalEdge | kDepthEdge | kContourEdge;
          if (_mm_movemask_ps(_mm_cmplt_ps(c4, _mm_set1_ps(c_max))) != 0 ||
              (lab4 & (bits * 0x01010101u)) != 0)
            break;
        }
        if (x >= x1) break;
      }
#endif
      std::uint8_t lab = labels_[i];
      const Real c = score_[i];
      if (!(lab & kDepthEdge) && c < cos_max_[(lab & kNearTable) ? 1 : 0]) {
        bool keep = true;
        if (thin) {
          if (axis_[i] == 0) {
            if (x > 0) keep = keep && c <= score_[i - 1];
            if (x + 1 < W) keep = keep && c <= score_[i + 1];
          } else {
            if (y > 0) keep = keep && c <= score_[i - w];
            if (y + 1 < H) keep = keep && c <= score_[i + w];
          }
        }
        if (keep) lab |= kNormalEdge;
      }
      labels_[i] = lab;
      if (lab & (kNormalEdge | kDepthEdge | kContourEdge)) out[count++] = std::int32_t(i);
    }
  }

  void edge_rows(const PixelRect& raw) {
    const PixelRect r = clip(raw, 0);
    const PixelRect sr = clip(raw, 1);
    parallel_rows(
        sr, [&](int part, int y0, int y1) { score_rows(scratch_[part], y0, y1, sr.x0, sr.x1); });
    if (r.empty()) return;
    if (!parallel(r)) {
      std::size_t count = 0;
      for (int y = r.y0; y < r.y1; ++y)
        edge_row(y, r.x0, r.x1, edges_.data() + edge_count_, count);
      edge_count_ += count;
      return;
    }
    // each chunk lists its edges at its own place, then they are joined in row order
    const int rows = r.y1 - r.y0, size = chunk_rows(rows), chunks = (rows + size - 1) / size;
    const std::size_t per_chunk = std::size_t(size) * std::size_t(r.x1 - r.x0);
    auto job = [&](int, int c) {
      const int a = r.y0 + c * size, b = std::min(r.y1, a + size);
      std::size_t count = 0;
      std::int32_t* out = chunk_edges_.data() + std::size_t(c) * per_chunk;
      for (int y = a; y < b; ++y)
        edge_row(y, r.x0, r.x1, out, count);
      chunk_counts_[std::size_t(c)] = count;
    };
    worker_->run(job, chunks);
    for (int c = 0; c < chunks; ++c) {
      const std::int32_t* from = chunk_edges_.data() + std::size_t(c) * per_chunk;
      const std::size_t n = chunk_counts_[std::size_t(c)];
      std::copy(from, from + n, edges_.data() + edge_count_);
      edge_count_ += n;
    }
  }

  EdgeDetectorSettings<Scalar> settings_;
  std::unique_ptr<detail::WorkerPair> worker_;
  Index width_ = 0, height_ = 0;
  int pad_ = 0;                      // border of the padded buffers
  std::ptrdiff_t padded_width_ = 0;  // width + 2 pad
  EdgeParameters<Real> real_[2];     // general and near-table parameters in the working precision
  Real table_normal_[3] = {0, 0, 1}, table_point_[3] = {0, 0, 0}, table_band_ = 0;
  Real focal_ = Real(525), inv_focal_ = Real(1) / Real(525);
  Real cos_max_[2] = {Real(0), Real(0)};
  std::vector<Real> x_, y_, z_, nx_, ny_, nz_, score_;
  std::vector<std::uint8_t> table_, labels_, axis_;
  Scratch scratch_[2];
  std::vector<std::int32_t> edges_;
  std::vector<std::int32_t> chunk_edges_;  // edges listed per chunk of rows (two threads)
  std::vector<std::size_t> chunk_counts_;
  std::vector<PixelRect> rects_;
  std::vector<std::size_t> offsets_;
  std::size_t rect_count_ = 0, edge_count_ = 0;
};

}  // namespace abcm::perception
