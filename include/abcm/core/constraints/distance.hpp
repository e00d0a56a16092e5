// SPDX-License-Identifier: BSD-3-Clause
/// @file distance.hpp
/// @brief C1: distance between two particles, exact or within a stretch tolerance (Eq. 2-4).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "constraint.hpp"

namespace abcm {

/// @brief Distance constraint \f$ C_1(p_1, p_2) = |p_1 - p_2| - d \f$ (Eq. 2), gradients
/// \f$ \pm (p_1 - p_2)/|p_1 - p_2| \f$ (Eq. 3-4).
///
/// With `min_length` == `max_length` = d it is the paper's equality constraint
/// (d is the distance at initialisation). With `min_length` < `max_length` it
/// is the pair of inequalities "stretch tolerance" of Sec. IV, written as one
/// function: \f$ C = |p_1 - p_2| - \mathrm{clamp}(|p_1 - p_2|, d_{min}, d_{max}) \f$, zero inside
/// the band (where its gradient is zero too), so a length within tolerance is
/// never touched.
///
/// Coincident points (\f$ |p_1 - p_2|^2 \f$ below detail::tiny_squared_norm()) give
/// \f$ C = -d_{min} \f$ and the gradient \f$ \pm e_x \f$: a fixed, deterministic direction
/// to separate them along, never NaN.
template <class Scalar_>
struct DistanceConstraint {
  /// Scalar type (float, double or an automatic-differentiation scalar).
  using Scalar = Scalar_;
  /// Two particles.
  static constexpr int arity = 2;

  std::array<Index, 2> particles{};     ///< store indices of p1 and p2
  Scalar min_length = Scalar(0);        ///< d_min (= d for the equality), >= 0
  Scalar max_length = Scalar(0);        ///< d_max (= d for the equality), >= d_min
  ConstraintSettings<Scalar> settings;  ///< strength and compliance

