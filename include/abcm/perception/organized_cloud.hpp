// SPDX-License-Identifier: BSD-3-Clause
/// @file organized_cloud.hpp
/// @brief Organized point clouds (width x height, NaN for missing depth) as views of
/// user memory, and the pinhole camera that relates pixels to rays (Sec. VII).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "../core/config.hpp"
#include "cloud_traits.hpp"

namespace abcm::perception {

/// @brief Pinhole intrinsics: pixel \f$ (u, v) = (f_x x / z + c_x,\ f_y y / z + c_y) \f$.
template <class Scalar>
struct PinholeIntrinsics {
  Scalar fx = Scalar(525);    ///< focal length in x (pixels); Kinect v1 default
  Scalar fy = Scalar(525);    ///< focal length in y (pixels)
  Scalar cx = Scalar(319.5);  ///< principal point x (pixels)
  Scalar cy = Scalar(239.5);  ///< principal point y (pixels)

  /// @brief Projects camera-frame point `p` to pixel coordinates.
  /// @return false (and leaves u, v alone) when p is not in front of the camera.
  template <class Derived>
  bool project(const Eigen::MatrixBase<Derived>& p, Scalar& u, Scalar& v) const {
    const Scalar z = Scalar(p(2));
    if (!(z > Scalar(1e-6))) return false;
    u = fx * Scalar(p(0)) / z + cx;
    v = fy * Scalar(p(1)) / z + cy;
    return std::isfinite(u) && std::isfinite(v);
  }
  /// Camera-frame point at pixel (u, v) and depth z.
  Vec3<Scalar> back_project(Scalar u, Scalar v, Scalar z) const {
    return Vec3<Scalar>((u - cx) * z / fx, (v - cy) * z / fy, z);
  }
};

/// @brief An organized point cloud viewing user memory: `width x height` points, each
/// three consecutive scalars x, y, z (camera frame, metres; NaN = no measurement),
/// at a fixed stride, optionally with an 8-bit colour per point. Nothing is copied.
///
/// The strides allow any interleaved layout, e.g. PCL's `PointXYZRGBA`
/// (see from_pcl_xyzrgba()) or a packed `3 x (width*height)` Eigen matrix
/// (see from_packed()). The viewed memory must outlive the view.
template <class Scalar_>
class OrganizedCloud {
 public:
  using Scalar = Scalar_;  ///< the scalar type of the points

  OrganizedCloud() = default;
  /// @brief Wraps `xyz`.
  /// @param xyz address of point (0, 0)'s x; y and z follow it.
  /// @param width points per row; @param height rows.
  /// @param point_stride scalars from one point's x to the next point's x (>= 3).
  /// @param row_stride scalars from one row's first x to the next row's (0: width * point_stride).
  /// @throws std::invalid_argument on a null pointer with a non-empty size or bad strides.
  OrganizedCloud(const Scalar* xyz, Index width, Index height, Index point_stride = 3,
                 Index row_stride = 0)
      : xyz_(xyz),
        width_(width),
        height_(height),
        point_stride_(point_stride),
        row_stride_(row_stride > 0 ? row_stride : width * point_stride) {
    if (width < 0 || height < 0 || point_stride < 3 || row_stride_ < width * point_stride)
      throw std::invalid_argument("abcm::perception::OrganizedCloud: bad size or stride");
    if (xyz == nullptr && width * height > 0)
      throw std::invalid_argument("abcm::perception::OrganizedCloud: null data");
  }

  /// @brief Views a packed 3 x (width*height) matrix (row-major pixel order) as a cloud.
  template <class Derived>
  static OrganizedCloud from_packed(const Eigen::DenseBase<Derived>& xyz, Index width,
                                    Index height) {
    static_assert(std::is_same_v<typename Derived::Scalar, Scalar>, "scalar mismatch");
    if (xyz.rows() != 3 || xyz.cols() != width * height)
      throw std::invalid_argument("abcm::perception::OrganizedCloud::from_packed: need 3 x (w*h)");
    if (xyz.innerStride() != 1 || xyz.outerStride() != 3)
      throw std::invalid_argument("abcm::perception::OrganizedCloud::from_packed: not contiguous");
    return OrganizedCloud(xyz.derived().data(), width, height, 3);
  }

  /// @brief Views a PCL `pcl::PointXYZRGBA` buffer (32 bytes per point: x, y, z, padding,
  /// then b, g, r, a bytes) without including PCL. Only for `Scalar = float`.
  /// @param points `cloud.points.data()` of an organized `pcl::PointCloud<PointXYZRGBA>`.
  static OrganizedCloud from_pcl_xyzrgba(const void* points, Index width, Index height) {
    static_assert(std::is_same_v<Scalar, float>, "PCL buffers hold floats");
    OrganizedCloud c(static_cast<const float*>(points), width, height, 8);
    c.set_colour(static_cast<const std::uint8_t*>(points) + 16, 32, 2, 1, 0);
    return c;
  }

