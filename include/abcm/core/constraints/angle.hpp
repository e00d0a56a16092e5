// SPDX-License-Identifier: BSD-3-Clause
/// @file angle.hpp
/// @brief C2: smoothness angle between adjacent segments (Eq. 5-10).
#pragma once

#include <array>
#include <cmath>

#include "constraint.hpp"

namespace abcm {

/// @brief Minimum internal angle \f$ \phi = \frac{N-2}{N}\pi k_s \f$ (Eq. 10) of a chain of
/// `n` points for smoothness \f$ k_s \in [0, 1] \f$ (1 = the regular N-gon's angle).
/// @param n number of points N of the chain (>= 3; smaller N gives 0).
/// @param k_s smoothness \f$ k_s \f$.
template <class Scalar>
Scalar smoothness_angle(Index n, Scalar k_s) {
  if (n < 3) return Scalar(0);
  return Scalar(n - 2) / Scalar(n) * Scalar(EIGEN_PI) * k_s;
}

/// @brief Angle constraint \f$ C_2 = \arccos(\hat a^T \hat b) - \phi \ge 0 \f$ (Eq. 5) with
/// \f$ \hat a = (p_1 - p_2)/|p_1 - p_2| \f$, \f$ \hat b = (p_3 - p_2)/|p_3 - p_2| \f$.
///
/// The gradient is Eq. (6)-(8) with the corrected derivative of arccos,
/// \f$ -1/\sqrt{1 - (\hat a^T \hat b)^2} \f$ (docs/equations.md); with \f$ \theta \f$ the internal
/// angle, \f$ \nabla_{p_1} C_2 = -(\hat b - \cos\theta\, \hat a)/(|a| \sin\theta) \f$ and \f$
/// \nabla_{p_3} C_2 = -(\hat a - \cos\theta\, \hat b)/(|b| \sin\theta) \f$, \f$ \nabla_{p_2} C_2 =
/// -\nabla_{p_1} C_2 - \nabla_{p_3} C_2 \f$. The angle itself is evaluated as `atan2(|a x b|, a .
/// b)`, which is accurate near 0 and pi.
///
/// Degenerate input, never NaN: a vertex coinciding with a neighbour counts as
/// straight (C = pi - phi, zero gradient); a straight vertex (theta = pi) has a
/// zero gradient (it is as open as it gets); a fully folded vertex (theta = 0,
/// collinear with both neighbours on the same side) gets the one-sided
/// gradient that opens it in the fixed direction \f$ e \perp \hat a \f$
/// (`unitOrthogonal()`): \f$ \nabla_{p_1} = e/|a| \f$, \f$ \nabla_{p_3} = -e/|b| \f$.
template <class Scalar_>
struct AngleConstraint {
  /// Scalar type (float, double or an automatic-differentiation scalar).
  using Scalar = Scalar_;
  /// Three particles.
  static constexpr int arity = 3;

  std::array<Index, 3> particles{};     ///< store indices of p1, p2 (the vertex), p3
  Scalar min_angle = Scalar(0);         ///< \f$ \phi \f$ in radians, in [0, pi]
  ConstraintSettings<Scalar> settings;  ///< strength and compliance

  /// Inequality C2 >= 0.
  ConstraintKind kind() const { return ConstraintKind::GreaterEqual; }
  /// 3.
  Index size() const { return 3; }
  /// Store index of p1, p2, p3 for k = 0, 1, 2.
  Index particle(Index k) const { return particles[static_cast<std::size_t>(k)]; }

  /// \f$ C_2 \f$ at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    using std::atan2;
    const Vec3<Scalar> a = x.col(particles[0]) - x.col(particles[1]);
    const Vec3<Scalar> b = x.col(particles[2]) - x.col(particles[1]);
    if (!(a.squaredNorm() > detail::tiny_squared_norm<Scalar>()) ||
        !(b.squaredNorm() > detail::tiny_squared_norm<Scalar>()))
      return Scalar(EIGEN_PI) - min_angle;
    return atan2(a.cross(b).norm(), a.dot(b)) - min_angle;
  }

  /// \f$ C_2 \f$ and its gradient (Eq. 6-8, corrected) into the 3 x 3 matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    using std::atan2;
    using std::sqrt;
    const Vec3<Scalar> a = x.col(particles[0]) - x.col(particles[1]);
    const Vec3<Scalar> b = x.col(particles[2]) - x.col(particles[1]);
    const Scalar aa = a.squaredNorm();
    const Scalar bb = b.squaredNorm();
    if (!(aa > detail::tiny_squared_norm<Scalar>()) ||
        !(bb > detail::tiny_squared_norm<Scalar>())) {
      g.setZero();
      return Scalar(EIGEN_PI) - min_angle;
    }
    const Scalar la = sqrt(aa);
    const Scalar lb = sqrt(bb);
    const Vec3<Scalar> ua = a / la;
    const Vec3<Scalar> ub = b / lb;
    const Scalar cos_t = ua.dot(ub);
    const Scalar sin_t = ua.cross(ub).norm();
    const Scalar theta = atan2(sin_t, cos_t);
    if (!(sin_t > sqrt(Eigen::NumTraits<Scalar>::epsilon()) * Scalar(1e-3))) {
      if (cos_t > Scalar(0)) {  // folded: open it in a fixed direction perpendicular to a
        const Vec3<Scalar> e = ua.unitOrthogonal();
        g.col(0) = e / la;
        g.col(2) = -e / lb;
        g.col(1) = -g.col(0) - g.col(2);
      } else {
        g.setZero();  // straight
      }
      return theta - min_angle;
    }
    g.col(0) = -(ub - cos_t * ua) / (la * sin_t);
    g.col(2) = -(ua - cos_t * ub) / (lb * sin_t);
    g.col(1) = -g.col(0) - g.col(2);
    return theta - min_angle;
  }

  /// @brief Rigid projection (Eq. 1 with inverse masses; used by the solver when
  /// `settings.compliance` is 0).
  ///
  /// A vertex with \f$ a^T b \le 0 \f$ has \f$ \theta \ge \pi/2 \f$ and is skipped without
  /// trigonometry when \f$ \phi \le \pi/2 \f$ (always the case for \f$ k_s \le 1/2 \f$ and for
  /// the smooth chains of Sec. VIII-B); otherwise project_pbd() with evaluate().
  template <class X, class W>
  EIGEN_ALWAYS_INLINE ProjectionResult<Scalar> project(X& x, const W& w) const {
    if (min_angle <= Scalar(0.5) * Scalar(EIGEN_PI)) {
      const auto p2 = x.col(particles[1]);
      if ((x.col(particles[0]) - p2).dot(x.col(particles[2]) - p2) <= Scalar(0)) return {};
    }
    Eigen::Matrix<Scalar, 3, 3> g;
    const Scalar c = evaluate(x, g);
    return project_pbd(*this, x, w, g, c);
  }
};

}  // namespace abcm
