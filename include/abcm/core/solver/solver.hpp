// SPDX-License-Identifier: BSD-3-Clause
/// @file solver.hpp
/// @brief The generic position-based (PBD / XPBD) Gauss-Seidel solver.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "../constraints/constraint.hpp"
#include "../geometry/particle_store.hpp"

namespace abcm {

/// @brief Options of one Solver::solve() call.
template <class Scalar>
struct SolverSettings {
  /// Maximum number of Gauss-Seidel sweeps over all constraints.
  int iterations = 10;
  /// Stop early once a whole sweep found no violation above this value
  /// (the largest |C| of an equality, or the amount an inequality is violated).
  /// 0 runs all `iterations` unless a sweep finds nothing at all to project.
  Scalar tolerance = Scalar(0);
  /// Time step used to scale XPBD compliance (\f$ \tilde\alpha = \alpha / \Delta t^2 \f$).
  Scalar time_step = Scalar(1) / Scalar(30);
  /// Measure the exact maximum violation before and after solving (two extra
  /// evaluation passes). Off, SolverStatistics::max_violation_before is the
  /// largest violation the first sweep met and `max_violation_after` the last sweep's.
  bool measure = true;
};

/// @brief What one Solver::solve() call did.
template <class Scalar>
struct SolverStatistics {
  Scalar max_violation_before = Scalar(0);  ///< largest violation before solving
  Scalar max_violation_after = Scalar(0);   ///< largest violation after solving
  int iterations = 0;                       ///< sweeps performed
  std::size_t projections = 0;              ///< constraint projections that moved points
};

namespace detail {
/// True when T is one of Ts.
template <class T, class... Ts>
constexpr bool is_one_of() {
  return (std::is_same_v<T, Ts> || ...);
}
/// True when constraint type C has a `reserve_workspace() const` member.
template <class C, class = void>
struct has_reserve_workspace : std::false_type {};
template <class C>
struct has_reserve_workspace<C, std::void_t<decltype(std::declval<const C&>().reserve_workspace())>>
    : std::true_type {};
}  // namespace detail

/// @brief Gauss-Seidel position-based solver over a fixed list of constraint types.
///
/// Each constraint is projected by Eq. (1) generalised with inverse masses,
/// \f$ \Delta p_i = -c_s\, w_i \frac{C}{\sum_j w_j |\nabla_{p_j} C|^2} \nabla_{p_i} C \f$,
/// or by the XPBD update when its compliance is positive. Inequalities are
/// projected only while violated. Constraints are stored by type in a
/// `std::tuple<std::vector<Cs>...>`: a sweep visits the types in the order of
/// the template arguments, and each type's constraints in insertion order, so
/// results are deterministic and the inner loop has no virtual call.
///
/// Any type meeting the requirements in constraint.hpp plugs in, including
/// user-defined ones. All types must share one `Scalar`.
/// @tparam Constraints the constraint types this solver holds.
template <class... Constraints>
class Solver {
  static_assert(sizeof...(Constraints) >= 1, "abcm::Solver needs at least one constraint type");

 public:
  /// Scalar type shared by all constraint types.
  using Scalar = typename std::tuple_element_t<0, std::tuple<Constraints...>>::Scalar;
  static_assert((is_constraint_v<Constraints> && ...),
                "abcm::Solver: a constraint type lacks a member of the requirements in "
                "constraint.hpp (Scalar, arity, settings, kind(), size(), particle(k))");
  static_assert((std::is_same_v<Scalar, typename Constraints::Scalar> && ...),
                "abcm::Solver: all constraint types must use the same Scalar");
  /// 3 x M positions of all particles.
  using Positions = Points3<Scalar>;
  /// M inverse masses (0 = pinned).
  using InverseMasses = VecX<Scalar>;

  /// True when this solver holds constraints of type `C`.
  template <class C>
  static constexpr bool holds = detail::is_one_of<C, Constraints...>();

  /// @brief Adds a constraint; its type must be one of `Constraints`. Constraints of
  /// one type are projected in the order they were added. A constraint type with a
  /// `reserve_workspace() const` member (WritheConstraint) sizes its scratch here, so that
  /// solving allocates nothing.
  template <class C>
  void add(const C& constraint) {
    static_assert(holds<C>, "abcm::Solver::add: this solver does not hold that constraint type");
    ABCM_ASSERT(constraint.size() >= 1, "a constraint needs at least one particle");
    for (Index k = 0; k < constraint.size(); ++k) {
      const Index p = constraint.particle(k);
      ABCM_ASSERT(p >= 0, "abcm::Solver::add: negative particle index");
      if (p + 1 > particles_needed_) particles_needed_ = p + 1;
    }
    std::get<std::vector<C>>(constraints_).push_back(constraint);
    if constexpr (detail::has_reserve_workspace<C>::value) constraint.reserve_workspace();
  }

