// SPDX-License-Identifier: BSD-3-Clause
/// @file alignment.hpp
/// @brief C6: alignment of the last skeleton segment with the opening's unit normal (Eq. 24).
#pragma once

#include <cmath>

#include "../geometry/polygon.hpp"
#include "constraint.hpp"

namespace abcm {

namespace detail {
/// A unit vector perpendicular to the unit vector `u`, chosen deterministically (u crossed
/// with the coordinate axis along which u is shortest).
template <class Scalar>
Vec3<Scalar> alignment_perpendicular(const Vec3<Scalar>& u) {
  using std::abs;
  Index axis = 0;
  if (abs(u.y()) < abs(u.x())) axis = 1;
  if (abs(u.z()) < abs(u[axis])) axis = 2;
  return u.cross(Vec3<Scalar>::Unit(axis)).normalized();
}
}  // namespace detail

/// @brief Alignment constraint
/// \f$ C_6(p, q_1, q_2) = \arccos\left(\hat n_p^T \frac{q_2 - q_1}{|q_2 - q_1|}\right) - \phi_{Al}
/// \le 0 \f$ (Eq. 24) between the unit shoelace normal \f$ \hat n_p \f$ (Eq. 14) of the `count`
/// consecutive boundary points from `first` and the last skeleton segment from the end point \f$
/// q_1 \f$
/// (`end_point`) to its neighbour \f$ q_2 \f$ (`inner_point`, the next point towards the central
/// point).
///
/// So the opening's normal must point into the garment (from the opening towards the
/// skeleton), the entry direction of Sec. II; Garment orients its openings that way.
///
/// Gradient: with \f$ u = (q_2 - q_1)/|q_2 - q_1| \f$, \f$ \theta = \angle(\hat n_p, u) \f$,
/// \f$ v = (I - \hat n_p \hat n_p^T) u \f$ and \f$ c_j = p_{j-1} - p_{j+1} \f$, the unit-normal
/// Jacobian of Eq. (18)-(19), \f$ J_{p_j}\hat n_p = (I - \hat n_p \hat n_p^T)[c_j]_\times / |n_p|
/// \f$, gives \f$ \nabla_{p_j} C_6 = -\frac{v \times c_j}{|n_p| \sin\theta} \f$, and as in Eq.
/// (6)-(8) (with the corrected arccos derivative) \f$ \nabla_{q_2} C_6 = -\frac{\hat n_p -
/// \cos\theta\, u}{|q_2 - q_1| \sin\theta} = -\nabla_{q_1} C_6 \f$. O(N). The angle is evaluated as
/// `atan2(|n x u|, n . u)`. Particles are ordered boundary points first (k = 0..N-1), then
/// \f$ q_1 \f$ (k = N), then \f$ q_2 \f$ (k = N + 1).
///
/// Degenerate input never gives NaN: an opening with zero normal (collinear, coincident or
/// zero-area points) or a zero-length last segment has no direction to compare, C = -phi_Al
/// (satisfied) and a zero gradient; an exactly aligned segment has a zero gradient; an exactly
/// reversed one (theta = pi) is turned about a fixed, deterministic axis perpendicular to it
/// (skeleton points only).
template <class Scalar_>
struct AlignmentConstraint {
  /// The scalar type (float or double).
  using Scalar = Scalar_;
  /// Number of points the constraint couples: any (Eigen::Dynamic), set per instance.
  static constexpr int arity = Eigen::Dynamic;

  Index first = 0;                      ///< store index of the opening's first boundary point
  Index count = 0;                      ///< number of boundary points N (>= 3)
  Index end_point = 0;                  ///< store index of the skeleton end point \f$ q_1 \f$
  Index inner_point = 0;                ///< store index of its neighbour \f$ q_2 \f$ on the branch
  Scalar max_angle = Scalar(0);         ///< misalignment tolerance \f$ \phi_{Al} \f$ (radians)
  ConstraintSettings<Scalar> settings;  ///< strength and compliance

  /// Inequality C6 <= 0.
  ConstraintKind kind() const { return ConstraintKind::LessEqual; }
  /// N + 2.
  Index size() const { return count + 2; }
  /// Boundary point `first + k` for k < N, then \f$ q_1 \f$ (k = N) and \f$ q_2 \f$ (k = N + 1).
  Index particle(Index k) const {
    return k < count ? first + k : (k == count ? end_point : inner_point);
  }

  /// \f$ C_6 \f$ at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    using std::atan2;
    using std::sqrt;
    const Vec3<Scalar> n = polygon_normal(x.middleCols(first, count));
    const Vec3<Scalar> s = x.col(inner_point) - x.col(end_point);
    const Scalar nn = n.squaredNorm();
    const Scalar ss = s.squaredNorm();
    if (!(nn > detail::tiny_squared_norm<Scalar>()) || !(ss > detail::tiny_squared_norm<Scalar>()))
      return -max_angle;
    return atan2(n.cross(s).norm(), n.dot(s)) - max_angle;
  }

  /// \f$ C_6 \f$ and its gradient into the 3 x (N + 2) matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    using std::atan2;
    using std::sqrt;
    const auto P = x.middleCols(first, count);
    const Vec3<Scalar> n = polygon_normal(P);
    const Vec3<Scalar> s = x.col(inner_point) - x.col(end_point);
    const Scalar nn = n.squaredNorm();
    const Scalar ss = s.squaredNorm();
    g.setZero();
    if (!(nn > detail::tiny_squared_norm<Scalar>()) || !(ss > detail::tiny_squared_norm<Scalar>()))
      return -max_angle;
    const Scalar len_n = sqrt(nn);
    const Scalar len_s = sqrt(ss);
    const Vec3<Scalar> nh = n / len_n;
    const Vec3<Scalar> u = s / len_s;
    const Scalar cos_t = nh.dot(u);
    const Scalar sin_t = nh.cross(u).norm();
    const Scalar theta = atan2(sin_t, cos_t);
    if (!(sin_t > sqrt(Eigen::NumTraits<Scalar>::epsilon()) * Scalar(1e-3))) {
      if (cos_t < Scalar(0)) {
        // Reversed: any perpendicular turn reduces theta at rate 1; pick a fixed one.
        const Vec3<Scalar> w = detail::alignment_perpendicular(u);
        g.col(count + 1) = -w / len_s;
        g.col(count) = w / len_s;
      }
      return theta - max_angle;
    }
    const Scalar k = Scalar(1) / sin_t;
    const Vec3<Scalar> v = (u - nh * cos_t) * (k / len_n);
    for (Index j = 0; j < count; ++j) {
      const Vec3<Scalar> c = P.col(j == 0 ? count - 1 : j - 1) - P.col(j + 1 == count ? 0 : j + 1);
      g.col(j) = -v.cross(c);
    }
    g.col(count + 1) = -(nh - cos_t * u) * (k / len_s);
    g.col(count) = -g.col(count + 1);
    return theta - max_angle;
  }
};

}  // namespace abcm
