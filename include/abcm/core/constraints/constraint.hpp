// SPDX-License-Identifier: BSD-3-Clause
/// @file constraint.hpp
/// @brief What every constraint kind shares, and the requirements a constraint
/// type meets to plug into abcm::Solver.
///
/// A constraint kind is a small value type (see distance.hpp for the simplest):
///
/// @code
/// struct MyConstraint {
///   using Scalar = double;                 // scalar type
///   static constexpr int arity = 2;        // particles involved, or Eigen::Dynamic
///   abcm::ConstraintSettings<Scalar> settings;  // strength c_s, compliance
///   abcm::ConstraintKind kind() const;     // Equality, LessEqual (C <= 0), GreaterEqual (C >= 0)
///   abcm::Index size() const;              // number of particles (== arity when fixed)
///   abcm::Index particle(abcm::Index k) const;  // store index of the k-th particle
///   template <class X> Scalar value(const X& x) const;  // C(x), x: 3 x M positions
///   // C(x) and its gradient, column k = dC/dp_particle(k); g is 3 x size().
///   template <class X, class G> Scalar evaluate(const X& x, G& g) const;
/// };
/// @endcode
///
/// Constraints read positions by global particle index, so one type serves
/// boundary components, skeletons and the attachments between them. They never
/// return NaN: degenerate geometry yields a finite value and a zero (or finite)
/// gradient, which the solver skips.
#pragma once

#include <Eigen/Core>

#include "../config.hpp"

namespace abcm {

/// Which side of zero satisfies a constraint.
enum class ConstraintKind {
  Equality,     ///< satisfied when C = 0
  LessEqual,    ///< satisfied when C <= 0 (projected only while C > 0)
  GreaterEqual  ///< satisfied when C >= 0 (projected only while C < 0)
};

/// @brief How hard a constraint is enforced.
template <class Scalar>
struct ConstraintSettings {
  /// Strength \f$ c_s \in [0, 1] \f$ of Eq. (1): the fraction of the correction applied per
  /// projection (PBD). Ignored when `compliance` > 0.
  Scalar strength = Scalar(1);
  /// XPBD compliance \f$ \alpha \f$ (inverse stiffness, units of C^2 per energy); 0 = rigid
  /// (plain PBD with `strength`). With compliance the solver accumulates a Lagrange
  /// multiplier per constraint and solve() call, and the result is independent of
  /// the iteration count.
  Scalar compliance = Scalar(0);
};

/// @brief Amount by which a constraint value `c` of the given kind is violated (>= 0).
template <class Scalar>
Scalar violation(ConstraintKind kind, Scalar c) {
  switch (kind) {
    case ConstraintKind::LessEqual:
      return c > Scalar(0) ? c : Scalar(0);
    case ConstraintKind::GreaterEqual:
      return c < Scalar(0) ? -c : Scalar(0);
    case ConstraintKind::Equality:
    default:
      return c < Scalar(0) ? -c : c;
  }
}

/// True when a constraint of kind `kind` with value `c` needs no projection.
template <class Scalar>
bool is_satisfied(ConstraintKind kind, Scalar c) {
  switch (kind) {
    case ConstraintKind::LessEqual:
      return !(c > Scalar(0));
    case ConstraintKind::GreaterEqual:
      return !(c < Scalar(0));
    case ConstraintKind::Equality:
    default:
      return c == Scalar(0);
  }
}

}  // namespace abcm
