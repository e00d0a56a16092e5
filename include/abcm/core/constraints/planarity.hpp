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
/// Gradient (Eq. 16-19 in the simplified form of docs/equations.md): with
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
    const Fit f = fit(x.middleCols(first, count));
    if (!f.defined) return -max_mean_squared_distance;
    return f.mean_sq - max_mean_squared_distance;
  }

  /// \f$ C_4 \f$ and its gradient into the 3 x N matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    const auto P = x.middleCols(first, count);
    const Fit f = fit(P);
    if (!f.defined) {
      g.setZero();
      return -max_mean_squared_distance;
    }
    for (Index j = 0; j < count; ++j)
      g.col(j) = f.gradient(P.col(j == 0 ? count - 1 : j - 1), P.col(j),
                            P.col(j + 1 == count ? 0 : j + 1));
    return f.mean_sq - max_mean_squared_distance;
  }

  /// @brief Rigid projection (Eq. 1 with inverse masses; used by the solver when
  /// `settings.compliance` is 0), with exactly the operations of project_pbd() with
  /// evaluate() but without storing the gradient: a satisfied chain costs two
  /// passes over its points, a violated one four.
  template <class X, class W>
  ProjectionResult<Scalar> project(X& x, const W& w) const {
    using std::isfinite;
    auto P = x.middleCols(first, count);
    const Fit f = fit(P);
    ProjectionResult<Scalar> result;
    if (!f.defined) return result;
    const Scalar c = f.mean_sq - max_mean_squared_distance;
    if (!(c > Scalar(0))) return result;  // satisfied (or NaN)
    result.violation = c;
    Scalar denom(0);
    for (Index j = 0; j < count; ++j)
      denom += w[first + j] * f.gradient(P.col(j == 0 ? count - 1 : j - 1), P.col(j),
                                         P.col(j + 1 == count ? 0 : j + 1))
                                  .squaredNorm();
    if (!(denom > detail::min_projection_denominator<Scalar>())) return result;
    const Scalar step = -settings.strength * c / denom;
    if (!isfinite(step)) return result;
    // Move point j with the gradient at the positions before this projection:
    // keep the original of the previous point and of point 0.
    const Vec3<Scalar> first_point = P.col(0);
    Vec3<Scalar> prev = P.col(count - 1);
    for (Index j = 0; j < count; ++j) {
      const Vec3<Scalar> cur = P.col(j);
      const Vec3<Scalar> g =
          f.gradient(prev, cur, j + 1 == count ? first_point : Vec3<Scalar>(P.col(j + 1)));
      P.col(j) += (step * w[first + j]) * g;
      prev = cur;
    }
    result.moved = true;
    return result;
  }

 private:
  // The plane fit shared by value(), evaluate() and project(): mean point, unit
  // shoelace normal and the second moments M = sum r r^T of r = p - m, from which
  // \sum_i s_i^2 = n^T M n and v = \sum_i s_i r_i = M n.
  struct Fit {
    bool defined = false;
    Vec3<Scalar> m;
    Vec3<Scalar> nh;       // unit normal
    Vec3<Scalar> u;        // (I - nh nh^T) v / |n_p|
    Scalar mean_sq{0};     // (1/N) sum_i s_i^2
    Scalar two_over_n{0};  // 2 / N

    // (2/N) (u x c_j + s_j nh), c_j = p_{j-1} - p_{j+1} (docs/equations.md form of Eq. 16-19).
    template <class A, class B, class C>
    Vec3<Scalar> gradient(const A& prev, const B& cur, const C& next) const {
      const Vec3<Scalar> cj = prev - next;
      return two_over_n * (u.cross(cj) + nh.dot(cur - m) * nh);
    }
  };

  template <class P>
  Fit fit(const P& points) const {
    using std::sqrt;
    Fit f;
    if (count < 3) return f;  // no polygon, no plane
    f.m = mean_point(points);
    Vec3<Scalar> n = Vec3<Scalar>::Zero();
    Scalar xx(0), xy(0), xz(0), yy(0), yz(0), zz(0);  // the 6 distinct entries of M
    detail::for_each_centred_edge(points, f.m,
                                  [&](const Vec3<Scalar>& prev, const Vec3<Scalar>& r) {
                                    n += prev.cross(r);
                                    xx += r.x() * r.x();
                                    xy += r.x() * r.y();
                                    xz += r.x() * r.z();
                                    yy += r.y() * r.y();
                                    yz += r.y() * r.z();
                                    zz += r.z() * r.z();
                                  });
    Eigen::Matrix<Scalar, 3, 3> M;
    M << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    const Scalar nn = n.squaredNorm();
    if (!(nn > detail::tiny_squared_norm<Scalar>())) return f;
    const Scalar len_n = sqrt(nn);
    f.nh = n / len_n;
    const Vec3<Scalar> v = M * f.nh;
    f.mean_sq = f.nh.dot(v) / Scalar(count);
    f.u = (v - f.nh * f.nh.dot(v)) / len_n;
    f.two_over_n = Scalar(2) / Scalar(count);
    f.defined = true;
    return f;
  }
};

}  // namespace abcm
