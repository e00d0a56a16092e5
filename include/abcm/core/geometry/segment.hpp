// SPDX-License-Identifier: BSD-3-Clause
/// @file segment.hpp
/// @brief Closest points of two segments, and the continuous crossing test of two moving
/// segments (the strand passage that changes a chain's writhe by 2).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "../config.hpp"

namespace abcm {

/// @brief Closest points \f$ c_p = p_0 + s (p_1 - p_0) \f$ and \f$ c_q = q_0 + t (q_1 - q_0)
/// \f$ of two segments.
template <class Scalar>
struct SegmentClosestPoints {
  Scalar s = Scalar(0);                 ///< parameter on [p0, p1], in [0, 1]
  Scalar t = Scalar(0);                 ///< parameter on [q0, q1], in [0, 1]
  Scalar distance_squared = Scalar(0);  ///< \f$ |c_p - c_q|^2 \f$
};

/// @brief Closest points of segments [p0, p1] and [q0, q1] (Ericson, Real-Time Collision
/// Detection, 5.1.9).
///
/// Robust for parallel segments (then s is the one of an end point, t the matching one) and
/// for degenerate (point) segments; never NaN for finite input. Works for any floating-point
/// scalar (including `Eigen::AutoDiffScalar`).
template <class Scalar>
SegmentClosestPoints<Scalar> closest_points(const Vec3<Scalar>& p0, const Vec3<Scalar>& p1,
                                            const Vec3<Scalar>& q0, const Vec3<Scalar>& q1) {
  const Vec3<Scalar> d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const Scalar a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const Scalar tiny = detail::tiny_squared_norm<Scalar>() * detail::tiny_squared_norm<Scalar>();
  auto clamp01 = [](const Scalar& v) {
    return v < Scalar(0) ? Scalar(0) : (v > Scalar(1) ? Scalar(1) : v);
  };
  SegmentClosestPoints<Scalar> out;
  if (!(a > tiny) && !(e > tiny)) {
    out.distance_squared = r.squaredNorm();
    return out;
  }
  if (!(a > tiny)) {
    out.t = clamp01(f / e);
  } else {
    const Scalar c = d1.dot(r);
    if (!(e > tiny)) {
      out.s = clamp01(-c / a);
    } else {
      const Scalar b = d1.dot(d2);
      const Scalar denom = a * e - b * b;  // >= 0; 0 for parallel segments
      // relative test: a * e - b^2 loses all digits for (nearly) parallel segments
      out.s = denom > a * e * Eigen::NumTraits<Scalar>::epsilon() ? clamp01((b * f - c * e) / denom)
                                                                  : Scalar(0);
      out.t = (b * out.s + f) / e;
      if (out.t < Scalar(0)) {
        out.t = Scalar(0);
        out.s = clamp01(-c / a);
      } else if (out.t > Scalar(1)) {
        out.t = Scalar(1);
        out.s = clamp01((b - c) / a);
      }
    }
  }
  out.distance_squared = (r + d1 * out.s - d2 * out.t).squaredNorm();
  return out;
}

/// @brief Squared distance between segments [p0, p1] and [q0, q1] (closest_points()).
template <class Scalar>
Scalar segment_distance_squared(const Vec3<Scalar>& p0, const Vec3<Scalar>& p1,
                                const Vec3<Scalar>& q0, const Vec3<Scalar>& q1) {
  return closest_points(p0, p1, q0, q1).distance_squared;
}

/// @brief Outcome of segments_cross_during_motion().
struct SegmentCrossing {
  bool crosses = false;  ///< the two segments pass through each other during the motion
  double time = 1;       ///< first time in [0, 1] at which they meet (when `crosses`)
};

namespace detail {
/// Cubic \f$ c_0 + c_1 t + c_2 t^2 + c_3 t^3 \f$ at t.
inline double cubic(const double* c, double t) {
  return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
}

/// A root of the cubic in [a, b], given a strict sign change there (bisection, to the
/// precision of double).
inline double cubic_root(const double* c, double a, double b) {
  double fa = cubic(c, a);
  for (int it = 0; it < 60 && b - a > 1e-15; ++it) {
    const double m = 0.5 * (a + b), fm = cubic(c, m);
    if ((fm < 0) == (fa < 0) && fm != 0) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}
}  // namespace detail

/// @brief Continuous crossing test of two segments moving linearly from [p0, p1], [q0, q1]
/// (time 0) to [P0, P1], [Q0, Q1] (time 1), as in continuous collision detection for strands.
///
/// Two segments can only pass through each other when they are coplanar, i.e. when the
/// signed volume \f$ V(t) = (q_0 - p_0) \cdot ((p_1 - p_0) \times (q_1 - q_0)) \f$, a cubic in
/// t, changes sign. Every sign change in [0, 1] is located (the cubic is split at its
/// stationary points into monotone pieces, each root is bisected), and at that time the two
/// segments must also meet: their distance is at most `tolerance` times the longer segment
/// (a near miss within the tolerance counts as a crossing: the test errs on the safe side).
/// A motion that starts or ends exactly coplanar is not a crossing at that end point. When V
/// vanishes throughout (motion within one plane), the segments cross when they meet at one
/// of a few sampled times. Computed in double; finite for every finite input.
template <class Scalar>
SegmentCrossing segments_cross_during_motion(const Vec3<Scalar>& p0, const Vec3<Scalar>& p1,
                                             const Vec3<Scalar>& q0, const Vec3<Scalar>& q1,
                                             const Vec3<Scalar>& P0, const Vec3<Scalar>& P1,
                                             const Vec3<Scalar>& Q0, const Vec3<Scalar>& Q1,
                                             double tolerance = 1e-6) {
  using V3 = Vec3<double>;
  const V3 a0 = p0.template cast<double>(), a1 = p1.template cast<double>();
  const V3 b0 = q0.template cast<double>(), b1 = q1.template cast<double>();
  const V3 da0 = P0.template cast<double>() - a0, da1 = P1.template cast<double>() - a1;
  const V3 db0 = Q0.template cast<double>() - b0, db1 = Q1.template cast<double>() - b1;
  // V(t) = r(t) . (e1(t) x e2(t)), each factor linear in t
  const V3 r0 = b0 - a0, dr = db0 - da0;
  const V3 e10 = a1 - a0, de1 = da1 - da0;
  const V3 e20 = b1 - b0, de2 = db1 - db0;
  const V3 x00 = e10.cross(e20), x10 = de1.cross(e20), x01 = e10.cross(de2), x11 = de1.cross(de2);
  double c[4] = {r0.dot(x00), dr.dot(x00) + r0.dot(x10 + x01), dr.dot(x10 + x01) + r0.dot(x11),
                 dr.dot(x11)};
  SegmentCrossing out;
  auto meets_at = [&](double t, double tol) {
    const V3 pa = a0 + t * da0, pb = a1 + t * da1, qa = b0 + t * db0, qb = b1 + t * db1;
    const double len2 = std::max((pb - pa).squaredNorm(), (qb - qa).squaredNorm());
    return closest_points<double>(pa, pb, qa, qb).distance_squared <= tol * tol * len2;
  };
  // scale of V: |r| |e1| |e2| over the motion, to recognise a V that vanishes throughout
  const double lr = std::max(r0.norm(), (r0 + dr).norm()) + 1e-300;
  const double l1 = std::max(e10.norm(), (e10 + de1).norm());
  const double l2 = std::max(e20.norm(), (e20 + de2).norm());
  const double scale = lr * l1 * l2;
  if (!(scale > 0) || !std::isfinite(scale)) return out;
  const double flat = 1e-12 * scale;
  if (std::abs(c[0]) <= flat && std::abs(c[1]) <= flat && std::abs(c[2]) <= flat &&
      std::abs(c[3]) <= flat) {
    for (double t : {0.25, 0.5, 0.75, 1.0})
      if (meets_at(t, std::max(tolerance, 1e-9))) return {true, t};
    return out;
  }
  // monotone pieces of V on [0, 1]: split at the roots of V' = c1 + 2 c2 t + 3 c3 t^2
  double cuts[4] = {0, 1, 1, 1};
  int nc = 1;
  const double qa = 3 * c[3], qb = 2 * c[2], qc = c[1];
  auto add_cut = [&](double t) {
    if (t > 0 && t < 1) cuts[nc++] = t;
  };
  if (std::abs(qa) > 1e-300) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc > 0) {
      const double sq = std::sqrt(disc);
      const double k = -0.5 * (qb + (qb < 0 ? -sq : sq));  // stable quadratic roots
      const double t1 = k / qa, t2 = k != 0 ? qc / k : t1;
      add_cut(std::min(t1, t2));
      add_cut(std::max(t1, t2));
    }
  } else if (std::abs(qb) > 1e-300) {
    add_cut(-qc / qb);
  }
  cuts[nc++] = 1;  // in increasing order: 0, the stationary points (smaller first), 1
  for (int k = 0; k + 1 < nc; ++k) {
    const double ta = cuts[k], tb = cuts[k + 1];
    const double fa = detail::cubic(c, ta), fb = detail::cubic(c, tb);
    if (!((fa < 0 && fb > 0) || (fa > 0 && fb < 0))) continue;
    const double t = detail::cubic_root(c, ta, tb);
    if (meets_at(t, std::max(tolerance, 1e-9))) return {true, t};
  }
  return out;
}

}  // namespace abcm
