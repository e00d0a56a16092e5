// SPDX-License-Identifier: BSD-3-Clause
/// @file writhe.hpp
/// @brief Writhe of a closed polygon (Sec. IV, Eq. 11-12): exact value, status,
/// the Calugareanu-White-Fuller route and the analytic gradient.
///
/// Every function takes any Eigen expression with 3 rows whose columns are the
/// vertices of a closed polygon (the last vertex connects back to the first).
///
/// - writhe(P): the exact discrete Gauss integral of Eq. (11), evaluated per pair
///   of segments as a solid angle (Klenin & Langowski 2000), O(N^2);
/// - writhe_with_status(P): the same value and whether it is defined (a
///   self-intersecting chain has no writhe);
/// - writhe_cwf(P): Eq. (12), Wr = Lk - Tw with a virtual companion curve;
/// - writhe_gradient(P, G), writhe_and_gradient(P, G): the analytic gradient,
///   O(N) (see writhe_gradient());
/// - gauss_linking_integral(A, B), linking_number(A, B): the linking of two closed polygons.
///
/// Sign convention exactly as Eq. (11) prints it,
/// \f$ Wr = \frac{1}{4\pi}\oint\oint (dr_1 \times dr_2) \cdot \frac{r_1 - r_2}{|r_1 - r_2|^3} \f$:
/// a right-handed coil has positive writhe.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "../config.hpp"
#include "detail/writhe_kernels.hpp"
#include "polygon.hpp"
#include "segment.hpp"

