// SPDX-License-Identifier: BSD-3-Clause
/// @file turning_function.hpp
/// @brief Turning-function distance between two closed polygons (Arkin et al. 1991),
/// used to classify a garment and to align its template (Sec. VI, "Polygon matching").
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "../core/config.hpp"

namespace abcm {

/// @brief Result of turning_function_distance(): the distance and the alignment that achieves it.
template <class Scalar>
struct TurningFunctionMatch {
  /// \f$ \min_{t,\theta} \left( \int_0^1 (\Theta_A(s + t) - \Theta_B(s) + \theta)^2 ds
  /// \right)^{1/2} \f$ with both polygons scaled to unit perimeter (radians; 0 for similar
  /// polygons).
  Scalar distance = Scalar(0);
  /// Rotation \f$ \theta \f$ (radians, counter-clockwise) that turns A onto B.
  Scalar rotation = Scalar(0);
  /// Start shift t in [0, 1): arc-length position on A (unit perimeter) matched to the
  /// start of B's parametrisation.
  Scalar shift = Scalar(0);
  /// Reference points: vertex `reference_a` of A corresponds to vertex `reference_b` of B
  /// (the pair of polygon vertices whose alignment gives the optimum, \f$ t_r, v_r \f$ in Sec. VI).
  Index reference_a = 0;
  Index reference_b = 0;  ///< see `reference_a`
};

namespace detail {

/// Turning function of a closed polygon: breakpoints s_i (unit perimeter, s_0 = 0) and the
/// cumulative tangent angle of each edge. Zero-length edges are dropped. Counter-clockwise
/// order is required (the caller fixes it).
template <class Scalar>
struct TurningFunction {
  std::vector<Scalar> s;      // start of each edge, ascending in [0, 1)
  std::vector<Scalar> angle;  // tangent angle of each edge (cumulative, continuous)
  std::vector<Index> vertex;  // polygon vertex at the start of each edge
};

template <class Derived>
TurningFunction<typename Derived::Scalar> turning_function(const Eigen::MatrixBase<Derived>& P) {
  using S = typename Derived::Scalar;
  using std::atan2;
  const Index n = P.cols();
  TurningFunction<S> tf;
  S perimeter(0);
  std::vector<S> lengths;
  std::vector<Index> starts;
  std::vector<S> dirs;
  for (Index i = 0; i < n; ++i) {
    const Eigen::Matrix<S, 2, 1> e = P.col((i + 1) % n) - P.col(i);
    const S l = e.norm();
    if (!(l > S(0))) continue;
    lengths.push_back(l);
    starts.push_back(i);
    dirs.push_back(atan2(e.y(), e.x()));
    perimeter += l;
  }
  if (lengths.size() < 3 || !(perimeter > S(0)))
    throw std::invalid_argument("abcm::turning_function_distance: polygon needs >= 3 edges");
  S acc(0), angle = dirs[0];
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    if (k > 0) {
      S turn = dirs[k] - dirs[k - 1];
      while (turn > S(EIGEN_PI))
        turn -= S(2 * EIGEN_PI);
      while (turn <= -S(EIGEN_PI))
        turn += S(2 * EIGEN_PI);
      angle += turn;
    }
    tf.s.push_back(acc / perimeter);
    tf.angle.push_back(angle);
    tf.vertex.push_back(starts[k]);
    acc += lengths[k];
  }
  return tf;
}

/// Value of a turning function at s in [0, 2) (periodic with a 2 pi step per turn).
template <class S>
S turning_value(const TurningFunction<S>& tf, S s) {
  S offset(0);
  if (s >= S(1)) {
    s -= S(1);
    offset = S(2 * EIGEN_PI);
  }
  const auto it = std::upper_bound(tf.s.begin(), tf.s.end(), s);
  const std::size_t k = it == tf.s.begin() ? 0 : std::size_t(it - tf.s.begin()) - 1;
  return tf.angle[k] + offset;
}

/// Signed area of a 2 x N polygon (positive when counter-clockwise).
template <class Derived>
typename Derived::Scalar signed_area_2d(const Eigen::MatrixBase<Derived>& P) {
  using S = typename Derived::Scalar;
  const Index n = P.cols();
  S a(0);
  for (Index i = 0; i < n; ++i) {
    const Index j = (i + 1) % n;
    a += P(0, i) * P(1, j) - P(0, j) * P(1, i);
  }
  return a / S(2);
}

}  // namespace detail

