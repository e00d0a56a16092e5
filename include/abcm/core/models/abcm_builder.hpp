// SPDX-License-Identifier: BSD-3-Clause
/// @file abcm_builder.hpp
/// @brief Builds the paper's constraint set for one opening (Sec. IV).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "../constraints/angle.hpp"
#include "../constraints/distance.hpp"
#include "../constraints/min_distance.hpp"
#include "../constraints/planarity.hpp"
#include "../constraints/segment_distance.hpp"
#include "../constraints/writhe.hpp"
#include "../solver/solver.hpp"
#include "boundary_component.hpp"
#include "non_penetration.hpp"

namespace abcm {

/// @brief Parameters of one Active Boundary Component Model. Defaults are those
/// of Sec. VIII-B: k_s = 0.5, k_Pl = 0.85, d_Wr = 0.25, no stretching.
template <class Scalar>
struct AbcmParameters {
  /// Smoothness \f$ k_s \in [0, 1] \f$: minimum internal angle \f$ \phi = \frac{N-2}{N}\pi k_s \f$
  /// (Eq. 10). 0 disables the angle constraints; 1 allows only the regular N-gon.
  Scalar smoothness = Scalar(0.5);
  /// Planarity \f$ k_{Pl} \in [0, 1] \f$ (Eq. 20): bound
  /// \f$ d_{Pl} = (\frac{L}{16}(1 - k_{Pl}))^2 \f$ on the mean squared distance to the
  /// best-fit plane; 1 = flat.
  Scalar planarity = Scalar(0.85);
  /// Stretch tolerance t >= 0: each segment may have a length in
  /// [d (1 - t), d (1 + t)] (d = length at initialisation); 0 is the equality
  /// constraint of Eq. (2), 0.5 the "50 % stretching" of Fig. 6c.
  Scalar stretch_tolerance = Scalar(0);
  /// Maximum writhe \f$ d_{Wr} \f$ of Eq. (13) (used by the writhe constraint).
  Scalar max_writhe = Scalar(0.25);
  /// Minimum distance between non-adjacent points, as a fraction of the mean
  /// rest segment length (self-intersection guard); 0 disables the guard.
  Scalar min_distance_factor = Scalar(0.5);
  /// Minimum distance between non-adjacent segments (SegmentDistanceConstraint), as a fraction
  /// of the mean rest segment length (or the pair's initial distance when that is smaller);
  /// 0 disables it.
  Scalar segment_distance_factor = Scalar(0.5);
  bool use_distance = true;      ///< add the C1 distance constraints
  bool use_angle = true;         ///< add the C2 smoothness constraints
  bool use_min_distance = true;  ///< add the non-adjacent minimum distances
  bool use_planarity = true;     ///< add the C4 planarity constraint
  bool use_writhe = true;        ///< add the C3 writhe constraint (when the solver holds it)
  /// Add the segment-segment minimum distances (when the solver holds them).
  bool use_segment_distance = true;
  /// Continuous non-penetration (NonPenetration) of the chain in a model's solve (Garment):
  /// no step lets a segment pass through another, so the writhe never jumps by 2.
  bool use_non_penetration = true;
  /// The uncoiling policy (UncoilingPolicy) in a model's solve (Garment): the planarity is
  /// lowered while the chain is entangled (needs planarity and writhe).
  bool use_uncoiling = true;
  /// Writhe recovery in a model's solve (Garment, not in the paper; 0 = off): while a chain
  /// ends a solve with \f$ |Wr| > d_{Wr} + \f$ `writhe_recovery_margin`, the solve is run
  /// again, at most this many times. A vision step that pulls the chain far from what its
  /// constraints allow can leave it entangled after one solve (|Wr| 0.35 on the `cap` with
  /// 50 % stretching); the next frame would start from there.
  int writhe_recovery_passes = 2;
  Scalar writhe_recovery_margin = Scalar(0.03);          ///< see writhe_recovery_passes
  ConstraintSettings<Scalar> distance_settings;          ///< strength / compliance of C1
  ConstraintSettings<Scalar> angle_settings;             ///< strength / compliance of C2
  ConstraintSettings<Scalar> min_distance_settings;      ///< strength / compliance of the guard
  ConstraintSettings<Scalar> planarity_settings;         ///< strength / compliance of C4
  ConstraintSettings<Scalar> writhe_settings;            ///< strength / compliance of C3
  ConstraintSettings<Scalar> segment_distance_settings;  ///< of the segment-segment guard
  NonPenetrationSettings<Scalar> non_penetration;        ///< settings of the non-penetration

