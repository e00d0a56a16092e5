// SPDX-License-Identifier: BSD-3-Clause
/// @file boundary_component.hpp
/// @brief A boundary component: a closed, oriented chain of particles (Sec. IV).
#pragma once

#include <stdexcept>

#include "../geometry/particle_store.hpp"
#include "../geometry/polygon.hpp"

namespace abcm {

/// @brief View of one garment opening: `count` consecutive particles of a store,
/// starting at `first`, forming a closed chain.
///
/// The order of the points gives the direction of the opening by the
/// right-hand rule: the shoelace normal (Eq. 14) points along it. A view holds
/// no positions itself; it stays valid while the store is not shrunk.
struct BoundaryComponent {
  Index first = 0;  ///< Index of the first particle in the store.
  Index count = 0;  ///< Number of points N (>= 3).

  /// Global particle index of the k-th point, cyclic (k may be negative or >= N).
  Index particle(Index k) const {
    ABCM_ASSERT(count > 0, "abcm::BoundaryComponent::particle: empty boundary component");
    const Index m = k % count;
    return first + (m < 0 ? m + count : m);
  }

  /// Number of points N.
  Index size() const { return count; }

  /// The chain's points as a 3 x N block of the store's positions (writable).
  template <class Scalar>
  auto points(ParticleStore<Scalar>& store) const {
    return store.positions().middleCols(first, count);
  }
  /// The chain's points as a read-only 3 x N block of the store's positions.
  template <class Scalar>
  auto points(const ParticleStore<Scalar>& store) const {
    return store.positions().middleCols(first, count);
  }
};

/// @brief Appends a closed chain to `store` and returns its view.
///
/// The points are stored in the given order, or reversed (keeping the first
/// point first) if their shoelace normal (Eq. 14) points away from
/// `direction`, so that the opening is oriented along `direction` by the
/// right-hand rule.
/// @param points 3 x N, N >= 3, finite.
/// @param direction desired direction of the opening (any 3-vector expression, e.g.
///        `Eigen::Vector3d::UnitZ()`); a zero vector keeps the given order.
/// @param inverse_mass inverse mass of the new particles.
/// @throws std::invalid_argument for N < 3 or non-finite input.
template <class Scalar, class Derived>
BoundaryComponent add_boundary_component(
    ParticleStore<Scalar>& store, const Eigen::MatrixBase<Derived>& points,
    const detail::NonDeduced<Vec3<Scalar>>& direction = Vec3<Scalar>::Zero(),
    Scalar inverse_mass = Scalar(1)) {
  if (points.rows() != 3 || points.cols() < 3)
    throw std::invalid_argument("abcm::add_boundary_component: need a 3 x N chain with N >= 3");
  if (!points.allFinite() || !direction.allFinite())
    throw std::invalid_argument("abcm::add_boundary_component: non-finite input");
  Points3<Scalar> chain = points.template cast<Scalar>();
  if (polygon_normal(chain).dot(direction) < Scalar(0)) {
    // Reverse orientation, keeping point 0 first: 0, N-1, N-2, ..., 1.
    chain.rightCols(chain.cols() - 1).rowwise().reverseInPlace();
  }
  BoundaryComponent bc;
  bc.count = chain.cols();
  bc.first = store.append(chain, inverse_mass);
  return bc;
}

}  // namespace abcm
