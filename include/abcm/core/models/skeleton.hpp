// SPDX-License-Identifier: BSD-3-Clause
/// @file skeleton.hpp
/// @brief Active Skeleton Models (Sec. V): a star-shaped skeleton as a view into a particle
/// store, its internal stretching and bending constraints, and the constraints attaching it
/// to the boundary components (C5 connectedness, C6 alignment).
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "../constraints/alignment.hpp"
#include "../constraints/angle.hpp"
#include "../constraints/connectedness.hpp"
#include "../constraints/distance.hpp"
#include "../geometry/particle_store.hpp"
#include "boundary_component.hpp"

namespace abcm {

/// @brief One branch of a skeleton: `count` consecutive particles from `first`, the path
/// from the central point (excluded) out to the end point (the last one, \f$ q_1 \f$ of Eq. 21).
struct SkeletonBranch {
  Index first = 0;  ///< store index of the first path point (the one next to the central point)
  Index count = 0;  ///< number of points on the branch, end point included (>= 1)

  /// Store index of the end point \f$ q_1 \f$.
  Index end_point() const { return first + count - 1; }
};

/// @brief Star-shaped skeleton (Sec. V): one central point and one branch per opening, each
/// a path of points ending in an end point. A view (indices) into the model's particle
/// store, like BoundaryComponent; it stays valid while the store is not shrunk.
struct Skeleton {
  Index center = 0;                      ///< store index of the central point
  std::vector<SkeletonBranch> branches;  ///< one branch per opening

  /// Number of branches.
  Index branch_count() const { return static_cast<Index>(branches.size()); }
  /// The branch `b`.
  const SkeletonBranch& branch(Index b) const { return branches.at(static_cast<std::size_t>(b)); }
  /// Number of points on the path of branch `b` from the central point to the end point,
  /// both included (= branch(b).count + 1).
  Index path_size(Index b) const { return branch(b).count + 1; }
  /// Store index of the k-th point of branch `b` counted from the central point: k = 0 is
  /// the central point, k = path_size(b) - 1 the end point.
  Index path_particle(Index b, Index k) const { return k == 0 ? center : branch(b).first + k - 1; }
  /// Store index of the end point \f$ q_1 \f$ of branch `b`.
  Index end_point(Index b) const { return branch(b).end_point(); }
  /// Store index of \f$ q_2 \f$ of branch `b`: the neighbour of the end point towards the
  /// central point (the central point itself for a one-point branch).
  Index inner_point(Index b) const { return path_particle(b, path_size(b) - 2); }
  /// Total number of skeleton particles (central point included).
  Index size() const {
    Index n = 1;
    for (const auto& br : branches)
      n += br.count;
    return n;
  }

