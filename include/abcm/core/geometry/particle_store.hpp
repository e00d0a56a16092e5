// SPDX-License-Identifier: BSD-3-Clause
/// @file particle_store.hpp
/// @brief The particle store every model shares: positions and inverse masses.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

#include "../config.hpp"

namespace abcm {

/// @brief Positions (3 x N, one particle per column) and inverse masses of all the
/// particles of one model.
///
/// Boundary components and skeletons are index ranges into one store, so a
/// constraint tying a chain to a skeleton point is an ordinary constraint over
/// particle indices. An inverse mass of 0 pins a particle (e.g. a grasped one):
/// the solver never moves it.
template <class Scalar_>
class ParticleStore {
 public:
  using Scalar = Scalar_;              ///< scalar type
  using Positions = Points3<Scalar>;   ///< 3 x N positions
  using InverseMasses = VecX<Scalar>;  ///< N inverse masses

  /// An empty store.
  ParticleStore() = default;

  /// Number of particles.
  Index size() const { return positions_.cols(); }

  /// All positions, 3 x size().
  Positions& positions() { return positions_; }
  /// All positions, 3 x size().
  const Positions& positions() const { return positions_; }

  /// Inverse masses, one per particle (0 = pinned).
  InverseMasses& inverse_masses() { return inverse_masses_; }
  /// Inverse masses, one per particle (0 = pinned).
  const InverseMasses& inverse_masses() const { return inverse_masses_; }

  /// @brief Appends particles and returns the index of the first new one.
  /// @param points 3 x K positions; every coordinate must be finite.
  /// @param inverse_mass inverse mass given to every new particle (finite, >= 0).
  /// @throws std::invalid_argument on non-finite points or a negative inverse mass.
  template <class Derived>
  Index append(const Eigen::MatrixBase<Derived>& points, Scalar inverse_mass = Scalar(1)) {
    if (points.rows() != 3)
      throw std::invalid_argument("abcm::ParticleStore::append: points must be 3 x K");
    if (!points.allFinite())
      throw std::invalid_argument("abcm::ParticleStore::append: non-finite point");
    using std::isfinite;
    if (!(inverse_mass >= Scalar(0)) || !isfinite(inverse_mass))
      throw std::invalid_argument("abcm::ParticleStore::append: inverse mass must be >= 0");
    const Index first = size();
    const Index k = points.cols();
    positions_.conservativeResize(3, first + k);
    inverse_masses_.conservativeResize(first + k);
    positions_.middleCols(first, k) = points.template cast<Scalar>();
    inverse_masses_.segment(first, k).setConstant(inverse_mass);
    return first;
  }

  /// Pins particle `i` (inverse mass 0); the solver leaves it where it is.
  void pin(Index i) {
    ABCM_ASSERT(i >= 0 && i < size(), "abcm::ParticleStore::pin: index out of range");
    inverse_masses_[i] = Scalar(0);
  }
  /// @brief Sets the inverse mass of particle `i` (0 pins it).
  /// @throws std::invalid_argument if `w` is negative or not finite.
  void set_inverse_mass(Index i, Scalar w) {
    ABCM_ASSERT(i >= 0 && i < size(), "abcm::ParticleStore::set_inverse_mass: index out of range");
    using std::isfinite;
    if (!(w >= Scalar(0)) || !isfinite(w))
      throw std::invalid_argument("abcm::ParticleStore::set_inverse_mass: need a finite w >= 0");
    inverse_masses_[i] = w;
  }

 private:
  Positions positions_;
  InverseMasses inverse_masses_;
};

/// Double-precision particle store.
using ParticleStored = ParticleStore<double>;
/// Single-precision particle store.
using ParticleStoref = ParticleStore<float>;

}  // namespace abcm
