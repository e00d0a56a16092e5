// SPDX-License-Identifier: BSD-3-Clause
/// @file uncoiling.hpp
/// @brief The uncoiling policy of Sec. IV: while a chain is entangled, the
/// strength of its planarity constraint is lowered, and restored afterwards.
#pragma once

#include <cmath>

#include "../constraints/planarity.hpp"
#include "../constraints/writhe.hpp"
#include "../geometry/particle_store.hpp"
#include "../geometry/writhe.hpp"
#include "../solver/solver.hpp"
#include "boundary_component.hpp"

namespace abcm {

/// @brief Lowers the planarity constraint (C4, Eq. 15) of one chain while the chain
/// is entangled, \f$ |Wr| > d_{Wr} \f$ (Eq. 13), and restores it once the chain has
/// uncoiled (end of Sec. IV).
///
/// Why: a planarity constraint keeps a chain from coiling, but once a chain is
/// coiled it also blocks uncoiling, because undoing a coil without passing a
/// strand through another needs non-planar intermediate shapes. Held at full
/// strength, it squeezes the coil flat instead, until one strand is pushed
/// through the other (the writhe then jumps by 2 and the chain stays entangled,
/// see tests/writhe/test_uncoiling.cpp).
///
/// Use one policy object per chain, and call update() between solver calls (for
/// example once per frame, before Solver::solve()), or use solve(). The bound
/// \f$ d_{Wr} \f$ is that of the chain's WritheConstraint in the solver (or
/// `max_writhe` when the solver holds none). The planarity constraints of the
/// chain are those with the same `first` and `count`. While entangled their
/// strength is `lowered_fraction` times the nominal one (and an XPBD compliance,
/// if set, is divided by it). A chain counts as entangled once
/// \f$ |Wr| > d_{Wr} + \f$ `enter_margin`, and the nominal settings are restored
/// exactly once \f$ |Wr| \le d_{Wr} + \f$ `restore_margin` (the writhe constraint
/// brings |Wr| down to \f$ d_{Wr} \f$ from above; the gap between the two margins
/// keeps the policy from toggling every frame).
template <class Scalar>
class UncoilingPolicy {
 public:
  /// Planarity strength while entangled, as a fraction of the nominal strength (0 = off).
  Scalar lowered_fraction = Scalar(0);
  /// Lower the planarity once \f$ |Wr| > d_{Wr} + \f$ enter_margin.
  Scalar enter_margin = Scalar(0.05);
  /// Restore it once \f$ |Wr| \le d_{Wr} + \f$ restore_margin (< enter_margin).
  Scalar restore_margin = Scalar(0.01);
  /// Bound used when the solver holds no WritheConstraint for the chain.
  Scalar max_writhe = Scalar(0.25);

  UncoilingPolicy() = default;
  /// A policy for chain `bc`.
  explicit UncoilingPolicy(const BoundaryComponent& bc) : bc_(bc) {}

  /// The chain this policy watches.
  const BoundaryComponent& chain() const { return bc_; }
  /// True while the planarity of the chain is lowered.
  bool entangled() const { return entangled_; }

  /// @brief Measures the chain's writhe at `x` and lowers or restores its planarity
  /// constraints in `solver`. Returns entangled().
  template <class SolverT>
  bool update(SolverT& solver, const Points3<Scalar>& x) {
    using std::abs;
    const Scalar wr = abs(writhe(x.middleCols(bc_.first, bc_.count)));
    const Scalar bound = writhe_bound(solver);
    if (!entangled_ && wr > bound + enter_margin) {
      set_lowered(solver, true);
    } else if (entangled_ && wr <= bound + restore_margin) {
      set_lowered(solver, false);
    }
    return entangled_;
  }

  /// @brief update(), Solver::solve() on `store`, then update() again (so that the
  /// nominal planarity is back as soon as the chain has uncoiled).
  template <class SolverT>
  SolverStatistics<Scalar> solve(SolverT& solver, ParticleStore<Scalar>& store,
                                 const SolverSettings<Scalar>& settings = {}) {
    update(solver, store.positions());
    const auto stats = solver.solve(store, settings);
    update(solver, store.positions());
    return stats;
  }

 private:
  template <class SolverT>
  Scalar writhe_bound(SolverT& solver) const {
    Scalar bound = max_writhe;
    if constexpr (SolverT::template holds<WritheConstraint<Scalar>>) {
      for (const auto& c : solver.template constraints<WritheConstraint<Scalar>>())
        if (c.first == bc_.first && c.count == bc_.count) bound = c.max_writhe;
    }
    return bound;
  }

  template <class SolverT>
  void set_lowered(SolverT& solver, bool lowered) {
    static_assert(SolverT::template holds<PlanarityConstraint<Scalar>>,
                  "abcm::UncoilingPolicy: the solver holds no planarity constraint");
    auto& planarity = solver.template constraints<PlanarityConstraint<Scalar>>();
    for (std::size_t k = 0; k < planarity.size(); ++k) {
      auto& c = planarity[k];
      if (c.first != bc_.first || c.count != bc_.count) continue;
      if (lowered) {
        nominal_ = c.settings;
        c.settings.strength = nominal_.strength * lowered_fraction;
        if (nominal_.compliance > Scalar(0))
          c.settings.compliance = lowered_fraction > Scalar(0)
                                      ? nominal_.compliance / lowered_fraction
                                      : nominal_.compliance * Scalar(1e12);
      } else {
        c.settings = nominal_;
      }
    }
    entangled_ = lowered;
  }

  BoundaryComponent bc_;
  bool entangled_ = false;
  ConstraintSettings<Scalar> nominal_;
};

}  // namespace abcm