  /// @brief Copy of the path of branch `b`, central point first, end point last
  /// (3 x path_size(b)).
  template <class Scalar>
  Points3<Scalar> path(const ParticleStore<Scalar>& store, Index b) const {
    const Index n = path_size(b);
    Points3<Scalar> P(3, n);
    for (Index k = 0; k < n; ++k)
      P.col(k) = store.positions().col(path_particle(b, k));
    return P;
  }
};

/// @brief Appends a skeleton to `store`: the central point, then each branch's points in order.
/// @param center the central point.
/// @param branches per opening a 3 x K path (K >= 1) from the point next to the central
///        point out to the end point.
/// @param inverse_mass inverse mass of the new particles (>= 0).
/// @throws std::invalid_argument for an empty branch or non-finite input.
template <class Scalar>
Skeleton add_skeleton(ParticleStore<Scalar>& store, const Vec3<Scalar>& center,
                      const std::vector<Points3<Scalar>>& branches,
                      Scalar inverse_mass = Scalar(1)) {
  for (const auto& b : branches)
    if (b.cols() < 1)
      throw std::invalid_argument("abcm::add_skeleton: every branch needs at least its end point");
  Skeleton s;
  s.center = store.append(center, inverse_mass);
  for (const auto& b : branches)
    s.branches.push_back({store.append(b, inverse_mass), b.cols()});
  return s;
}

/// @brief Parameters of the skeleton-internal constraints (Sec. V: "internal angular and
/// distance constraints define the degrees of allowed stretching and bending").
template <class Scalar>
struct SkeletonParameters {
  /// Stretch tolerance t >= 0: every branch segment keeps a length in [d (1 - t), d (1 + t)],
  /// d its length when the constraints are built (DistanceConstraint band, Eq. 2).
  Scalar stretch_tolerance = Scalar(0.1);
  /// Bending tolerance \f$ \beta \in (0, \pi] \f$ (radians): at every inner path point the
  /// direction may turn by at most \f$ \beta \f$ from one segment to the next, i.e. an
  /// AngleConstraint (Eq. 5) with minimum internal angle \f$ \pi - \beta \f$; a vertex already
  /// bent more at build time keeps its rest angle as the bound. The central point joins
  /// branches and is not a bending vertex.
  Scalar bending_tolerance = Scalar(EIGEN_PI) / Scalar(6);
  bool use_distance = true;                      ///< add the stretching constraints
  bool use_bending = true;                       ///< add the bending constraints
  ConstraintSettings<Scalar> distance_settings;  ///< strength / compliance of the distances
  ConstraintSettings<Scalar> bending_settings;   ///< strength / compliance of the bending angles
  /// The same parameters in scalar `Other`.
  template <class Other>
  SkeletonParameters<Other> cast() const {
    SkeletonParameters<Other> p;
    p.stretch_tolerance = Other(stretch_tolerance);
    p.bending_tolerance = Other(bending_tolerance);
    p.use_distance = use_distance;
    p.use_bending = use_bending;
    p.distance_settings = distance_settings.template cast<Other>();
    p.bending_settings = bending_settings.template cast<Other>();
    return p;
  }
};

/// @brief Adds the skeleton-internal constraints of `skeleton` to `solver`, rest lengths and
/// angles taken from the current positions in `store`. A kind the solver does not hold is
/// skipped.
/// @throws std::invalid_argument for parameters out of range or indices outside the store.
template <class SolverT, class Scalar>
void add_skeleton_constraints(SolverT& solver, const ParticleStore<Scalar>& store,
                              const Skeleton& skeleton,
                              const SkeletonParameters<Scalar>& params = {}) {
  if (!(params.stretch_tolerance >= Scalar(0)) ||
      !(params.bending_tolerance > Scalar(0) && params.bending_tolerance <= Scalar(EIGEN_PI)))
    throw std::invalid_argument(
        "abcm::add_skeleton_constraints: stretch tolerance >= 0, bending tolerance in (0, pi]");
  if (skeleton.center < 0 || skeleton.center >= store.size())
    throw std::invalid_argument("abcm::add_skeleton_constraints: central point outside the store");
  for (const auto& br : skeleton.branches)
    if (br.count < 1 || br.first < 0 || br.first + br.count > store.size())
      throw std::invalid_argument("abcm::add_skeleton_constraints: branch outside the store");
  const auto& x = store.positions();
  if constexpr (SolverT::template holds<DistanceConstraint<Scalar>>) {
    if (params.use_distance) {
      const Scalar t = params.stretch_tolerance;
      for (Index b = 0; b < skeleton.branch_count(); ++b)
        for (Index k = 0; k + 1 < skeleton.path_size(b); ++k) {
          const Index i = skeleton.path_particle(b, k), j = skeleton.path_particle(b, k + 1);
          const Scalar d = (x.col(i) - x.col(j)).norm();
          const Scalar lo = t < Scalar(1) ? d * (Scalar(1) - t) : Scalar(0);
          solver.add(DistanceConstraint<Scalar>::band(i, j, lo, d * (Scalar(1) + t),
                                                      params.distance_settings));
        }
    }
  }
  if constexpr (SolverT::template holds<AngleConstraint<Scalar>>) {
    if (params.use_bending) {
      const Scalar bound = Scalar(EIGEN_PI) - params.bending_tolerance;
      for (Index b = 0; b < skeleton.branch_count(); ++b)
        for (Index k = 1; k + 1 < skeleton.path_size(b); ++k) {
          AngleConstraint<Scalar> c{{skeleton.path_particle(b, k - 1), skeleton.path_particle(b, k),
                                     skeleton.path_particle(b, k + 1)},
                                    bound,
                                    params.bending_settings};
          const Scalar rest = c.value(x) + bound;  // the current internal angle
          if (rest < c.min_angle) c.min_angle = rest;
          solver.add(c);
        }
    }
  }
}

/// @brief Parameters of the attachment of an opening to its skeleton branch (Sec. V).
template <class Scalar>
struct AttachmentParameters {
  /// \f$ d_c \f$ of Eq. (21) (m): distance of the end point from the opening's centre; 0 in
  /// the paper.
  Scalar connection_distance = Scalar(0);
  /// Misalignment tolerance \f$ \phi_{Al} \f$ of Eq. (24) (radians, [0, pi]) between the last
  /// skeleton segment and the opening's unit normal.
  Scalar alignment_tolerance = Scalar(0.35);
  bool use_connectedness = true;                      ///< add C5 (Eq. 21)
  bool use_alignment = true;                          ///< add C6 (Eq. 24)
  ConstraintSettings<Scalar> connectedness_settings;  ///< strength / compliance of C5
  ConstraintSettings<Scalar> alignment_settings;      ///< strength / compliance of C6
  /// The same parameters in scalar `Other`.
  template <class Other>
  AttachmentParameters<Other> cast() const {
    AttachmentParameters<Other> p;
    p.connection_distance = Other(connection_distance);
    p.alignment_tolerance = Other(alignment_tolerance);
    p.use_connectedness = use_connectedness;
    p.use_alignment = use_alignment;
    p.connectedness_settings = connectedness_settings.template cast<Other>();
    p.alignment_settings = alignment_settings.template cast<Other>();
    return p;
  }
};

/// @brief Adds C5 (connectedness, Eq. 21) and C6 (alignment, Eq. 24) between boundary
/// component `bc` and branch `branch` of `skeleton` to `solver`. A kind the solver does not
/// hold is skipped.
/// @throws std::invalid_argument for parameters out of range or indices outside the store.
template <class SolverT, class Scalar>
void add_attachment_constraints(SolverT& solver, const ParticleStore<Scalar>& store,
                                const BoundaryComponent& bc, const Skeleton& skeleton, Index branch,
                                const AttachmentParameters<Scalar>& params = {}) {
  if (bc.count < 3 || bc.first < 0 || bc.first + bc.count > store.size())
    throw std::invalid_argument("abcm::add_attachment_constraints: opening outside the store");
  if (branch < 0 || branch >= skeleton.branch_count() ||
      skeleton.end_point(branch) >= store.size() || skeleton.center >= store.size())
    throw std::invalid_argument("abcm::add_attachment_constraints: no such skeleton branch");
  if (!(params.connection_distance >= Scalar(0)) ||
      !(params.alignment_tolerance >= Scalar(0) && params.alignment_tolerance <= Scalar(EIGEN_PI)))
    throw std::invalid_argument("abcm::add_attachment_constraints: d_c >= 0, phi_Al in [0, pi]");
  if constexpr (SolverT::template holds<ConnectednessConstraint<Scalar>>) {
    if (params.use_connectedness)
      solver.add(ConnectednessConstraint<Scalar>{bc.first, bc.count, skeleton.end_point(branch),
                                                 params.connection_distance,
                                                 params.connectedness_settings});
  }
  if constexpr (SolverT::template holds<AlignmentConstraint<Scalar>>) {
    if (params.use_alignment)
      solver.add(AlignmentConstraint<Scalar>{
          bc.first, bc.count, skeleton.end_point(branch), skeleton.inner_point(branch),
          params.alignment_tolerance, params.alignment_settings});
  }
}

}  // namespace abcm
