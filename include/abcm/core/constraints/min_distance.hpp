// SPDX-License-Identifier: BSD-3-Clause
/// @file min_distance.hpp
/// @brief Minimum distance between two non-adjacent points: the self-intersection
/// guard of Sec. IV, which keeps the writhe (Eq. 11) defined.
#pragma once

#include <array>
#include <cmath>

#include "constraint.hpp"

namespace abcm {

/// @brief \f$ C = |p_i - p_j| - d_{min} \ge 0 \f$ for two non-adjacent points of a chain.
///
/// Gradient \f$ \pm (p_i - p_j)/|p_i - p_j| \f$ as Eq. (3-4). Two coincident points have no
/// separating direction; they are pushed apart along +x / -x (a fixed,
/// deterministic choice) so that they separate instead of staying stuck.
template <class Scalar_>
struct MinDistanceConstraint {
  /// Scalar type (float, double or an automatic-differentiation scalar).
  using Scalar = Scalar_;
  /// Two particles.
  static constexpr int arity = 2;

  std::array<Index, 2> particles{};     ///< store indices of the two points
  Scalar min_distance = Scalar(0);      ///< \f$ d_{min} \f$ (m)
  ConstraintSettings<Scalar> settings;  ///< strength and compliance

  /// Inequality C >= 0.
  ConstraintKind kind() const { return ConstraintKind::GreaterEqual; }
  /// 2.
  Index size() const { return 2; }
  /// Store index of point k (0 or 1).
  Index particle(Index k) const { return particles[static_cast<std::size_t>(k)]; }

  /// C at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    return (x.col(particles[0]) - x.col(particles[1])).norm() - min_distance;
  }

  /// C and its gradient into the 3 x 2 matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    using std::sqrt;
    const Vec3<Scalar> d = x.col(particles[0]) - x.col(particles[1]);
    const Scalar sq = d.squaredNorm();
    if (!(sq > detail::tiny_squared_norm<Scalar>())) {
      g.col(0) = Vec3<Scalar>::UnitX();
      g.col(1) = -Vec3<Scalar>::UnitX();
      return sqrt(sq) - min_distance;
    }
    const Scalar len = sqrt(sq);
    g.col(0) = d / len;
    g.col(1) = -g.col(0);
    return len - min_distance;
  }

  /// @brief Closed-form rigid projection (Eq. 1 with inverse masses; used by the solver
  /// when `settings.compliance` is 0).
  ///
  /// A pair that is certainly far enough apart (\f$ |p_i - p_j|^2 \f$ clearly above
  /// \f$ d_{min}^2 \f$) is skipped without a square root, the common case for the
  /// \f$ N(N-3)/2 \f$ guards of a chain; otherwise equal to project_pbd() with evaluate() up
  /// to rounding.
  template <class X, class W>
  EIGEN_ALWAYS_INLINE ProjectionResult<Scalar> project(X& x, const W& w) const {
    using std::sqrt;
    const Index i = particles[0];
    const Index j = particles[1];
    const Vec3<Scalar> d = x.col(i) - x.col(j);
    const Scalar sq = d.squaredNorm();
    const Scalar dd = min_distance * min_distance;
    // sqrt is monotone and correctly rounded: the margin covers the rounding of dd.
    if (sq > dd + dd * (Scalar(4) * Eigen::NumTraits<Scalar>::epsilon())) return {};
    if (!(sq > detail::tiny_squared_norm<Scalar>())) return project_generic(x, w);  // coincident
    const Scalar len = sqrt(sq);
    const Scalar c = len - min_distance;
    ProjectionResult<Scalar> result;
    if (!(c < Scalar(0))) return result;
    result.violation = -c;
    const Scalar wi = w[i];
    const Scalar wj = w[j];
    const Scalar wsum = wi + wj;
    if (!(wsum > detail::min_projection_denominator<Scalar>())) return result;
    const Scalar f = -settings.strength * c / (wsum * len);
    x.col(i) += (f * wi) * d;
    x.col(j) -= (f * wj) * d;
    result.moved = true;
    return result;
  }

 private:
  /// project_pbd() with evaluate(): the rare path (coincident points, NaN), kept out of line.
  template <class X, class W>
  EIGEN_DONT_INLINE ProjectionResult<Scalar> project_generic(X& x, const W& w) const {
    Eigen::Matrix<Scalar, 3, 2> g;
    const Scalar c = evaluate(x, g);
    return project_pbd(*this, x, w, g, c);
  }
};

}  // namespace abcm