  /// @brief Attaches colour: byte `offset_r/g/b` from `rgb`, `stride_bytes` per point,
  /// row-major with `width` points per row.
  void set_colour(const std::uint8_t* rgb, Index stride_bytes, Index offset_r = 0,
                  Index offset_g = 1, Index offset_b = 2) {
    rgb_ = rgb;
    rgb_stride_ = stride_bytes;
    rgb_offset_[0] = offset_r;
    rgb_offset_[1] = offset_g;
    rgb_offset_[2] = offset_b;
  }

  Index width() const { return width_; }               ///< points per row
  Index height() const { return height_; }             ///< rows
  Index size() const { return width_ * height_; }      ///< width * height
  bool has_colour() const { return rgb_ != nullptr; }  ///< colour attached?

  /// Pointer to the x of point (u, v); y and z follow.
  const Scalar* data(Index u, Index v) const { return xyz_ + v * row_stride_ + u * point_stride_; }
  /// Point (u, v) (column u, row v); NaN coordinates where depth is missing.
  Vec3<Scalar> point(Index u, Index v) const {
    const Scalar* p = data(u, v);
    return Vec3<Scalar>(p[0], p[1], p[2]);
  }
  /// True when point (u, v) has a finite, positive depth.
  bool valid(Index u, Index v) const {
    const Scalar* p = data(u, v);
    return std::isfinite(p[0]) && std::isfinite(p[1]) && p[2] > Scalar(0) && std::isfinite(p[2]);
  }
  /// Colour channel c (0 r, 1 g, 2 b) of point (u, v); 0 without colour.
  std::uint8_t colour(Index u, Index v, int c) const {
    if (!rgb_) return 0;
    return rgb_[(v * width_ + u) * rgb_stride_ + rgb_offset_[c]];
  }
  Index point_stride() const { return point_stride_; }  ///< scalars between points
  Index row_stride() const { return row_stride_; }      ///< scalars between rows

 private:
  const Scalar* xyz_ = nullptr;
  Index width_ = 0, height_ = 0, point_stride_ = 3, row_stride_ = 0;
  const std::uint8_t* rgb_ = nullptr;
  Index rgb_stride_ = 3;
  Index rgb_offset_[3] = {0, 1, 2};
};

namespace detail {
/// Is `Cloud` an OrganizedCloud view (of any scalar)? Such clouds are read row by row from
/// their strided memory.
template <class Cloud>
struct is_organized_cloud_view : std::false_type {};
template <class S>
struct is_organized_cloud_view<OrganizedCloud<S>> : std::true_type {};
}  // namespace detail

/// @brief An organized cloud given as a depth image and pinhole intrinsics, viewing the
/// user's depth buffer: points are computed on access, nothing is copied.
/// @tparam Scalar output scalar; @tparam Depth pixel type (e.g. `std::uint16_t`, `float`).
template <class Scalar_, class Depth>
class DepthImageCloud {
 public:
  using Scalar = Scalar_;  ///< the scalar type of the points it returns
  DepthImageCloud() = default;
  /// @param depth row-major width x height depth image; @param depth_scale metres per unit
  /// (0.001 for millimetre images); 0 and non-finite values are missing depth.
  /// @param row_stride pixels between rows (0: width).
  DepthImageCloud(const Depth* depth, Index width, Index height,
                  const PinholeIntrinsics<Scalar>& intrinsics, Scalar depth_scale = Scalar(1),
                  Index row_stride = 0)
      : depth_(depth),
        width_(width),
        height_(height),
        row_stride_(row_stride > 0 ? row_stride : width),
        intrinsics_(intrinsics),
        scale_(depth_scale) {
    if (width < 0 || height < 0 || (depth == nullptr && width * height > 0) || row_stride_ < width)
      throw std::invalid_argument("abcm::perception::DepthImageCloud: bad size or data");
    if (!(intrinsics.fx > Scalar(0)) || !(intrinsics.fy > Scalar(0)) || !(depth_scale > Scalar(0)))
      throw std::invalid_argument("abcm::perception::DepthImageCloud: focal lengths and scale > 0");
  }
  Index width() const { return width_; }           ///< pixels per row
  Index height() const { return height_; }         ///< rows
  Index size() const { return width_ * height_; }  ///< width * height
  bool has_colour() const { return false; }        ///< no colour
  /// The intrinsics used to back-project.
  const PinholeIntrinsics<Scalar>& intrinsics() const { return intrinsics_; }
  /// Depth of pixel (u, v) in metres; NaN when missing.
  Scalar depth(Index u, Index v) const {
    const Scalar z = Scalar(depth_[v * row_stride_ + u]) * scale_;
    return (z > Scalar(0) && std::isfinite(z)) ? z : std::numeric_limits<Scalar>::quiet_NaN();
  }
  /// Point (u, v); NaN where depth is missing.
  Vec3<Scalar> point(Index u, Index v) const {
    return intrinsics_.back_project(Scalar(u), Scalar(v), depth(u, v));
  }
  /// True when pixel (u, v) has a depth.
  bool valid(Index u, Index v) const { return std::isfinite(depth(u, v)); }
  /// Always 0 (no colour).
  std::uint8_t colour(Index, Index, int) const { return 0; }

