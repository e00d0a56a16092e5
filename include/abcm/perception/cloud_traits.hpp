// SPDX-License-Identifier: BSD-3-Clause
/// @file cloud_traits.hpp
/// @brief What an organized point cloud must provide to the tracker, the edge detector and
/// estimate_intrinsics() (the cloud concept), the traits through which they read it, and a
/// compile-time check that names what a type lacks.
///
/// A cloud is `width x height` points in row-major pixel order. Through
/// `abcm::perception::CloudTraits<Cloud>` the algorithms need:
///
/// | call                                   | returns                                        |
/// |----------------------------------------|------------------------------------------------|
/// | `CloudTraits<C>::width(cloud)`         | points per row (integral)                      |
/// | `CloudTraits<C>::height(cloud)`        | rows (integral)                                |
/// | `CloudTraits<C>::point(cloud, u, v)`   | an Eigen 3-vector of float or double: the point |
/// |                                        | of column u, row v in the camera frame (metres),|
/// |                                        | NaN (or z <= 0) where depth is missing          |
///
/// The default traits forward to members of the same names (`cloud.width()`,
/// `cloud.height()`, `cloud.point(u, v)`), which OrganizedCloud and DepthImageCloud have. For a
/// type you cannot change, specialise `CloudTraits` (small_gicp style):
///
/// ```cpp
/// template <> struct abcm::perception::CloudTraits<MyCloud> {
///   static Index width(const MyCloud& c) { return c.cols; }
///   static Index height(const MyCloud& c) { return c.rows; }
///   static Eigen::Vector3f point(const MyCloud& c, Index u, Index v) { return c.at(u, v); }
/// };
/// ```
///
/// The cloud's scalar need not be the tracker's: a `Tracker<double>` takes float clouds and a
/// `Tracker<float>` double ones (points are converted as they are read, nothing is copied).
/// A type that does not fit stops compilation at check_cloud() with a message naming the
/// missing piece.
#pragma once

#include <Eigen/Core>
#include <type_traits>
#include <utility>

#include "../core/config.hpp"