  /// @brief All constraints of type `C`, in projection order (mutable: change strengths
  /// and parameters freely; to add constraints use add(), which also records the
  /// particles they need).
  template <class C>
  std::vector<C>& constraints() {
    static_assert(holds<C>, "abcm::Solver::constraints: type not held");
    return std::get<std::vector<C>>(constraints_);
  }
  /// All constraints of type `C`, in projection order.
  template <class C>
  const std::vector<C>& constraints() const {
    static_assert(holds<C>, "abcm::Solver::constraints: type not held");
    return std::get<std::vector<C>>(constraints_);
  }

  /// Total number of constraints of all types.
  std::size_t size() const {
    return std::apply([](const auto&... v) { return (v.size() + ... + std::size_t(0)); },
                      constraints_);
  }

  /// Removes every constraint.
  void clear() {
    std::apply([](auto&... v) { (v.clear(), ...); }, constraints_);
    particles_needed_ = 0;
  }

  /// Calls `f(constraint)` for every constraint, in projection order.
  template <class F>
  void for_each(F&& f) {
    std::apply([&](auto&... v) { (for_each_in(v, f), ...); }, constraints_);
  }
  /// Calls `f(constraint)` for every constraint, in projection order.
  template <class F>
  void for_each(F&& f) const {
    std::apply([&](const auto&... v) { (for_each_in(v, f), ...); }, constraints_);
  }

  /// Largest violation of any constraint at positions `x` (0 when all are satisfied).
  Scalar max_violation(const Positions& x) const {
    Scalar worst(0);
    for_each([&](const auto& c) {
      const Scalar v = violation(c.kind(), c.value(x));
      if (v > worst) worst = v;
    });
    return worst;
  }

  /// @brief Solves the constraints on `x` with inverse masses `w` (0 = pinned).
  /// @param x 3 x M positions, modified in place; every particle index used by a
  ///        constraint must be < M.
  /// @param w M inverse masses.
  SolverStatistics<Scalar> solve(Positions& x, const InverseMasses& w,
                                 const SolverSettings<Scalar>& settings = {}) {
    return solve(x, w, settings, [](Positions&) {});
  }

  /// @brief solve() that calls `after_sweep(x)` after every Gauss-Seidel sweep (before the
  /// convergence test), for a step that must hold between sweeps, such as NonPenetration's
  /// limit on how far the sweep moved the points (models/non_penetration.hpp).
  template <class AfterSweep>
  SolverStatistics<Scalar> solve(Positions& x, const InverseMasses& w,
                                 const SolverSettings<Scalar>& settings, AfterSweep&& after_sweep) {
    ABCM_ASSERT(w.size() == x.cols(), "abcm::Solver::solve: one inverse mass per particle");
    ABCM_ASSERT(particles_needed_ <= x.cols(),
                "abcm::Solver::solve: a constraint refers to a particle outside x");
    SolverStatistics<Scalar> stats;
    if (settings.measure) stats.max_violation_before = max_violation(x);
    reset_multipliers();
    const Scalar dt = settings.time_step > Scalar(0) ? settings.time_step : Scalar(1);
    const Scalar inv_dt2 = Scalar(1) / (dt * dt);
    Scalar sweep_max(0);
    for (int it = 0; it < settings.iterations; ++it) {
      sweep_max = Scalar(0);
      std::size_t moved = 0;
      sweep(x, w, inv_dt2, sweep_max, moved);
      after_sweep(x);
      stats.projections += moved;
      ++stats.iterations;
      if (!settings.measure && it == 0) stats.max_violation_before = sweep_max;
      if (moved == 0 || sweep_max <= settings.tolerance) break;
    }
    stats.max_violation_after = settings.measure ? max_violation(x) : sweep_max;
    return stats;
  }

  /// Solves the constraints on the positions of `store` with its inverse masses.
  SolverStatistics<Scalar> solve(ParticleStore<Scalar>& store,
                                 const SolverSettings<Scalar>& settings = {}) {
    return solve(store.positions(), store.inverse_masses(), settings);
  }