namespace abcm {

/// Whether a writhe value is defined.
enum class WritheStatus {
  Ok,                      ///< a simple closed polygon: the value is exact
  NearlySelfIntersecting,  ///< non-adjacent segments closer than the tolerance: ill-conditioned
  SelfIntersecting,  ///< non-adjacent segments touch or cross: writhe undefined (value finite)
  TooFewPoints,      ///< fewer than 4 distinct-enough points: writhe 0
  NonFinite          ///< a coordinate is NaN or infinite: value 0
};

/// Human-readable name of a WritheStatus.
inline const char* to_string(WritheStatus s) {
  switch (s) {
    case WritheStatus::Ok:
      return "ok";
    case WritheStatus::NearlySelfIntersecting:
      return "nearly self-intersecting";
    case WritheStatus::SelfIntersecting:
      return "self-intersecting";
    case WritheStatus::TooFewPoints:
      return "too few points";
    case WritheStatus::NonFinite:
    default:
      return "non-finite input";
  }
}

/// @brief A writhe value together with whether it is defined.
template <class Scalar>
struct WritheResult {
  Scalar value = Scalar(0);                ///< writhe (Eq. 11); always finite
  WritheStatus status = WritheStatus::Ok;  ///< whether `value` is defined
  /// Smallest distance between two non-adjacent segments over the mean segment
  /// length (infinite when there are no such pairs).
  Scalar clearance = std::numeric_limits<Scalar>::infinity();
  /// True when the value is defined (status Ok or NearlySelfIntersecting).
  bool defined() const {
    return status == WritheStatus::Ok || status == WritheStatus::NearlySelfIntersecting;
  }
};

/// @brief Options of writhe_with_status().
template <class Scalar>
struct WritheOptions {
  /// Relative clearance (distance of non-adjacent segments / mean segment length)
  /// below which a chain is reported NearlySelfIntersecting.
  Scalar near_tolerance = Scalar(1e-3);
  /// Relative clearance at or below which it is reported SelfIntersecting.
  Scalar touch_tolerance = Scalar(64) * std::numeric_limits<Scalar>::epsilon();
};

namespace detail {

template <class S>
constexpr bool is_fast_writhe_scalar() {
  return std::is_same_v<S, double> || std::is_same_v<S, float>;
}

/// Centres and scales P to unit RMS radius into the thread-local coordinate buffer
/// (x, y, z each N + 1 long, point N = point 0). Returns false for a point cloud of
/// zero extent or non-finite input.
template <class Derived>
bool load_unit_coordinates(const Eigen::MatrixBase<Derived>& P, const double*& x, const double*& y,
                           const double*& z) {
  const Index n = P.cols();
  const std::size_t m = static_cast<std::size_t>(n) + 1;
  double* c = writhe_workspace().reserve_coords(3 * m);
  double mx = 0, my = 0, mz = 0;
  for (Index k = 0; k < n; ++k) {
    mx += double(P(0, k));
    my += double(P(1, k));
    mz += double(P(2, k));
  }
  mx /= double(n);
  my /= double(n);
  mz /= double(n);
  double r2 = 0;
  for (Index k = 0; k < n; ++k) {
    const double ex = double(P(0, k)) - mx, ey = double(P(1, k)) - my, ez = double(P(2, k)) - mz;
    c[k] = ex;
    c[m + k] = ey;
    c[2 * m + k] = ez;
    r2 += ex * ex + ey * ey + ez * ez;
  }
  if (!(r2 > 0.0) || !std::isfinite(r2)) return false;
  const double inv = 1.0 / std::sqrt(r2 / double(n));
  for (std::size_t k = 0; k < 3 * m; ++k)
    c[k] *= inv;
  c[n] = c[0];
  c[m + n] = c[m];
  c[2 * m + n] = c[2 * m];
  x = c;
  y = c + m;
  z = c + 2 * m;
  return true;
}

}  // namespace detail

/// @brief Exact writhe of a closed polygon: the Gauss integral of Eq. (11) evaluated
/// exactly for every pair of segments as a solid angle (Klenin & Langowski 2000).
///
/// \f$ Wr = \frac{1}{4\pi}\sum_{i \ne j} I_{ij} \f$ with \f$ I_{ij} \f$ the Gauss integral over
/// segments i and j (see detail/writhe_kernels.hpp). For float and double the sum
/// is computed in double precision by an allocation-free kernel (one sqrt per
/// point pair, no transcendental call per segment pair, N(N-3)/2 pairs); other
/// scalar types (e.g. Eigen::AutoDiffScalar) use a generic two-atan2 form.
/// Invariant under translation, rotation, uniform scaling, start point and
/// orientation reversal; changes sign under mirroring. Always finite: fewer
/// than 4 points, a collapsed or non-finite chain give 0; for a
/// self-intersecting chain (where writhe is undefined) it returns a finite
/// value; use writhe_with_status() to find out.
/// @param P 3 x N vertices of a closed polygon.
template <class Derived>
ScalarOf<Derived> writhe(const Eigen::MatrixBase<Derived>& P) {
  using S = ScalarOf<Derived>;
  ABCM_ASSERT(P.rows() == 3, "abcm::writhe needs a 3 x N matrix");
  const Index n = P.cols();
  if (n < 4) return S(0);
  if constexpr (detail::is_fast_writhe_scalar<S>()) {
    const double *x, *y, *z;
    if (!detail::load_unit_coordinates(P, x, y, z)) return S(0);
    const double h = detail::writhe_half_angle_sum(x, y, z, n);
    const double wr = -h / double(EIGEN_PI);
    return std::isfinite(wr) ? S(wr) : S(0);
  } else {
    const Vec3<S> m = mean_point(P);
    return detail::writhe_generic<S>((P.colwise() - m).eval());
  }
}

/// @brief Writhe (Eq. 11) and whether it is defined: the smallest distance between
/// non-adjacent segments, relative to the mean segment length, is compared with
/// `options` (an extra O(N^2) pass, about as costly as writhe() itself).
///
/// Repeated points (zero-length segments) are allowed: such a segment contributes
/// nothing to Eq. (11), and its neighbours count as adjacent across it.
template <class Derived>
WritheResult<ScalarOf<Derived>> writhe_with_status(
    const Eigen::MatrixBase<Derived>& P, const WritheOptions<ScalarOf<Derived>>& options = {}) {
  using S = ScalarOf<Derived>;
  ABCM_ASSERT(P.rows() == 3, "abcm::writhe_with_status needs a 3 x N matrix");
  WritheResult<S> result;
  if (!P.allFinite()) {
    result.status = WritheStatus::NonFinite;
    return result;
  }
  const Index n = P.cols();
  // Distinct consecutive points (a zero-length segment is dropped from the pair test).
  const double scale = std::max(double(1), double(P.cwiseAbs().maxCoeff()));
  const double tiny = 1e-14 * scale;
  std::vector<Index> keep;
  keep.reserve(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) {
    const Index prev = keep.empty() ? -1 : keep.back();
    if (prev < 0 || (P.col(k) - P.col(prev)).template cast<double>().norm() > tiny)
      keep.push_back(k);
  }
  while (keep.size() > 1 &&
         (P.col(keep.back()) - P.col(keep.front())).template cast<double>().norm() <= tiny)
    keep.pop_back();
  const Index m = static_cast<Index>(keep.size());
  if (m < 4) {
    result.status = WritheStatus::TooFewPoints;
    return result;
  }
  result.value = writhe(P);
  Points3<double> Q(3, m);
  for (Index k = 0; k < m; ++k)
    Q.col(k) = P.col(keep[static_cast<std::size_t>(k)]).template cast<double>();
  const double mean_length = arc_length(Q) / double(m);
  double best = std::numeric_limits<double>::infinity();
  for (Index i = 0; i + 2 < m; ++i) {
    const Index jmax = i == 0 ? m - 2 : m - 1;
    for (Index j = i + 2; j <= jmax; ++j) {
      const double d2 = segment_distance_squared<double>(Q.col(i), Q.col(i + 1), Q.col(j),
                                                         Q.col(j + 1 == m ? 0 : j + 1));
      if (d2 < best) best = d2;
    }
  }
  const double clearance = std::sqrt(best) / mean_length;
  result.clearance = S(clearance);
  if (!(clearance > double(options.touch_tolerance)))
    result.status = WritheStatus::SelfIntersecting;
  else if (clearance < double(options.near_tolerance))
    result.status = WritheStatus::NearlySelfIntersecting;
  return result;
}

namespace detail {

/// @brief The calling thread's scratch of indicatrix_area_gradient(), at least 7 n doubles:
/// grown when a longer chain needs it, never shrunk (reserve it up front with
/// reserve_writhe_workspace() so that the first violation of a bound allocates nothing).
inline double* indicatrix_scratch(Index n) {
  thread_local std::vector<double> buf;
  const std::size_t need = 7 * static_cast<std::size_t>(n);
  if (buf.size() < need) buf.resize(need);
  return buf.data();
}

/// @brief Gradient of the tangent-indicatrix area (see writhe_gradient()) into G,
/// scaled by `factor`. Zero-length segments are skipped (their neighbours meet
/// across them); a fold-back (antiparallel consecutive segments, a
/// self-intersection) contributes nothing.
template <class Derived, class DerivedG>
void indicatrix_area_gradient(const Eigen::MatrixBase<Derived>& P,
                              const Eigen::MatrixBase<DerivedG>& G_, double factor) {
  auto& G = const_cast<Eigen::MatrixBase<DerivedG>&>(G_);
  using S = ScalarOf<Derived>;
  const Index n = P.cols();
  G.setZero();
  if (n < 4 || !P.allFinite()) return;
  const std::size_t m = static_cast<std::size_t>(n);
  double* t = indicatrix_scratch(n);  // unit tangents, 3 per segment
  double* inv_len = t + 3 * m;        // 1 / |a_k| (0 for a skipped segment)
  double* h = inv_len + m;            // h_k, 3 per segment: (t_next x t_k) / (1 + t_k . t_next)
  // Length scale for "zero-length".
  double scale2 = 0;
  Index valid = 0;
  for (Index k = 0; k < n; ++k) {
    const Index k1 = k + 1 == n ? 0 : k + 1;
    const double ax = double(P(0, k1)) - double(P(0, k)), ay = double(P(1, k1)) - double(P(1, k)),
                 az = double(P(2, k1)) - double(P(2, k));
    const double l2 = ax * ax + ay * ay + az * az;
    t[3 * k] = ax;
    t[3 * k + 1] = ay;
    t[3 * k + 2] = az;
    inv_len[k] = l2;
    scale2 = l2 > scale2 ? l2 : scale2;
  }
  const double tiny2 = 1e-28 * scale2;
  for (Index k = 0; k < n; ++k) {
    const double l2 = inv_len[k];
    if (l2 > tiny2) {
      const double il = 1.0 / std::sqrt(l2);
      inv_len[k] = il;
      t[3 * k] *= il;
      t[3 * k + 1] *= il;
      t[3 * k + 2] *= il;
      ++valid;
    } else {
      inv_len[k] = 0.0;
    }
  }
  if (valid < 2) return;
  Index first = 0;
  while (inv_len[first] == 0.0)
    ++first;
  // h for each valid segment k and the next valid segment after it.
  Index k = first;
  for (Index count = 0; count < valid; ++count) {
    Index next = k + 1 == n ? 0 : k + 1;
    while (inv_len[next] == 0.0)
      next = next + 1 == n ? 0 : next + 1;
    const double* tk = t + 3 * k;
    const double* tn = t + 3 * next;
    const double c = 1.0 + tk[0] * tn[0] + tk[1] * tn[1] + tk[2] * tn[2];
    const double f = c > 1e-12 ? 1.0 / c : 0.0;
    h[3 * k] = (tn[1] * tk[2] - tn[2] * tk[1]) * f;
    h[3 * k + 1] = (tn[2] * tk[0] - tn[0] * tk[2]) * f;
    h[3 * k + 2] = (tn[0] * tk[1] - tn[1] * tk[0]) * f;
    // dA/da_k gets h_k / |a_k| ; dA/da_next gets h_k / |a_next|.
    for (int d = 0; d < 3; ++d) {
      const double gk = h[3 * k + d] * inv_len[k] * factor;
      const double gn = h[3 * k + d] * inv_len[next] * factor;
      // a_k = p_{k+1} - p_k
      const Index k1 = k + 1 == n ? 0 : k + 1;
      const Index n1 = next + 1 == n ? 0 : next + 1;
      G(d, k1) += S(gk);
      G(d, k) -= S(gk);
      G(d, n1) += S(gn);
      G(d, next) -= S(gn);
    }
    k = next;
  }
}

}  // namespace detail

/// @brief Analytic gradient of writhe() with respect to every point, into the 3 x N
/// matrix `G` (column k = dWr/dp_k). O(N).
///
/// By Fuller's theorem the writhe of a closed curve equals, up to an even
/// integer that only changes when the curve passes through itself, \f$ A/2\pi - 1 \f$,
/// where A is the signed area enclosed by the tangent indicatrix (here the
/// spherical polygon of the unit segment directions \f$ t_k \f$). So the gradient is
/// local: with \f$ h_k = \frac{t_{k+1} \times t_k}{1 + t_k \cdot t_{k+1}} \f$,
/// \f$ \partial Wr / \partial a_k = \frac{1}{2\pi} \frac{h_k + h_{k-1}}{|a_k|} \f$ for
/// \f$ a_k = p_{k+1} - p_k \f$, and \f$ \partial Wr/\partial p_k = \partial Wr/\partial a_{k-1} -
/// \partial Wr/\partial a_k \f$. Exactly the derivative of the O(N^2) sum of writhe()
/// (checked in the tests against finite differences and automatic differentiation).
/// Finite for every input: zero-length segments are skipped, a fold-back (two
/// consecutive antiparallel segments, a self-intersection) contributes nothing,
/// non-finite input gives a zero gradient.
template <class Derived, class DerivedG>
void writhe_gradient(const Eigen::MatrixBase<Derived>& P, const Eigen::MatrixBase<DerivedG>& G) {
  ABCM_ASSERT(P.rows() == 3 && G.rows() == 3 && G.cols() == P.cols(),
              "abcm::writhe_gradient: P and G must both be 3 x N");
  detail::indicatrix_area_gradient(P, G, 1.0 / (2.0 * double(EIGEN_PI)));
}

/// @brief Sizes the calling thread's scratch of writhe() and writhe_gradient() for chains of
/// up to `n` points, so that later calls on such chains in this thread allocate nothing.
inline void reserve_writhe_workspace(Index n) {
  detail::indicatrix_scratch(n);
  detail::writhe_workspace().reserve_coords(3 * (static_cast<std::size_t>(n) + 1));
  detail::writhe_workspace().reserve(detail::half_angle_workspace_size(n));
}

/// @brief Writhe modulo 2 by Fuller's local formula, in \f$ (-1, 1] \f$, O(N).
///
/// \f$ Wr \equiv A/2\pi - 1 \pmod 2 \f$ with A the signed area enclosed by the tangent
/// indicatrix (the spherical polygon of the unit segment directions, each turn
/// a great-circle arc), computed as a fan of van Oosterom-Strackee triangles.
/// writhe(P) - writhe_mod2(P) is an even integer that changes only when the
/// chain passes through itself: a strand-passage detector, and with a cached
/// integer an O(N) exact update of the writhe (see docs/writhe.md).
/// Zero-length segments are skipped; fewer than 2 directions give 0.
template <class Derived>
ScalarOf<Derived> writhe_mod2(const Eigen::MatrixBase<Derived>& P) {
  using S = ScalarOf<Derived>;
  ABCM_ASSERT(P.rows() == 3, "abcm::writhe_mod2 needs a 3 x N matrix");
  const Index n = P.cols();
  if (n < 4 || !P.allFinite()) return S(0);
  Points3<double> t(3, n);
  Index m = 0;
  double scale2 = 0;
  for (Index k = 0; k < n; ++k)
    scale2 = std::max(
        scale2, (P.col(k + 1 == n ? 0 : k + 1) - P.col(k)).template cast<double>().squaredNorm());
  for (Index k = 0; k < n; ++k) {
    const Vec3<double> a = (P.col(k + 1 == n ? 0 : k + 1) - P.col(k)).template cast<double>();
    const double l2 = a.squaredNorm();
    if (l2 > 1e-28 * scale2) t.col(m++) = a / std::sqrt(l2);
  }
  if (m < 2) return S(0);
  // Fan centre: the axis direction farthest from every antipode -t_k.
  Vec3<double> c = Vec3<double>::UnitZ();
  double best = -1;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      Vec3<double> e = Vec3<double>::Zero();
      e[axis] = sign;
      double worst = 2;
      for (Index k = 0; k < m; ++k)
        worst = std::min(worst, 1.0 + e.dot(t.col(k)));
      if (worst > best) {
        best = worst;
        c = e;
      }
    }
  double area = 0;  // sum of signed triangle solid angles (c, t_k, t_k+1), mod 4 pi
  for (Index k = 0; k < m; ++k) {
    const Vec3<double> a = t.col(k), b = t.col(k + 1 == m ? 0 : k + 1);
    const double num = c.dot(a.cross(b));
    const double den = 1.0 + c.dot(a) + c.dot(b) + a.dot(b);
    area += 2.0 * std::atan2(num, den);
  }
  const double two_pi = 2.0 * double(EIGEN_PI);
  double w = area / two_pi - 1.0;
  w -= 2.0 * std::floor((w + 1.0) / 2.0);  // into [-1, 1)
  if (w <= -1.0) w += 2.0;                 // into (-1, 1]
  return S(w);
}

