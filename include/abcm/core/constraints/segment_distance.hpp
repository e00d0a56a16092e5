// SPDX-License-Identifier: BSD-3-Clause
/// @file segment_distance.hpp
/// @brief Minimum distance between two non-adjacent segments: the self-intersection guard of
/// Sec. IV between vertices, where the point-point guard (min_distance.hpp) cannot see.
#pragma once

#include <array>
#include <cmath>

#include "../geometry/segment.hpp"
#include "constraint.hpp"

namespace abcm {

/// @brief \f$ C = |c_p - c_q| - d_{min} \ge 0 \f$ for two segments \f$ [p_0, p_1] \f$ and
/// \f$ [q_0, q_1] \f$ that share no point (of one chain, or of two chains), with
/// \f$ c_p = p_0 + s (p_1 - p_0) \f$, \f$ c_q = q_0 + t (q_1 - q_0) \f$ their closest
/// points (closest_points()).
///
/// Gradient (the closest points are a minimum, so s and t contribute nothing): with
/// \f$ n = (c_p - c_q) / |c_p - c_q| \f$, \f$ \nabla_{p_0} C = (1 - s) n \f$,
/// \f$ \nabla_{p_1} C = s n \f$, \f$ \nabla_{q_0} C = -(1 - t) n \f$,
/// \f$ \nabla_{q_1} C = -t n \f$. Two segments that touch have no separating direction:
/// they are pushed apart along the normal of both, \f$ (p_1 - p_0) \times (q_1 - q_0) \f$, or
/// along +x / -x when that vanishes too (a fixed, deterministic choice, never NaN).
/// A constraint alone cannot stop a step long enough to carry one segment through the other
/// within one projection; NonPenetration (models/non_penetration.hpp) does.
template <class Scalar_>
struct SegmentDistanceConstraint {
  /// Scalar type (float, double or an automatic-differentiation scalar).
  using Scalar = Scalar_;
  /// Four particles: p0, p1, q0, q1.
  static constexpr int arity = 4;

  std::array<Index, 4> particles{};     ///< store indices of p0, p1, q0, q1
  Scalar min_distance = Scalar(0);      ///< \f$ d_{min} \f$ (m)
  ConstraintSettings<Scalar> settings;  ///< strength and compliance

  /// Inequality C >= 0.
  ConstraintKind kind() const { return ConstraintKind::GreaterEqual; }
  /// 4.
  Index size() const { return 4; }
  /// Store index of point k (0..3: p0, p1, q0, q1).
  Index particle(Index k) const { return particles[static_cast<std::size_t>(k)]; }

  /// C at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    using std::sqrt;
    const SegmentClosestPoints<Scalar> cp = closest(x);
    return sqrt(cp.distance_squared) - min_distance;
  }

  /// C and its gradient into the 3 x 4 matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    using std::sqrt;
    const Vec3<Scalar> p0 = x.col(particles[0]), p1 = x.col(particles[1]);
    const Vec3<Scalar> q0 = x.col(particles[2]), q1 = x.col(particles[3]);
    const SegmentClosestPoints<Scalar> cp = closest_points(p0, p1, q0, q1);
    Vec3<Scalar> n = (p0 + (p1 - p0) * cp.s) - (q0 + (q1 - q0) * cp.t);
    const Scalar sq = n.squaredNorm();
    Scalar len(0);
    if (sq > detail::tiny_squared_norm<Scalar>()) {
      len = sqrt(sq);
      n /= len;
    } else {
      len = sqrt(sq);
      n = (p1 - p0).cross(q1 - q0);
      const Scalar nn = n.squaredNorm();
      if (nn > detail::tiny_squared_norm<Scalar>() * detail::tiny_squared_norm<Scalar>())
        n /= sqrt(nn);
      else
        n = Vec3<Scalar>::UnitX();
    }
    g.col(0) = (Scalar(1) - cp.s) * n;
    g.col(1) = cp.s * n;
    g.col(2) = -(Scalar(1) - cp.t) * n;
    g.col(3) = -cp.t * n;
    return len - min_distance;
  }

  /// @brief Closed-form rigid projection (Eq. 1 with inverse masses; used by the solver when
  /// `settings.compliance` is 0).
  ///
  /// Two segments whose bounding boxes, grown by \f$ d_{min} \f$, do not overlap are certainly
  /// far enough apart and are skipped without computing their closest points: the common
  /// case for the \f$ N(N-3)/2 \f$ pairs of a chain. Otherwise project_pbd() with evaluate().
  template <class X, class W>
  EIGEN_ALWAYS_INLINE ProjectionResult<Scalar> project(X& x, const W& w) const {
    const auto p0 = x.col(particles[0]), p1 = x.col(particles[1]);
    const auto q0 = x.col(particles[2]), q1 = x.col(particles[3]);
    for (Index a = 0; a < 3; ++a) {
      const Scalar plo = p0(a) < p1(a) ? p0(a) : p1(a), phi = p0(a) < p1(a) ? p1(a) : p0(a);
      const Scalar qlo = q0(a) < q1(a) ? q0(a) : q1(a), qhi = q0(a) < q1(a) ? q1(a) : q0(a);
      if (plo - qhi > min_distance || qlo - phi > min_distance) return {};
    }
    return project_generic(x, w);
  }

 private:
  template <class X>
  SegmentClosestPoints<Scalar> closest(const X& x) const {
    return closest_points<Scalar>(x.col(particles[0]), x.col(particles[1]), x.col(particles[2]),
                                  x.col(particles[3]));
  }
  /// project_pbd() with evaluate(), kept out of line (the rare path: boxes overlap).
  template <class X, class W>
  EIGEN_DONT_INLINE ProjectionResult<Scalar> project_generic(X& x, const W& w) const {
    Eigen::Matrix<Scalar, 3, 4> g;
    const Scalar c = evaluate(x, g);
    return project_pbd(*this, x, w, g, c);
  }
};

}  // namespace abcm