  /// @brief One Gauss-Seidel sweep over all constraints (no statistics passes, no
  /// XPBD multiplier reset): the inner loop of solve(), exposed for benchmarks
  /// and for callers that interleave their own steps.
  ///
  /// XPBD multipliers keep accumulating over successive iterate() calls until
  /// solve() or reset_multipliers() clears them (call it at the start of each
  /// time step when driving the sweeps yourself).
  /// @param x 3 x M positions, modified in place.
  /// @param w M inverse masses (0 = pinned).
  /// @param time_step time step scaling the XPBD compliance; <= 0 is treated as 1.
  /// @return the largest violation met during the sweep.
  Scalar iterate(Positions& x, const InverseMasses& w, Scalar time_step = Scalar(1) / Scalar(30)) {
    ABCM_ASSERT(w.size() == x.cols(), "abcm::Solver::iterate: one inverse mass per particle");
    ABCM_ASSERT(particles_needed_ <= x.cols(),
                "abcm::Solver::iterate: a constraint refers to a particle outside x");
    const Scalar dt = time_step > Scalar(0) ? time_step : Scalar(1);
    Scalar sweep_max(0);
    std::size_t moved = 0;
    sweep(x, w, Scalar(1) / (dt * dt), sweep_max, moved);
    return sweep_max;
  }

  /// Clears the XPBD Lagrange multipliers (solve() does this at its start).
  void reset_multipliers() {
    std::apply(
        [&](auto&... lambdas) {
          std::size_t k = 0;
          ((lambdas.assign(group_size(k++), Scalar(0))), ...);
        },
        multipliers_);
  }

  /// @brief Number of particles the constraints need: one more than the largest
  /// particle index of any constraint added (0 when there is none). solve() and
  /// iterate() check it against the positions they are given.
  Index particles_needed() const { return particles_needed_; }

 private:
  template <class V, class F>
  static void for_each_in(V& v, F& f) {
    for (auto& c : v)
      f(c);
  }

  std::size_t group_size(std::size_t k) const {
    std::size_t result = 0, i = 0;
    std::apply([&](const auto&... v) { ((result = (i++ == k ? v.size() : result)), ...); },
               constraints_);
    return result;
  }

  void sweep(Positions& x, const InverseMasses& w, Scalar inv_dt2, Scalar& sweep_max,
             std::size_t& moved) {
    sweep_group<0>(x, w, inv_dt2, sweep_max, moved);
  }

  template <std::size_t I>
  void sweep_group(Positions& x, const InverseMasses& w, Scalar inv_dt2, Scalar& sweep_max,
                   std::size_t& moved) {
    if constexpr (I < sizeof...(Constraints)) {
      auto& group = std::get<I>(constraints_);
      auto& lambdas = std::get<I>(multipliers_);
      if (lambdas.size() != group.size()) lambdas.assign(group.size(), Scalar(0));
      if (!group.empty())
        sweep_range(group.data(), lambdas.data(), group.size(), x, w, inv_dt2, sweep_max, moved);
      sweep_group<I + 1>(x, w, inv_dt2, sweep_max, moved);
    }
  }

  // The inner loop over one type's constraints, kept out of line so that the
  // caller's context does not crowd the registers of the hot loop.
  template <class C>
  EIGEN_DONT_INLINE void sweep_range(const C* cs, Scalar* ls, std::size_t n, Positions& x,
                                     const InverseMasses& w, Scalar inv_dt2, Scalar& sweep_max,
                                     std::size_t& moved) {
    // Locals whose address is never taken (results come back by value), so they
    // stay in registers whatever the projections store.
    Scalar local_max = sweep_max;
    std::size_t local_moved = moved;
    std::size_t k = 0;
    if constexpr (detail::has_pair_projection<C, Positions, InverseMasses>::value) {
      // A local view of x: its data pointer cannot alias the points it stores to.
      Eigen::Map<Positions> xm(x.data(), 3, x.cols());
      for (; k + 1 < n; k += 2) {
        Scalar pair_max = local_max;
        const bool rigid = !(cs[k].settings.compliance > Scalar(0)) &
                           !(cs[k + 1].settings.compliance > Scalar(0));  // one branch
        if (rigid && cs[k].project_pair(cs[k + 1], xm, w, pair_max)) {
          local_max = pair_max;
          local_moved += 2;
        } else {
          const ProjectionResult<Scalar> r0 = project_out_of_line(cs[k], x, w, inv_dt2, ls[k]);
          const ProjectionResult<Scalar> r1 =
              project_out_of_line(cs[k + 1], x, w, inv_dt2, ls[k + 1]);
          if (r0.violation > local_max) local_max = r0.violation;
          if (r1.violation > local_max) local_max = r1.violation;
          local_moved += (r0.moved ? 1u : 0u) + (r1.moved ? 1u : 0u);
        }
      }
    }
    for (; k < n; ++k) {
      const ProjectionResult<Scalar> r = project(cs[k], x, w, inv_dt2, ls[k]);
      if (r.violation > local_max) local_max = r.violation;
      local_moved += r.moved ? 1u : 0u;
    }
    sweep_max = local_max;
    moved = local_moved;
  }