  /// Equality constraint with rest length `d` (Eq. 2).
  static DistanceConstraint equality(Index a, Index b, Scalar d,
                                     ConstraintSettings<Scalar> s = {}) {
    return DistanceConstraint{{a, b}, d, d, s};
  }
  /// Tolerance band [d_min, d_max] (the stretch tolerance of Sec. IV).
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
      g.col(0) = Vec3<Scalar>::UnitX();
      g.col(1) = -Vec3<Scalar>::UnitX();
      return -min_length;
    }
    const Scalar len = sqrt(sq);
    const Scalar c = len - clamp_length(len);
    if (c == Scalar(0) && len > min_length && len < max_length) {
      g.setZero();  // strictly inside the tolerance band: C is flat
      return c;
    }
    const Vec3<Scalar> n = d / len;
    g.col(0) = n;
    g.col(1) = -n;
    return c;
  }

  /// @brief Closed-form rigid projection (Eq. 1 with inverse masses; used by the solver
  /// when `settings.compliance` is 0): with \f$ |\nabla C_1| = 1 \f$ the correction is
  /// \f$ \Delta p_{1,2} = \mp c_s \frac{w_{1,2}\, C_1}{w_1 + w_2} \frac{p_1 - p_2}{|p_1 - p_2|}
  /// \f$. One square root and one division; equal to project_pbd() with evaluate() up to rounding.
  template <class X, class W>
  EIGEN_ALWAYS_INLINE ProjectionResult<Scalar> project(X& x, const W& w) const {
    using std::sqrt;
    const Index i = particles[0];
    const Index j = particles[1];
    const Vec3<Scalar> d = x.col(i) - x.col(j);
    const Scalar sq = d.squaredNorm();
    if (!(sq > detail::tiny_squared_norm<Scalar>())) return project_generic(x, w);  // coincident
    const Scalar len = sqrt(sq);
    ProjectionResult<Scalar> result;
    const Scalar c = len - clamp_length(len);
    using std::abs;
    result.violation = abs(c);  // branch-free: the sign of c is unpredictable
    const Scalar wi = w[i];
    const Scalar wj = w[j];
    const Scalar wsum = wi + wj;
    if (c == Scalar(0) || !(wsum > detail::min_projection_denominator<Scalar>())) return result;
    const Scalar f = -settings.strength * c / (wsum * len);
    x.col(i) += (f * wi) * d;
    x.col(j) -= (f * wj) * d;
    result.moved = true;
    return result;
  }

  /// @brief Projects this constraint and `next` at once when that gives exactly the
  /// result of project() on each in turn (same operations, same bits).
  ///
  /// That is the case when the two share no particle (the two-colour order of
  /// the ABCM builder makes it the rule), neither is degenerate, both are
  /// violated and some particle of each can move. Their square roots and
  /// divisions, which bound the throughput of a rigid chain, then run as one
  /// 2-wide SSE2 operation (double precision on x86-64).
  /// @param max_violation raised to the larger violation of the two when projected.
  /// @return true when both were projected; false when nothing was touched (the
  ///         solver then calls project() on each).
  template <class X, class W>
  EIGEN_ALWAYS_INLINE bool project_pair(const DistanceConstraint& next, X& x, const W& w,
                                        Scalar& max_violation) const {
#if defined(__SSE2__)
    if constexpr (std::is_same_v<Scalar, double>) {
      const Index i0 = particles[0], j0 = particles[1];
      const Index i1 = next.particles[0], j1 = next.particles[1];
      // One branch for all the scalar conditions (bitwise &, no short circuit).
      if (!((i1 != i0) & (i1 != j0) & (j1 != i0) & (j1 != j0))) return false;
      const Vec3<Scalar> d0 = x.col(i0) - x.col(j0);
      const Vec3<Scalar> d1 = x.col(i1) - x.col(j1);
      // Lane 0 = this, lane 1 = next; each lane performs project()'s operations.
      const __m128d sq = _mm_set_pd(d1.squaredNorm(), d0.squaredNorm());
      const __m128d wi = _mm_set_pd(w[i1], w[i0]);
      const __m128d wj = _mm_set_pd(w[j1], w[j0]);
      const __m128d ws = _mm_add_pd(wi, wj);
      const __m128d len = _mm_sqrt_pd(sq);
      const __m128d clamped = _mm_min_pd(_mm_max_pd(len, _mm_set_pd(next.min_length, min_length)),
                                         _mm_set_pd(next.max_length, max_length));
      const __m128d c = _mm_sub_pd(len, clamped);
      // Both lanes: not coincident (nor NaN), violated, some particle free.
      const __m128d ok =
          _mm_and_pd(_mm_and_pd(_mm_cmpgt_pd(sq, _mm_set1_pd(detail::tiny_squared_norm<Scalar>())),
                                _mm_cmpneq_pd(c, _mm_setzero_pd())),
                     _mm_cmpgt_pd(ws, _mm_set1_pd(detail::min_projection_denominator<Scalar>())));
      if (_mm_movemask_pd(ok) != 3) return false;
      const __m128d f =
          _mm_div_pd(_mm_mul_pd(_mm_set_pd(-next.settings.strength, -settings.strength), c),
                     _mm_mul_pd(ws, len));
      const __m128d fi = _mm_mul_pd(f, wi);
      const __m128d fj = _mm_mul_pd(f, wj);
      x.col(i0) += _mm_cvtsd_f64(fi) * d0;
      x.col(j0) -= _mm_cvtsd_f64(fj) * d0;
      x.col(i1) += _mm_cvtsd_f64(_mm_unpackhi_pd(fi, fi)) * d1;
      x.col(j1) -= _mm_cvtsd_f64(_mm_unpackhi_pd(fj, fj)) * d1;
      const __m128d v = _mm_andnot_pd(_mm_set1_pd(-0.0), c);  // |c|
      const __m128d vmax = _mm_max_sd(v, _mm_unpackhi_pd(v, v));
      const Scalar larger = _mm_cvtsd_f64(vmax);
      if (larger > max_violation) max_violation = larger;
      return true;
    }
#endif
    (void)next;
    (void)x;
    (void)w;
    (void)max_violation;
    return false;
  }

 private:
  /// project_pbd() with evaluate(): the rare path (coincident points, NaN), kept out of line.
  template <class X, class W>
  EIGEN_DONT_INLINE ProjectionResult<Scalar> project_generic(X& x, const W& w) const {
    Eigen::Matrix<Scalar, 3, 2> g;
    const Scalar c = evaluate(x, g);
    return project_pbd(*this, x, w, g, c);
  }
  // min/max, not nested conditionals: they compile to branch-free minsd/maxsd.
  Scalar clamp_length(const Scalar& len) const {
    using std::max;
    using std::min;
    return min(max(len, min_length), max_length);
  }
};

}  // namespace abcm