/// @brief Exact writhe of a moving chain in O(N) per update: Fuller's local part
/// (writhe_mod2()) plus an even integer carried over from the previous value,
/// with an exact O(N^2) writhe() every `resync_interval` updates.
///
/// Between resyncs the value is the representative of writhe_mod2() + 2m
/// closest to the previous value, which is the exact writhe as long as the chain
/// moves continuously (|change| < 1 per update) and does not pass through
/// itself; a strand passage (which changes Wr by 2 and is invisible to any local
/// formula) is corrected at the next resync. Keep the minimum-distance guard on,
/// or call invalidate() after a jump. For one chain; not thread-safe.
template <class Scalar>
class WritheTracker {
 public:
  /// @param resync_interval exact O(N^2) evaluation every this many updates (>= 1).
  explicit WritheTracker(int resync_interval = 16)
      : interval_(resync_interval < 1 ? 1 : resync_interval) {}

  /// Writhe of P (same chain, moved since the last call).
  template <class Derived>
  Scalar update(const Eigen::MatrixBase<Derived>& P) {
    if (!valid_ || ++since_ >= interval_) {
      value_ = writhe(P);
      since_ = 0;
      valid_ = true;
      resynced_ = true;
      return value_;
    }
    const Scalar w = writhe_mod2(P);
    using std::round;
    value_ = w + Scalar(2) * round((value_ - w) / Scalar(2));
    resynced_ = false;
    return value_;
  }
  /// Forces an exact evaluation at the next update().
  void invalidate() { valid_ = false; }
  /// The last value returned by update().
  Scalar value() const { return value_; }
  /// True when the last update() was an exact O(N^2) evaluation.
  bool resynced() const { return resynced_; }

