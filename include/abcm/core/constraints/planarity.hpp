// SPDX-License-Identifier: BSD-3-Clause
/// @file planarity.hpp
/// @brief C4: planarity of a closed chain (Eq. 15-20).
#pragma once

#include <cmath>

#include "../geometry/polygon.hpp"
#include "constraint.hpp"

namespace abcm {

/// @brief Bound \f$ d_{Pl} = (\frac{L}{16}(1 - k_{Pl}))^2 \f$ (Eq. 20) on the mean squared
/// distance to the best-fit plane, for arc length `L` and planarity \f$ k_{Pl} \in [0,1] \f$.
template <class Scalar>
Scalar planarity_bound(Scalar arc_length, Scalar k_pl) {
  const Scalar r = arc_length / Scalar(16) * (Scalar(1) - k_pl);
  return r * r;
}

/// @brief Planarity constraint \f$ C_4 = \frac{1}{N}\sum_i (\hat n_p^T (p_i - m_p))^2 - d_{Pl} \le
/// 0 \f$ (Eq. 15) over the `count` consecutive particles from `first`, with \f$ n_p \f$ the
/// shoelace normal (Eq. 14) and \f$ m_p \f$ the mean point.
///
/// Gradient (Eq. 16-19 in the simplified form of DESIGN.md): with
/// \f$ s_i = \hat n_p^T (p_i - m_p) \f$, \f$ v = \sum_i s_i (p_i - m_p) \f$,
/// \f$ u = (I - \hat n_p \hat n_p^T) v / |n_p| \f$ and \f$ c_j = p_{j-1} - p_{j+1} \f$,
/// \f$ \nabla_{p_j} C_4 = \frac{2}{N} (u \times c_j + s_j \hat n_p) \f$; O(N) for all points.
/// A chain with zero shoelace normal (collinear, coincident, zero net area) or
/// fewer than 3 points has no plane orientation: C = -d_Pl (satisfied) and a
/// zero gradient, never NaN.
template <class Scalar_>
struct PlanarityConstraint {
  /// Scalar type (float, double or an automatic-differentiation scalar).
  using Scalar = Scalar_;
  /// A range of particles: the size is count.
  static constexpr int arity = Eigen::Dynamic;

  Index first = 0;                               ///< store index of the chain's first point
  Index count = 0;                               ///< number of points N (>= 3)
  Scalar max_mean_squared_distance = Scalar(0);  ///< \f$ d_{Pl} \f$ (Eq. 20), m^2
  ConstraintSettings<Scalar> settings;           ///< strength and compliance

  /// Inequality C4 <= 0.
  ConstraintKind kind() const { return ConstraintKind::LessEqual; }
  /// N.
  Index size() const { return count; }
  /// first + k.
  Index particle(Index k) const { return first + k; }

  /// \f$ C_4 \f$ at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    if (count < 3) return -max_mean_squared_distance;  // no polygon, no plane
    const auto P = x.middleCols(first, count);
    const Vec3<Scalar> m = mean_point(P);
    const Vec3<Scalar> n = polygon_normal(P);
    const Scalar nn = n.squaredNorm();
    if (!(nn > detail::tiny_squared_norm<Scalar>())) return -max_mean_squared_distance;
    using std::sqrt;
    const Vec3<Scalar> nh = n / sqrt(nn);
    Scalar sum(0);
    for (Index i = 0; i < count; ++i) {
      const Scalar s = nh.dot(P.col(i) - m);
      sum += s * s;
    }
    return sum / Scalar(count) - max_mean_squared_distance;
  }

  /// \f$ C_4 \f$ and its gradient into the 3 x N matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    using std::sqrt;
    if (count < 3) {
      g.setZero();
      return -max_mean_squared_distance;
    }
    const auto P = x.middleCols(first, count);
    const Vec3<Scalar> m = mean_point(P);
    const Vec3<Scalar> n = polygon_normal(P);
    const Scalar nn = n.squaredNorm();
    if (!(nn > detail::tiny_squared_norm<Scalar>())) {
      g.setZero();
      return -max_mean_squared_distance;
    }
    const Scalar len_n = sqrt(nn);
    const Vec3<Scalar> nh = n / len_n;
    Scalar sum(0);
    Vec3<Scalar> v = Vec3<Scalar>::Zero();
    for (Index i = 0; i < count; ++i) {
      const Vec3<Scalar> r = P.col(i) - m;
      const Scalar s = nh.dot(r);
      sum += s * s;
      v += s * r;
      g.col(i) = s * nh;  // the s_j n term; the u x c_j term is added below
    }
    const Vec3<Scalar> u = (v - nh * nh.dot(v)) / len_n;
    const Scalar two_over_n = Scalar(2) / Scalar(count);
    for (Index j = 0; j < count; ++j) {
      const Vec3<Scalar> c = P.col(j == 0 ? count - 1 : j - 1) - P.col(j + 1 == count ? 0 : j + 1);
      g.col(j) = two_over_n * (g.col(j) + u.cross(c));
    }
    return sum / Scalar(count) - max_mean_squared_distance;
  }
};

}  // namespace abcm