namespace abcm::perception {

/// @brief How the perception algorithms read an organized cloud of type `Cloud` (see the
/// file comment for the concept). The default forwards to the members width(), height()
/// and point(u, v); specialise it for types without them.
template <class Cloud, class Enable = void>
struct CloudTraits {
  /// Points per row: `cloud.width()`.
  template <class C = Cloud>
  static auto width(const C& cloud) -> decltype(Index(cloud.width())) {
    return Index(cloud.width());
  }
  /// Rows: `cloud.height()`.
  template <class C = Cloud>
  static auto height(const C& cloud) -> decltype(Index(cloud.height())) {
    return Index(cloud.height());
  }
  /// Point of column u, row v: `cloud.point(u, v)`.
  template <class C = Cloud>
  static auto point(const C& cloud, Index u, Index v) -> decltype(cloud.point(u, v)) {
    return cloud.point(u, v);
  }
};

namespace detail {

template <class Cloud, class = void>
struct has_cloud_width : std::false_type {};
template <class Cloud>
struct has_cloud_width<
    Cloud, std::void_t<decltype(CloudTraits<Cloud>::width(std::declval<const Cloud&>()))>>
    : std::is_integral<decltype(CloudTraits<Cloud>::width(std::declval<const Cloud&>()))> {};

template <class Cloud, class = void>
struct has_cloud_height : std::false_type {};
template <class Cloud>
struct has_cloud_height<
    Cloud, std::void_t<decltype(CloudTraits<Cloud>::height(std::declval<const Cloud&>()))>>
    : std::is_integral<decltype(CloudTraits<Cloud>::height(std::declval<const Cloud&>()))> {};

template <class Cloud, class = void>
struct has_cloud_point : std::false_type {};
template <class Cloud>
struct has_cloud_point<Cloud, std::void_t<decltype(CloudTraits<Cloud>::point(
                                  std::declval<const Cloud&>(), Index(0), Index(0)))>>
    : std::true_type {
  /// The point type, without reference and const.
  using type = std::decay_t<decltype(CloudTraits<Cloud>::point(std::declval<const Cloud&>(),
                                                               Index(0), Index(0)))>;
};

// Is P an Eigen 3-vector (fixed size 3 x 1) of float or double?
template <class P, class = void>
struct is_point3 : std::false_type {};
template <class P>
struct is_point3<P, std::enable_if_t<std::is_base_of_v<Eigen::MatrixBase<P>, P>>>
    : std::bool_constant<P::RowsAtCompileTime == 3 && P::ColsAtCompileTime == 1 &&
                         (std::is_same_v<typename P::Scalar, float> ||
                          std::is_same_v<typename P::Scalar, double>)> {};

template <class Cloud, bool = has_cloud_point<Cloud>::value>
struct cloud_point_is_point3 : std::false_type {};
template <class Cloud>
struct cloud_point_is_point3<Cloud, true> : is_point3<typename has_cloud_point<Cloud>::type> {};

template <class Cloud, bool = cloud_point_is_point3<Cloud>::value>
struct cloud_scalar {
  using type = float;  // only reached after check_cloud() failed
};
template <class Cloud>
struct cloud_scalar<Cloud, true> {
  using type = typename has_cloud_point<Cloud>::type::Scalar;
};

}  // namespace detail

/// True when `Cloud` fits the cloud concept (width, height and a 3-vector point(u, v)).
template <class Cloud>
inline constexpr bool is_organized_cloud_v = detail::has_cloud_width<Cloud>::value&&
    detail::has_cloud_height<Cloud>::value&& detail::cloud_point_is_point3<Cloud>::value;

/// The scalar of a cloud's points (float or double).
template <class Cloud>
using cloud_scalar_t = typename detail::cloud_scalar<Cloud>::type;

/// @brief Compile-time check of the cloud concept with one message per missing piece; the
/// algorithms that take a cloud call it first. Call it yourself to check your own type:
/// `abcm::perception::check_cloud<MyCloud>();`.
template <class Cloud>
constexpr bool check_cloud() {
  static_assert(detail::has_cloud_width<Cloud>::value,
                "abcm cloud concept: no width(): give the cloud type a member `width() const` "
                "returning points per row, or specialise abcm::perception::CloudTraits "
                "(abcm/perception/cloud_traits.hpp)");
  static_assert(detail::has_cloud_height<Cloud>::value,
                "abcm cloud concept: no height(): give the cloud type a member `height() const` "
                "returning rows, or specialise abcm::perception::CloudTraits");
  static_assert(detail::has_cloud_point<Cloud>::value,
                "abcm cloud concept: no point(u, v): give the cloud type a member "
                "`point(Index u, Index v) const` returning the point of column u, row v, or "
                "specialise abcm::perception::CloudTraits");
  static_assert(
      !detail::has_cloud_point<Cloud>::value || detail::cloud_point_is_point3<Cloud>::value,
      "abcm cloud concept: point(u, v) must return an Eigen 3-vector of float or "
      "double (e.g. Eigen::Vector3f)");
  return is_organized_cloud_v<Cloud>;
}

/// Points per row of `cloud` (through CloudTraits).
template <class Cloud>
Index cloud_width(const Cloud& cloud) {
  return CloudTraits<Cloud>::width(cloud);
}
/// Rows of `cloud` (through CloudTraits).
template <class Cloud>
Index cloud_height(const Cloud& cloud) {
  return CloudTraits<Cloud>::height(cloud);
}
/// Point (u, v) of `cloud` as an Eigen 3-vector of `Scalar` (through CloudTraits; converted
/// when the cloud's scalar differs).
template <class Scalar, class Cloud>
Vec3<Scalar> cloud_point(const Cloud& cloud, Index u, Index v) {
  return CloudTraits<Cloud>::point(cloud, u, v).template cast<Scalar>();
}

}  // namespace abcm::perception