 private:
  int interval_;
  int since_ = 0;
  bool valid_ = false;
  bool resynced_ = false;
  Scalar value_ = Scalar(0);
};

/// @brief writhe() and writhe_gradient() together; returns the writhe.
template <class Derived, class DerivedG>
ScalarOf<Derived> writhe_and_gradient(const Eigen::MatrixBase<Derived>& P,
                                      const Eigen::MatrixBase<DerivedG>& G) {
  writhe_gradient(P, G);
  return writhe(P);
}

/// @brief The Gauss linking integral of two closed polygons A (3 x N) and B (3 x M),
/// \f$ \frac{1}{4\pi}\oint_A\oint_B \frac{(r_A - r_B) \cdot (dr_A \times dr_B)}{|r_A - r_B|^3} \f$,
/// evaluated exactly per segment pair as a solid angle (the kernel of writhe(), Klenin &
/// Langowski 2000), O(N M), in double precision.
///
/// For two disjoint closed curves it is an integer, the linking number (up to rounding;
/// see linking_number()): +1 for a right-handed Hopf link, 0 when one curve can be pulled
/// away from the other. Sign: reversing either polygon flips it, swapping them does not.
/// Zero-length segments contribute nothing; non-finite input or fewer than 2 points in
/// either polygon give 0.
template <class DerivedA, class DerivedB>
double gauss_linking_integral(const Eigen::MatrixBase<DerivedA>& A,
                              const Eigen::MatrixBase<DerivedB>& B) {
  ABCM_ASSERT(A.rows() == 3 && B.rows() == 3, "abcm::gauss_linking_integral needs 3 x N inputs");
  const Index n = A.cols(), m = B.cols();
  if (n < 2 || m < 2 || !A.allFinite() || !B.allFinite()) return 0.0;
  double half_sum = 0;
  for (Index i = 0; i < n; ++i) {
    const Vec3<double> pi = A.col(i).template cast<double>(),
                       pi1 = A.col(i + 1 == n ? 0 : i + 1).template cast<double>(), ai = pi1 - pi;
    for (Index j = 0; j < m; ++j) {
      const Vec3<double> pj = B.col(j).template cast<double>(),
                         pj1 = B.col(j + 1 == m ? 0 : j + 1).template cast<double>(), aj = pj1 - pj;
      half_sum +=
          detail::pair_half_solid_angle<double>(pj - pi, pj1 - pi, pj1 - pi1, pj - pi1, ai, aj);
    }
  }
  const double lk = -half_sum / (2.0 * double(EIGEN_PI));
  return std::isfinite(lk) ? lk : 0.0;
}

