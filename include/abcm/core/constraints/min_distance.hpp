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
  using Scalar = Scalar_;
  static constexpr int arity = 2;

  std::array<Index, 2> particles{};     ///< store indices of the two points
  Scalar min_distance = Scalar(0);      ///< \f$ d_{min} \f$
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
};

}  // namespace abcm