  template <class C>
  EIGEN_DONT_INLINE ProjectionResult<Scalar> project_out_of_line(const C& c, Positions& x,
                                                                 const InverseMasses& w,
                                                                 Scalar inv_dt2, Scalar& lambda) {
    return project(c, x, w, inv_dt2, lambda);
  }

  // One constraint: the kind's closed-form projection when rigid (inlined into the
  // sweep), else Eq. (1) or XPBD from evaluate(); for kinds with a closed form
  // that generic path is the rare one and stays out of line.
  template <class C>
  EIGEN_ALWAYS_INLINE ProjectionResult<Scalar> project(const C& c, Positions& x,
                                                       const InverseMasses& w, Scalar inv_dt2,
                                                       Scalar& lambda) {
    if constexpr (detail::has_rigid_projection<C, Positions, InverseMasses>::value) {
      if (!(c.settings.compliance > Scalar(0))) return c.project(x, w);
      return project_generic_out_of_line(c, x, w, inv_dt2, lambda);
    } else {
      return project_generic(c, x, w, inv_dt2, lambda);
    }
  }

  template <class C>
  EIGEN_DONT_INLINE ProjectionResult<Scalar> project_generic_out_of_line(const C& c, Positions& x,
                                                                         const InverseMasses& w,
                                                                         Scalar inv_dt2,
                                                                         Scalar& lambda) {
    return project_generic(c, x, w, inv_dt2, lambda);
  }

  template <class C>
  ProjectionResult<Scalar> project_generic(const C& c, Positions& x, const InverseMasses& w,
                                           Scalar inv_dt2, Scalar& lambda) {
    if constexpr (C::arity == Eigen::Dynamic) {
      const Index n = c.size();
      if (scratch_.cols() < n) scratch_.resize(3, n);
      Eigen::Ref<Positions> g(scratch_.leftCols(n));
      return project_with(c, x, w, inv_dt2, lambda, g);
    } else {
      Eigen::Matrix<Scalar, 3, C::arity> g;
      return project_with(c, x, w, inv_dt2, lambda, g);
    }
  }

  template <class C, class G>
  static ProjectionResult<Scalar> project_with(const C& c, Positions& x, const InverseMasses& w,
                                               Scalar inv_dt2, Scalar& lambda, G& g) {
    const Scalar value = c.evaluate(x, g);
    if (!(c.settings.compliance > Scalar(0))) return project_pbd(c, x, w, g, value);
    // XPBD (Macklin et al. 2016): lambda accumulates over the sweeps of one solve().
    ProjectionResult<Scalar> result;
    const ConstraintKind kind = c.kind();
    result.violation = violation(kind, value);
    if (!(result.violation > Scalar(0))) return result;  // satisfied (or NaN: never propagate it)
    const Scalar denom = weighted_gradient_norm(c, w, g);
    if (!(denom > detail::min_projection_denominator<Scalar>())) return result;
    const Scalar alpha = c.settings.compliance * inv_dt2;
    Scalar next = lambda + (-value - alpha * lambda) / (denom + alpha);
    if (kind == ConstraintKind::LessEqual && next > Scalar(0)) next = Scalar(0);
    if (kind == ConstraintKind::GreaterEqual && next < Scalar(0)) next = Scalar(0);
    const Scalar step = next - lambda;
    using std::isfinite;
    if (!isfinite(step)) return result;
    lambda = next;
    apply_gradient_step(c, x, w, g, step);
    result.moved = true;
    return result;
  }

  std::tuple<std::vector<Constraints>...> constraints_;
  Index particles_needed_ = 0;
  std::tuple<std::vector<std::conditional_t<true, Scalar, Constraints>>...> multipliers_;
  Positions scratch_;
};

}  // namespace abcm