/// @brief A linking number: the Gauss linking integral rounded, with its distance from the
/// integer (small for well-separated curves; near 0.5 when the curves nearly touch).
struct LinkingNumber {
  long value = 0;         ///< Lk, an integer
  double residual = 0.0;  ///< |integral - value|
};

/// @brief Linking number of two disjoint closed polygons (gauss_linking_integral() rounded).
template <class DerivedA, class DerivedB>
LinkingNumber linking_number(const Eigen::MatrixBase<DerivedA>& A,
                             const Eigen::MatrixBase<DerivedB>& B) {
  const double lk = gauss_linking_integral(A, B);
  const double r = std::round(lk);
  return {static_cast<long>(r), std::abs(lk - r)};
}

/// @brief Result of writhe_cwf(): the terms of Eq. (12).
template <class Scalar>
struct CwfWrithe {
  Scalar writhe = Scalar(0);  ///< Wr = Lk - Tw (Eq. 12)
  Scalar twist = Scalar(0);   ///< Tw of the ribbon spanned by the curve and its companion
  long linking_number = 0;    ///< Lk of the curve and its companion (an integer)
  /// Distance of the computed Gauss linking integral from the integer Lk (a
  /// check: well below 0.5 when the companion is close enough).
  Scalar linking_residual = Scalar(0);
  WritheStatus status = WritheStatus::Ok;  ///< Ok, or why the value is 0
};

