// SPDX-License-Identifier: BSD-3-Clause
/// @file connectedness.hpp
/// @brief C5: connectedness of a skeleton end point to the centre of its opening (Eq. 21-23).
#pragma once

#include <cmath>

#include "../geometry/polygon.hpp"
#include "constraint.hpp"

namespace abcm {

/// @brief Connectedness constraint \f$ C_5(p, q_1) = |m_p - q_1| - d_c = 0 \f$ (Eq. 21) between the
/// mean \f$ m_p \f$ of the `count` consecutive boundary points from `first` and the skeleton end
/// point \f$ q_1 \f$ (`end_point`).
///
/// Gradients (Eq. 22-23): \f$ \nabla_{q_1} C_5 = -\frac{m_p - q_1}{|m_p - q_1|} \f$ and
/// \f$ \nabla_{p_i} C_5 = \frac{m_p - q_1}{N |m_p - q_1|} \f$. Particles are ordered boundary
/// points first (k = 0..N-1), then the end point (k = N).
/// With the paper's default \f$ d_c = 0 \f$ the end point sits on the opening's centre. An end
/// point on the centre has no direction to move in: C = -d_c and a zero gradient (satisfied
/// for d_c = 0), never NaN.
template <class Scalar_>
struct ConnectednessConstraint {
  /// The scalar type (float or double).
  using Scalar = Scalar_;
  /// Number of points the constraint couples: any (Eigen::Dynamic), set per instance.
  static constexpr int arity = Eigen::Dynamic;

  Index first = 0;                      ///< store index of the opening's first boundary point
  Index count = 0;                      ///< number of boundary points N (>= 1)
  Index end_point = 0;                  ///< store index of the skeleton end point \f$ q_1 \f$
  Scalar distance = Scalar(0);          ///< \f$ d_c \f$ (m), 0 in the paper
  ConstraintSettings<Scalar> settings;  ///< strength and compliance

  /// Equality C5 = 0 (Eq. 21).
  ConstraintKind kind() const { return ConstraintKind::Equality; }
  /// N + 1.
  Index size() const { return count + 1; }
  /// Boundary point `first + k` for k < N, the end point for k = N.
  Index particle(Index k) const { return k < count ? first + k : end_point; }

  /// \f$ C_5 \f$ at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    const Vec3<Scalar> d = mean_point(x.middleCols(first, count)) - x.col(end_point);
    const Scalar sq = d.squaredNorm();
    if (!(sq > detail::tiny_squared_norm<Scalar>())) return -distance;
    using std::sqrt;
    return sqrt(sq) - distance;
  }

  /// \f$ C_5 \f$ and its gradient (Eq. 22-23) into the 3 x (N + 1) matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    using std::sqrt;
    const Vec3<Scalar> d = mean_point(x.middleCols(first, count)) - x.col(end_point);
    const Scalar sq = d.squaredNorm();
    if (!(sq > detail::tiny_squared_norm<Scalar>())) {
      g.setZero();
      return -distance;
    }
    const Scalar len = sqrt(sq);
    const Vec3<Scalar> u = d / len;
    const Vec3<Scalar> per_point = u / Scalar(count);
    for (Index i = 0; i < count; ++i)
      g.col(i) = per_point;
    g.col(count) = -u;
    return len - distance;
  }
};

}  // namespace abcm