  /// The same parameters in scalar `Other`.
  template <class Other>
  AbcmParameters<Other> cast() const {
    AbcmParameters<Other> p;
    p.smoothness = Other(smoothness);
    p.planarity = Other(planarity);
    p.stretch_tolerance = Other(stretch_tolerance);
    p.max_writhe = Other(max_writhe);
    p.min_distance_factor = Other(min_distance_factor);
    p.use_distance = use_distance;
    p.use_angle = use_angle;
    p.use_min_distance = use_min_distance;
    p.use_planarity = use_planarity;
    p.use_writhe = use_writhe;
    p.distance_settings = distance_settings.template cast<Other>();
    p.angle_settings = angle_settings.template cast<Other>();
    p.min_distance_settings = min_distance_settings.template cast<Other>();
    p.planarity_settings = planarity_settings.template cast<Other>();
    p.writhe_settings = writhe_settings.template cast<Other>();
    p.segment_distance_factor = Other(segment_distance_factor);
    p.use_segment_distance = use_segment_distance;
    p.use_non_penetration = use_non_penetration;
    p.use_uncoiling = use_uncoiling;
    p.writhe_recovery_passes = writhe_recovery_passes;
    p.writhe_recovery_margin = Other(writhe_recovery_margin);
    p.segment_distance_settings = segment_distance_settings.template cast<Other>();
    p.non_penetration.between_chains = non_penetration.between_chains;
    p.non_penetration.backoff = Other(non_penetration.backoff);
    p.non_penetration.limiting_rounds = non_penetration.limiting_rounds;
    p.non_penetration.untangle_writhe = Other(non_penetration.untangle_writhe);
    p.non_penetration.tolerance = non_penetration.tolerance;
    return p;
  }