/// @brief Writhe by the Calugareanu-White-Fuller theorem, \f$ Wr = Lk - Tw \f$ (Eq. 12),
/// with a virtual companion curve \f$ \gamma' \f$.
///
/// The companion is the curve offset by a small distance along a normal field
/// built by discrete parallel transport of a normal around the polygon (the
/// minimal rotation taking \f$ t_{k-1} \f$ to \f$ t_k \f$ at each vertex), plus a uniform
/// rotation that closes it. Parallel transport has no twist, so
/// \f$ Tw = -h/2\pi \f$ with \f$ h \in (-\pi, \pi] \f$ the holonomy angle (an O(N) local
/// quantity); the linking number \f$ Lk(\gamma, \gamma') \f$ is the Gauss integral of
/// the two polygons (exact per segment pair, rounded to the integer it must
/// be). Agrees with writhe() to rounding error (tested to 1e-9). O(N^2) like
/// writhe(), with four times as many pairs: prefer writhe() for a single value;
/// the split is useful when Lk is known (it cannot change while the chain does
/// not pass through itself), making Wr = Lk - Tw an O(N) update.
/// Zero-length segments are dropped first. A fold-back or too few points give
/// status TooFewPoints / SelfIntersecting and writhe 0.
template <class Derived>
CwfWrithe<ScalarOf<Derived>> writhe_cwf(const Eigen::MatrixBase<Derived>& P) {
  using S = ScalarOf<Derived>;
  ABCM_ASSERT(P.rows() == 3, "abcm::writhe_cwf needs a 3 x N matrix");
  CwfWrithe<S> out;
  if (!P.allFinite()) {
    out.status = WritheStatus::NonFinite;
    return out;
  }
  // Centred, unit-RMS copy without zero-length segments.
  const Index n0 = P.cols();
  if (n0 < 4) {
    out.status = WritheStatus::TooFewPoints;
    return out;
  }
  Points3<double> Q0 = P.template cast<double>();
  const Vec3<double> mean = Q0.rowwise().mean();
  Q0.colwise() -= mean;
  const double rms = std::sqrt(Q0.colwise().squaredNorm().mean());
  if (!(rms > 0.0)) {
    out.status = WritheStatus::TooFewPoints;
    return out;
  }
  Q0 /= rms;
  std::vector<Index> keep;
  for (Index k = 0; k < n0; ++k)
    if (keep.empty() || (Q0.col(k) - Q0.col(keep.back())).norm() > 1e-14) keep.push_back(k);
  while (keep.size() > 1 && (Q0.col(keep.back()) - Q0.col(keep.front())).norm() <= 1e-14)
    keep.pop_back();
  const Index n = static_cast<Index>(keep.size());
  if (n < 4) {
    out.status = WritheStatus::TooFewPoints;
    return out;
  }
  Points3<double> Q(3, n);
  for (Index k = 0; k < n; ++k)
    Q.col(k) = Q0.col(keep[static_cast<std::size_t>(k)]);
  auto next = [n](Index k) { return k + 1 == n ? Index(0) : k + 1; };
  Points3<double> t(3, n);
  double min_len = std::numeric_limits<double>::infinity();
  for (Index k = 0; k < n; ++k) {
    const Vec3<double> a = Q.col(next(k)) - Q.col(k);
    const double len = a.norm();
    min_len = std::min(min_len, len);
    t.col(k) = a / len;
  }
  // Minimal rotation taking unit a to unit b, applied to v.
  auto transport = [](const Vec3<double>& a, const Vec3<double>& b, const Vec3<double>& v) {
    const double c = a.dot(b);
    const Vec3<double> w = a.cross(b);
    return Vec3<double>(v * c + w.cross(v) + w * (w.dot(v) / (1.0 + c)));
  };
  for (Index k = 0; k < n; ++k)
    if (t.col(k).dot(t.col(next(k))) < -1.0 + 1e-12) {
      out.status = WritheStatus::SelfIntersecting;  // fold-back: overlapping segments
      return out;
    }
  // Parallel-transported normals nu_k on each segment.
  Points3<double> nu(3, n);
  {
    const Vec3<double> t0 = t.col(0);
    Vec3<double> e = std::abs(t0.x()) < 0.9 ? Vec3<double>::UnitX() : Vec3<double>::UnitY();
    nu.col(0) = (e - t0 * t0.dot(e)).normalized();
  }
  for (Index k = 1; k < n; ++k) {
    Vec3<double> v = transport(t.col(k - 1), t.col(k), nu.col(k - 1));
    v -= t.col(k) * t.col(k).dot(v);
    nu.col(k) = v.normalized();
  }
  const Vec3<double> back = transport(t.col(n - 1), t.col(0), nu.col(n - 1));
  const double holonomy =
      std::atan2(t.col(0).dot(nu.col(0).cross(back)), nu.col(0).dot(back));  // nu_0 -> back
  // Close the frame: rotate nu_k about t_k by -holonomy * k / n.
  Points3<double> u(3, n);
  for (Index k = 0; k < n; ++k) {
    const double phi = -holonomy * double(k) / double(n);
    const Vec3<double> tk = t.col(k), v = nu.col(k);
    u.col(k) = v * std::cos(phi) + tk.cross(v) * std::sin(phi);
  }
  out.twist = S(-holonomy / (2.0 * double(EIGEN_PI)));
  // Companion offset: a small fraction of the shortest segment and the clearance.
  double clearance = std::numeric_limits<double>::infinity();
  for (Index i = 0; i + 2 < n; ++i)
    for (Index j = i + 2; j <= (i == 0 ? n - 2 : n - 1); ++j)
      clearance = std::min(clearance, segment_distance_squared<double>(Q.col(i), Q.col(i + 1),
                                                                       Q.col(j), Q.col(next(j))));
  clearance = std::sqrt(clearance);
  if (!(clearance > 1e-12)) {
    out.status = WritheStatus::SelfIntersecting;
    return out;
  }
  const double eps = 0.05 * std::min(min_len, clearance);
  Points3<double> C(3, n);
  for (Index k = 0; k < n; ++k) {
    // Vertex k joins segments k-1 and k: offset along the mean of their normals.
    const Vec3<double> w = u.col(k == 0 ? n - 1 : k - 1) + u.col(k);
    const double wn = w.norm();
    C.col(k) = Q.col(k) + eps * (wn > 1e-9 ? Vec3<double>(w / wn) : Vec3<double>(u.col(k)));
  }
  const double lk = gauss_linking_integral(Q, C);
  const double lk_int = std::round(lk);
  out.linking_number = static_cast<long>(lk_int);
  out.linking_residual = S(std::abs(lk - lk_int));
  out.writhe = S(lk_int + holonomy / (2.0 * double(EIGEN_PI)));
  if (clearance < 1e-3 * min_len) out.status = WritheStatus::NearlySelfIntersecting;
  return out;
}

}  // namespace abcm
