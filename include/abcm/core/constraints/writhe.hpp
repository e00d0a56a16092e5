// SPDX-License-Identifier: BSD-3-Clause
/// @file writhe.hpp
/// @brief C3: bound on the entanglement (writhe) of a closed chain (Eq. 13).
#pragma once

#include "../geometry/writhe.hpp"
#include "constraint.hpp"

namespace abcm {

/// @brief Writhe constraint \f$ C_3(p) = |Wr(p)| - d_{Wr} \le 0 \f$ (Eq. 13) over the `count`
/// consecutive particles from `first`, a closed chain.
///
/// Wr is the exact writhe of Eq. (11) (writhe(), O(N^2)); its gradient is
/// \f$ \nabla C_3 = \mathrm{sign}(Wr)\, \nabla Wr \f$ with the O(N) analytic writhe
/// gradient (writhe_gradient()). At Wr = 0 the gradient is zero (C_3 < 0 there
/// for any positive bound). The value is finite for every input, also for
/// self-intersecting chains where writhe is undefined (keep the minimum-distance
/// guard of Sec. IV on, as add_abcm_constraints() does). The default bound 0.25
/// is that of Sec. VIII-B.
template <class Scalar_>
struct WritheConstraint {
  /// Scalar type (float, double; value() also works with Eigen::AutoDiffScalar).
  using Scalar = Scalar_;
  /// A range of particles.
  static constexpr int arity = Eigen::Dynamic;

  Index first = 0;                      ///< store index of the chain's first point
  Index count = 0;                      ///< number of points N (>= 4 for a non-zero writhe)
  Scalar max_writhe = Scalar(0.25);     ///< \f$ d_{Wr} \f$ (Eq. 13), >= 0
  ConstraintSettings<Scalar> settings;  ///< strength and compliance
  /// Longest move of a point in one rigid projection, in mean segment lengths
  /// (see project(); 0 = the unlimited step of Eq. 1).
  Scalar max_step = Scalar(0.1);

  /// Inequality C3 <= 0.
  ConstraintKind kind() const { return ConstraintKind::LessEqual; }
  /// N.
  Index size() const { return count; }
  /// first + k.
  Index particle(Index k) const { return first + k; }

  /// \f$ C_3 \f$ at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    using std::abs;
    return abs(writhe(x.middleCols(first, count))) - max_writhe;
  }

  /// \f$ C_3 \f$ and its gradient \f$ \mathrm{sign}(Wr) \nabla Wr \f$ into the 3 x N matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    const auto P = x.middleCols(first, count);
    const Scalar wr = writhe(P);
    writhe_gradient(P, g);
    if (wr < Scalar(0))
      g = -g;
    else if (!(wr > Scalar(0)))
      g.setZero();
    return (wr < Scalar(0) ? -wr : wr) - max_writhe;
  }

  /// @brief Rigid projection (Eq. 1 with inverse masses): computes the writhe
  /// first and the gradient only while the bound is violated.
  ///
  /// Eq. (1) linearises a quantity that is far from linear (a coil's writhe
  /// gradient is small, so the full step is long) and a long step can carry one
  /// strand through another, which flips the writhe by 2 instead of uncoiling.
  /// So the step is shortened until no point moves farther than `max_step` times
  /// the chain's mean segment length (0 disables the limit); repeated
  /// projections then uncoil gradually.
  template <class X, class W>
  ProjectionResult<Scalar> project(X& x, const W& w) const {
    const auto P = x.middleCols(first, count);
    const Scalar wr = writhe(P);
    const Scalar c = (wr < Scalar(0) ? -wr : wr) - max_writhe;
    ProjectionResult<Scalar> result;
    result.violation = c > Scalar(0) ? c : Scalar(0);
    if (!(c > Scalar(0))) return result;
    Points3<Scalar>& buffer = gradient_buffer();  // grown once, never shrunk
    if (buffer.cols() < count) buffer.resize(3, count);
    auto g = buffer.leftCols(count);
    writhe_gradient(P, g);
    if (wr < Scalar(0)) g = -g;
    const Scalar denom = weighted_gradient_norm(*this, w, g);
    if (!(denom > detail::min_projection_denominator<Scalar>())) return result;
    Scalar step = -settings.strength * c / denom;
    if (max_step > Scalar(0)) {
      Scalar longest(0);
      for (Index k = 0; k < count; ++k) {
        const Scalar d = w[first + k] * g.col(k).norm();
        if (d > longest) longest = d;
      }
      const Scalar limit = max_step * arc_length(P) / Scalar(count);
      const Scalar reach = (step < Scalar(0) ? -step : step) * longest;
      if (reach > limit) step *= limit / reach;
    }
    using std::isfinite;
    if (!isfinite(step)) return result;
    apply_gradient_step(*this, x, w, g, step);
    result.moved = true;
    return result;
  }

  /// @brief Sizes the calling thread's gradient workspaces for this chain (Solver::add()
  /// calls it): the first projection that violates the bound then allocates nothing in the
  /// thread that added the constraint (another thread grows its own once).
  void reserve_workspace() const {
    Points3<Scalar>& buffer = gradient_buffer();
    if (buffer.cols() < count) buffer.resize(3, count);
    reserve_writhe_workspace(count);
  }

 private:
  static Points3<Scalar>& gradient_buffer() {
    thread_local Points3<Scalar> buffer;
    return buffer;
  }
};

}  // namespace abcm