  /// An unconstrained model (Fig. 6a, red): no constraint at all, no non-penetration.
  static AbcmParameters unconstrained() {
    AbcmParameters p = without_entanglement_constraints();
    p.use_distance = p.use_angle = p.use_min_distance = false;
    return p;
  }
  /// Without entanglement constraints (Fig. 6b/c, red): no planarity, no writhe, and nothing
  /// that keeps the chain from passing through itself between vertices (no segment-segment
  /// distance, no non-penetration, no uncoiling); the point-point guard stays.
  static AbcmParameters without_entanglement_constraints() {
    AbcmParameters p;
    p.use_planarity = p.use_writhe = p.use_segment_distance = false;
    p.use_non_penetration = p.use_uncoiling = false;
    return p;
  }
};

/// @brief The solver type holding every local ABCM constraint kind.
template <class Scalar>
using AbcmSolver = Solver<PlanarityConstraint<Scalar>, WritheConstraint<Scalar>,
                          AngleConstraint<Scalar>, MinDistanceConstraint<Scalar>,
                          SegmentDistanceConstraint<Scalar>, DistanceConstraint<Scalar>>;

/// @brief Adds the constraint set of Sec. IV for boundary component `bc` to `solver`,
/// with rest lengths and arc length taken from the current positions in `store`.
///
/// Distance constraints between neighbours (C1, Eq. 2) are added in two-colour
/// order (even segments, then odd ones) and angle constraints (C2, Eq. 5) at
/// every vertex in three-colour order, so that consecutive projections touch
/// different points; minimum distances
/// between all non-adjacent pairs (`min_distance_factor` times the mean segment, or the
/// pair's initial distance when that is smaller); the same between all segments that share no
/// point (`segment_distance_factor`); one planarity constraint (C4, Eq. 15); one
/// writhe constraint (C3, Eq. 13, |Wr| <= max_writhe). A kind
/// the solver does not hold is skipped.
/// @throws std::invalid_argument for parameters out of range.
template <class SolverT, class Scalar>
void add_abcm_constraints(SolverT& solver, const ParticleStore<Scalar>& store,
                          const BoundaryComponent& bc, const AbcmParameters<Scalar>& params = {}) {
  if (bc.count < 3 || bc.first < 0 || bc.first + bc.count > store.size())
    throw std::invalid_argument("abcm::add_abcm_constraints: boundary component outside the store");
  if (!(params.smoothness >= Scalar(0) && params.smoothness <= Scalar(1)) ||
      !(params.planarity >= Scalar(0) && params.planarity <= Scalar(1)) ||
      !(params.stretch_tolerance >= Scalar(0)) || !(params.min_distance_factor >= Scalar(0)) ||
      !(params.max_writhe >= Scalar(0)) || params.writhe_recovery_passes < 0 ||
      !(params.writhe_recovery_margin >= Scalar(0)) ||
      !(params.segment_distance_factor >= Scalar(0)) ||
      !(params.non_penetration.backoff > Scalar(0) && params.non_penetration.backoff < Scalar(1)))
    throw std::invalid_argument("abcm::add_abcm_constraints: k_s, k_Pl in [0,1], tolerances >= 0");
  const auto& x = store.positions();
  const Index n = bc.count;
  const auto P = bc.points(store);
  const Scalar length = arc_length(P);
  const Scalar mean_segment = length / Scalar(n);

  if constexpr (SolverT::template holds<PlanarityConstraint<Scalar>>) {
    if (params.use_planarity) {
      solver.add(PlanarityConstraint<Scalar>{bc.first, n, planarity_bound(length, params.planarity),
                                             params.planarity_settings});
    }
  }
  if constexpr (SolverT::template holds<WritheConstraint<Scalar>>) {
    if (params.use_writhe && n >= 4) {
      solver.add(WritheConstraint<Scalar>{bc.first, n, params.max_writhe, params.writhe_settings});
    }
  }
  if constexpr (SolverT::template holds<AngleConstraint<Scalar>>) {
    if (params.use_angle && params.smoothness > Scalar(0)) {
      const Scalar phi = smoothness_angle(n, params.smoothness);
      for (Index colour = 0; colour < 3; ++colour)
        for (Index i = colour; i < n; i += 3)
          solver.add(
              AngleConstraint<Scalar>{{bc.particle(i - 1), bc.particle(i), bc.particle(i + 1)},
                                      phi,
                                      params.angle_settings});
    }
  }
  if constexpr (SolverT::template holds<MinDistanceConstraint<Scalar>>) {
    if (params.use_min_distance && params.min_distance_factor > Scalar(0) && n > 3) {
      const Scalar dmin = params.min_distance_factor * mean_segment;
      for (Index i = 0; i < n; ++i)
        for (Index j = i + 2; j < n; ++j) {
          if (i == 0 && j == n - 1) continue;  // adjacent across the seam
          // never farther apart than the initial shape has them: a flattened opening (front
          // and back rims a cloth thickness apart) must not be pushed open by its guard
          const Index a = bc.particle(i), b = bc.particle(j);
          const Scalar d = std::min(dmin, Scalar((x.col(a) - x.col(b)).norm()));
          solver.add(MinDistanceConstraint<Scalar>{{a, b}, d, params.min_distance_settings});
        }
    }
  }
  if constexpr (SolverT::template holds<SegmentDistanceConstraint<Scalar>>) {
    if (params.use_segment_distance && params.segment_distance_factor > Scalar(0) && n > 3) {
      const Scalar dmin = params.segment_distance_factor * mean_segment;
      for (Index i = 0; i < n; ++i)
        for (Index j = i + 2; j < n; ++j) {
          if (i == 0 && j == n - 1) continue;  // segment n-1 ends at point 0
          const std::array<Index, 4> ids{bc.particle(i), bc.particle(i + 1), bc.particle(j),
                                         bc.particle(j + 1)};
          const Scalar d0 = std::sqrt(segment_distance_squared<Scalar>(
              x.col(ids[0]), x.col(ids[1]), x.col(ids[2]), x.col(ids[3])));
          solver.add(SegmentDistanceConstraint<Scalar>{ids, std::min(dmin, d0),
                                                       params.segment_distance_settings});
        }
    }
  }
  if constexpr (SolverT::template holds<DistanceConstraint<Scalar>>) {
    if (params.use_distance) {
      for (Index colour = 0; colour < 2; ++colour)
        for (Index i = colour; i < n; i += 2) {
          const Index a = bc.particle(i), b = bc.particle(i + 1);
          const Scalar d = (x.col(a) - x.col(b)).norm();
          const Scalar t = params.stretch_tolerance;
          const Scalar lo = t < Scalar(1) ? d * (Scalar(1) - t) : Scalar(0);
          solver.add(DistanceConstraint<Scalar>::band(a, b, lo, d * (Scalar(1) + t),
                                                      params.distance_settings));
        }
    }
  }
}

}  // namespace abcm
