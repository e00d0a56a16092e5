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
/// `x` is a 3 x M matrix of all positions (M >= every particle index), `g` a
/// 3 x size() matrix (fixed-size for a fixed arity, an `Eigen::Ref` otherwise)
/// whose every column `evaluate` must write. `value` and `evaluate` must return
/// the same C. Write constants as `Scalar(k)` so that the type also works with
/// `Eigen::AutoDiffScalar` (the tests check gradients that way).
///
/// Optionally a type may also provide a closed-form rigid projection, which
/// the solver then calls instead of evaluate() whenever `settings.compliance`
/// is 0 (it must apply exactly Eq. 1 with inverse masses, see
/// project_pbd(); it is where a kind can skip a satisfied inequality cheaply):
///
/// @code
///   template <class X, class W> abcm::ProjectionResult<Scalar> project(X& x, const W& w) const;
/// @endcode
///
/// and, on top of project(), a pairwise form the solver tries first for two
/// consecutive rigid constraints of the type. It either projects both, with
/// exactly the result of `project` on this constraint and then on `next`
/// (both violated and moved; raising `max_violation` to their violations), and
/// returns true, or touches nothing and returns false:
///
/// @code
///   template <class X, class W>
///   bool project_pair(const MyConstraint& next, X& x, const W& w, Scalar& max_violation) const;
/// @endcode
///
/// Constraints read positions by global particle index, so one type serves
/// boundary components, skeletons and the attachments between them. They never
/// return NaN: degenerate geometry yields a finite value and a zero (or finite)
/// gradient, which the solver skips.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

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
  /// The same settings in scalar `Other`.
  template <class Other>
  ConstraintSettings<Other> cast() const {
    return {Other(strength), Other(compliance)};
  }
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

/// @brief Outcome of projecting one constraint (see project_pbd()).
template <class Scalar>
struct ProjectionResult {
  /// Violation before the projection (violation() of the kind and value; 0 = satisfied).
  Scalar violation = Scalar(0);
  /// True when points were moved (false if satisfied, all involved points are
  /// pinned, or the gradient vanishes).
  bool moved = false;
};

/// @brief \f$ \sum_k w_{p_k} |\nabla_{p_k} C|^2 \f$, the denominator of Eq. (1) generalised
/// with inverse masses, for the 3 x n gradient `g` of constraint `c`.
template <class C, class W, class G>
typename C::Scalar weighted_gradient_norm(const C& c, const W& w, const G& g) {
  using Scalar = typename C::Scalar;
  Scalar denom(0);
  for (Index k = 0; k < g.cols(); ++k)
    denom += w[c.particle(k)] * g.col(k).squaredNorm();
  return denom;
}

/// @brief Moves every particle of `c` by \f$ \Delta p_k = \mathrm{step}\; w_{p_k} \nabla_{p_k} C
/// \f$.
template <class C, class X, class W, class G>
void apply_gradient_step(const C& c, X& x, const W& w, const G& g, typename C::Scalar step) {
  for (Index k = 0; k < g.cols(); ++k) {
    const Index p = c.particle(k);
    x.col(p) += (step * w[p]) * g.col(k);
  }
}

namespace detail {
/// Smallest denominator of Eq. (1) the solver divides by; below it nothing can move.
template <class Scalar>
constexpr Scalar min_projection_denominator() {
  return Eigen::NumTraits<Scalar>::epsilon() * Eigen::NumTraits<Scalar>::epsilon();
}
}  // namespace detail

/// @brief The rigid (PBD) projection of Eq. (1) generalised with inverse masses,
/// \f$ \Delta p_k = -c_s\, w_{p_k} \frac{C}{\sum_j w_{p_j} |\nabla_{p_j} C|^2} \nabla_{p_k} C \f$,
/// given the value `value` and the 3 x size() gradient `g` of constraint `c`.
///
/// Does nothing when `c` is satisfied, when every involved particle is pinned
/// (w = 0) or the gradient vanishes, or when the step would not be finite.
/// @return the violation before the projection and whether points moved.
template <class C, class X, class W, class G>
ProjectionResult<typename C::Scalar> project_pbd(const C& c, X& x, const W& w, const G& g,
                                                 typename C::Scalar value) {
  using Scalar = typename C::Scalar;
  ProjectionResult<Scalar> result;
  result.violation = violation(c.kind(), value);
  if (!(result.violation > Scalar(0))) return result;  // satisfied (or NaN: never propagate it)
  const Scalar denom = weighted_gradient_norm(c, w, g);
  if (!(denom > detail::min_projection_denominator<Scalar>())) return result;
  const Scalar step = -c.settings.strength * value / denom;
  using std::isfinite;
  if (!isfinite(step)) return result;
  apply_gradient_step(c, x, w, g, step);
  result.moved = true;
  return result;
}

namespace detail {
template <class C, class = void>
struct meets_constraint_requirements : std::false_type {};
template <class C>
struct meets_constraint_requirements<
    C, std::void_t<
           typename C::Scalar, decltype(C::arity), decltype(std::declval<const C&>().settings),
           decltype(std::declval<const C&>().kind()), decltype(std::declval<const C&>().size()),
           decltype(std::declval<const C&>().particle(Index(0)))>>
    : std::bool_constant<
          std::is_same_v<std::decay_t<decltype(std::declval<const C&>().kind())>, ConstraintKind>> {
};

template <class C, class X, class W, class = void>
struct has_pair_projection : std::false_type {};
template <class C, class X, class W>
struct has_pair_projection<C, X, W,
                           std::void_t<decltype(std::declval<const C&>().project_pair(
                               std::declval<const C&>(), std::declval<X&>(),
                               std::declval<const W&>(), std::declval<typename C::Scalar&>()))>>
    : std::true_type {};

template <class C, class X, class W, class = void>
struct has_rigid_projection : std::false_type {};
template <class C, class X, class W>
struct has_rigid_projection<C, X, W,
                            std::void_t<decltype(std::declval<const C&>().project(
                                std::declval<X&>(), std::declval<const W&>()))>> : std::true_type {
};
}  // namespace detail

/// @brief True when `C` has the members the solver needs (Scalar, arity, settings,
/// kind(), size(), particle(k)); value() and evaluate() are templates and are
/// checked when the solver instantiates them.
template <class C>
constexpr bool is_constraint_v = detail::meets_constraint_requirements<C>::value;

}  // namespace abcm