 private:
  const Depth* depth_ = nullptr;
  Index width_ = 0, height_ = 0, row_stride_ = 0;
  PinholeIntrinsics<Scalar> intrinsics_;
  Scalar scale_ = Scalar(1);
};

/// @brief Least squares of the pinhole model \f$ u = f_x x/z + c_x \f$,
/// \f$ v = f_y y/z + c_y \f$ over (point, pixel) pairs: what estimate_intrinsics() fits, and
/// the Tracker when a cloud does not match its camera's intrinsics. No allocation.
struct IntrinsicsFit {
  Eigen::Matrix2d au = Eigen::Matrix2d::Zero();  ///< normal matrix of (f_x, c_x) from u
  Eigen::Matrix2d av = Eigen::Matrix2d::Zero();  ///< normal matrix of (f_y, c_y) from v
  Eigen::Vector2d bu = Eigen::Vector2d::Zero();  ///< right-hand side of (f_x, c_x)
  Eigen::Vector2d bv = Eigen::Vector2d::Zero();  ///< right-hand side of (f_y, c_y)
  int count = 0;                                 ///< pairs added

  /// Adds camera-frame point `p` (finite, z > 0) seen at pixel (u, v).
  template <class DP>
  void add(const Eigen::MatrixBase<DP>& p, double u, double v) {
    const double a = double(p(0)) / double(p(2)), b = double(p(1)) / double(p(2));
    au += Eigen::Vector2d(a, 1) * Eigen::RowVector2d(a, 1);
    bu += Eigen::Vector2d(a, 1) * u;
    av += Eigen::Vector2d(b, 1) * Eigen::RowVector2d(b, 1);
    bv += Eigen::Vector2d(b, 1) * v;
    ++count;
  }
  /// @brief The fitted intrinsics into `k`. @return nullptr on success, else why not (fewer
  /// than 16 pairs or not spread, or a non-positive focal length).
  template <class S>
  const char* solve(PinholeIntrinsics<S>& k) const {
    if (count < 16 || std::abs(au.determinant()) < 1e-12 || std::abs(av.determinant()) < 1e-12)
      return "too few valid points";
    const Eigen::Vector2d su = au.inverse() * bu, sv = av.inverse() * bv;
    if (!(su(0) > 0) || !(sv(0) > 0) || !su.allFinite() || !sv.allFinite())
      return "degenerate cloud";
    k.fx = S(su(0));
    k.cx = S(su(1));
    k.fy = S(sv(0));
    k.cy = S(sv(1));
    return nullptr;
  }
};

/// @brief Estimates pinhole intrinsics from an organized cloud (e.g. a PCD file without
/// camera data) by least squares on \f$ u = f_x x/z + c_x \f$, \f$ v = f_y y/z + c_y \f$
/// over a grid of valid points (IntrinsicsFit).
/// @throws std::invalid_argument when fewer than 16 valid, well-spread points exist.
template <class Cloud>
PinholeIntrinsics<cloud_scalar_t<Cloud>> estimate_intrinsics(const Cloud& cloud) {
  static_assert(check_cloud<Cloud>());
  using S = cloud_scalar_t<Cloud>;
  IntrinsicsFit fit;
  const Index W = cloud_width(cloud), H = cloud_height(cloud);
  const Index step = std::max<Index>(1, std::min(W, H) / 64);
  for (Index v = 0; v < H; v += step)
    for (Index u = 0; u < W; u += step) {
      const Vec3<S> p = cloud_point<S>(cloud, u, v);
      if (p.allFinite() && p(2) > S(0)) fit.add(p, double(u), double(v));
    }
  PinholeIntrinsics<S> k;
  if (const char* why = fit.solve(k))
    throw std::invalid_argument(std::string("abcm::perception::estimate_intrinsics: ") + why);
  return k;
}

}  // namespace abcm::perception