/// @brief Turning-function distance between the closed 2 x N polygons A and B (Arkin,
/// Chew, Huttenlocher, Kedem and Mitchell 1991), invariant to translation, scale
/// (both are normalised to unit perimeter), rotation and the choice of start vertex.
///
/// The optimal rotation for a shift t is the mean difference of the turning functions, and
/// the optimal shift lies where a breakpoint of A meets one of B, so all m n such shifts
/// are tried, each in O(m + n). Clockwise polygons are reversed first; repeated vertices
/// are ignored.
/// @throws std::invalid_argument if a polygon has fewer than 3 edges of non-zero length or
/// non-finite coordinates.
template <class DerivedA, class DerivedB>
TurningFunctionMatch<typename DerivedA::Scalar> turning_function_distance(
    const Eigen::MatrixBase<DerivedA>& A, const Eigen::MatrixBase<DerivedB>& B) {
  using S = typename DerivedA::Scalar;
  if (A.rows() != 2 || B.rows() != 2 || !A.allFinite() || !B.allFinite())
    throw std::invalid_argument("abcm::turning_function_distance: need finite 2 x N polygons");
  Eigen::Matrix<S, 2, Eigen::Dynamic> a = A, b = B.template cast<S>();
  const bool flip_a = detail::signed_area_2d(a) < S(0);
  const bool flip_b = detail::signed_area_2d(b) < S(0);
  if (flip_a) a = a.rowwise().reverse().eval();
  if (flip_b) b = b.rowwise().reverse().eval();
  const auto ta = detail::turning_function(a);
  const auto tb = detail::turning_function(b);
  TurningFunctionMatch<S> best;
  best.distance = std::numeric_limits<S>::infinity();
  std::vector<S> cuts;
  cuts.reserve(ta.s.size() + tb.s.size() + 2);
  for (std::size_t i = 0; i < ta.s.size(); ++i)
    for (std::size_t j = 0; j < tb.s.size(); ++j) {
      S t = ta.s[i] - tb.s[j];
      if (t < S(0)) t += S(1);
      // breakpoints of f(s) = Theta_A(s + t) - Theta_B(s) on [0, 1)
      cuts.clear();
      for (S sa : ta.s) {
        S c = sa - t;
        if (c < S(0)) c += S(1);
        cuts.push_back(c);
      }
      for (S sb : tb.s)
        cuts.push_back(sb);
      cuts.push_back(S(1));
      std::sort(cuts.begin(), cuts.end());
      S mean(0), sq(0), prev(0);
      for (S c : cuts) {
        const S w = c - prev;
        if (w > S(0)) {
          const S mid = prev + w / S(2);
          const S f = detail::turning_value(ta, mid + t) - detail::turning_value(tb, mid);
          mean += w * f;
          sq += w * f * f;
        }
        prev = c;
      }
      using std::sqrt;
      const S d2 = sq - mean * mean;
      const S d = sqrt(d2 > S(0) ? d2 : S(0));
      if (d < best.distance) {
        best.distance = d;
        best.rotation = -mean;
        best.shift = t;
        best.reference_a = ta.vertex[i];
        best.reference_b = tb.vertex[j];
      }
    }
  // report references in the caller's vertex order
  if (flip_a) best.reference_a = A.cols() - 1 - best.reference_a;
  if (flip_b) best.reference_b = B.cols() - 1 - best.reference_b;
  // rotation into (-pi, pi]
  while (best.rotation > S(EIGEN_PI))
    best.rotation -= S(2 * EIGEN_PI);
  while (best.rotation <= -S(EIGEN_PI))
    best.rotation += S(2 * EIGEN_PI);
  return best;
}

}  // namespace abcm
