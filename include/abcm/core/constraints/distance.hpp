// SPDX-License-Identifier: BSD-3-Clause
/// @file distance.hpp
/// @brief C1: distance between two particles, exact or within a stretch tolerance (Eq. 2-4).
#pragma once

#include <array>
#include <cmath>

#include "constraint.hpp"

namespace abcm {

/// @brief Distance constraint \f$ C_1(p_1, p_2) = |p_1 - p_2| - d \f$ (Eq. 2), gradients
/// \f$ \pm (p_1 - p_2)/|p_1 - p_2| \f$ (Eq. 3-4).
///
/// With `min_length` == `max_length` = d it is the paper's equality constraint
/// (d is the distance at initialisation). With `min_length` < `max_length` it
/// is the pair of inequalities "stretch tolerance" of Sec. IV, written as one
/// function: \f$ C = |p_1 - p_2| - \mathrm{clamp}(|p_1 - p_2|, d_{min}, d_{max}) \f$, zero inside
/// the band, so a length within tolerance is never touched.
/// Coincident points give C = -d_min and a zero gradient (no direction to push).
template <class Scalar_>
struct DistanceConstraint {
  using Scalar = Scalar_;
  static constexpr int arity = 2;

  std::array<Index, 2> particles{};     ///< store indices of p1 and p2
  Scalar min_length = Scalar(0);        ///< d_min (= d for the equality)
  Scalar max_length = Scalar(0);        ///< d_max (= d for the equality)
  ConstraintSettings<Scalar> settings;  ///< strength and compliance

  /// Equality constraint with rest length `d`.
  static DistanceConstraint equality(Index a, Index b, Scalar d,
                                     ConstraintSettings<Scalar> s = {}) {
    return DistanceConstraint{{a, b}, d, d, s};
  }
  /// Tolerance band [d_min, d_max].
  static DistanceConstraint band(Index a, Index b, Scalar d_min, Scalar d_max,
                                 ConstraintSettings<Scalar> s = {}) {
    return DistanceConstraint{{a, b}, d_min, d_max, s};
  }

  /// Always Equality: the band form is zero inside the band.
  ConstraintKind kind() const { return ConstraintKind::Equality; }
  /// 2.
  Index size() const { return 2; }
  /// Store index of p1 (k = 0) or p2 (k = 1).
  Index particle(Index k) const { return particles[static_cast<std::size_t>(k)]; }

  /// \f$ C_1 \f$ at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    using std::sqrt;
    const Scalar len = (x.col(particles[0]) - x.col(particles[1])).norm();
    return len - clamp_length(len);
  }

  /// \f$ C_1 \f$ and its gradient (Eq. 3-4) into the 3 x 2 matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    using std::sqrt;
    const Vec3<Scalar> d = x.col(particles[0]) - x.col(particles[1]);
    const Scalar sq = d.squaredNorm();
    if (!(sq > detail::tiny_squared_norm<Scalar>())) {
      g.setZero();
      return -min_length;
    }
    const Scalar len = sqrt(sq);
    const Vec3<Scalar> n = d / len;
    g.col(0) = n;
    g.col(1) = -n;
    return len - clamp_length(len);
  }

 private:
  Scalar clamp_length(Scalar len) const {
    return len < min_length ? min_length : (len > max_length ? max_length : len);
  }
};

}  // namespace abcm
