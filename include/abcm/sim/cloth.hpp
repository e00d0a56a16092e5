// SPDX-License-Identifier: BSD-3-Clause
/// @file cloth.hpp
/// @brief Position-based cloth on the core solver: distance and bending constraints, gravity,
/// table contact with friction, damping, a fixed time step, grasped vertices and release.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "../core/constraints/constraint.hpp"
#include "../core/constraints/distance.hpp"
#include "../core/solver/solver.hpp"
#include "garment_mesh.hpp"

namespace abcm::sim {

/// @brief Table contact \f$ C(p) = p_z - z_{min} \ge 0 \f$: a particle stays above the table
/// plane z = 0 of the table frame (plus its own contact height `min_z`).
///
/// A unary constraint meeting the requirements of constraint.hpp; its gradient is the table
/// normal (0, 0, 1).
template <class Scalar_>
struct TableContactConstraint {
  /// The scalar type (float or double).
  using Scalar = Scalar_;
  /// Number of points the constraint couples: one (a unary constraint).
  static constexpr int arity = 1;

  Index index = 0;                      ///< store index of the particle
  Scalar min_z = Scalar(0);             ///< contact height above the table
  ConstraintSettings<Scalar> settings;  ///< strength and compliance

  /// GreaterEqual: projected only while the particle is below `min_z`.
  ConstraintKind kind() const { return ConstraintKind::GreaterEqual; }
  /// 1.
  Index size() const { return 1; }
  /// Store index of the particle.
  Index particle(Index) const { return index; }
  /// \f$ p_z - z_{min} \f$.
  template <class X>
  Scalar value(const X& x) const {
    return x(2, index) - min_z;
  }
  /// Value and the constant gradient (0, 0, 1).
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    g.col(0) << Scalar(0), Scalar(0), Scalar(1);
    return x(2, index) - min_z;
  }
};

/// @brief A rigid capsule that the cloth particles cannot enter (e.g. a rod): the points
/// within `radius` of the segment from `a` to `b` (table frame, metres).
template <class Scalar>
struct CapsuleCollider {
  Vec3<Scalar> a = Vec3<Scalar>::Zero();  ///< one end of the axis segment
  Vec3<Scalar> b = Vec3<Scalar>::Zero();  ///< the other end
  Scalar radius = Scalar(0.025);          ///< radius, metres

  /// @brief Moves `p` onto the capsule surface if it is inside (along the shortest way out,
  /// perpendicular to the axis); returns the distance moved (0 outside).
  template <class P>
  Scalar push_out(P&& p) const {
    using std::sqrt;
    const Vec3<Scalar> ab = b - a;
    const Scalar len2 = ab.squaredNorm();
    Scalar t = len2 > Scalar(0) ? (Vec3<Scalar>(p) - a).dot(ab) / len2 : Scalar(0);
    t = t < Scalar(0) ? Scalar(0) : (t > Scalar(1) ? Scalar(1) : t);
    const Vec3<Scalar> c = a + t * ab;
    Vec3<Scalar> d = Vec3<Scalar>(p) - c;
    const Scalar dist = d.norm();
    if (!(dist < radius)) return Scalar(0);
    if (dist > Scalar(1e-9) * radius) {
      d /= dist;
    } else {  // on the axis: out along any perpendicular
      d = len2 > Scalar(0) ? Vec3<Scalar>(ab.unitOrthogonal()) : Vec3<Scalar>::UnitZ();
    }
    p = c + radius * d;
    return radius - dist;
  }
};

/// @brief Parameters of the cloth simulation (SI units; all particles have unit mass).
template <class Scalar>
struct ClothSettings {
  Scalar time_step = Scalar(1) / Scalar(120);  ///< fixed time step, seconds
  int iterations = 8;                          ///< solver sweeps per step
  Scalar gravity = Scalar(9.81);               ///< m/s^2, along -z of the table frame
  Scalar damping = Scalar(1.5);                ///< velocity damping rate, 1/s
  Scalar stretch_compliance = Scalar(0);       ///< XPBD compliance of the edge lengths (0 = rigid)
  Scalar bend_compliance = Scalar(2e-4);       ///< XPBD compliance of the bending distances
  Scalar friction = Scalar(0.6);               ///< Coulomb friction coefficient with the table
  Scalar contact_margin = Scalar(0.0005);      ///< contact height of the back panel, metres
  Scalar max_speed = Scalar(5);                ///< velocity clamp, m/s (a safety net)
};

/// @brief A garment mesh simulated as position-based cloth in the table frame (z up).
///
/// Edge lengths are DistanceConstraint equalities, bending is a softer distance between the
/// two vertices opposite each interior edge, table contact a TableContactConstraint per
/// vertex (the front panel rests `thickness` above the back one), all solved by abcm::Solver.
/// Grasped vertices are pinned (inverse mass 0) and follow the hand rigidly.
template <class Scalar>
class Cloth {
 public:
  /// Solver type of the cloth.
  using ClothSolver = Solver<DistanceConstraint<Scalar>, TableContactConstraint<Scalar>>;

  /// @brief Cloth of `mesh` starting at `positions` (3 x V, table frame) at rest.
  /// @throws std::invalid_argument on a size mismatch or non-finite positions.
  Cloth(const GarmentMesh<Scalar>& mesh, const Points3<Scalar>& positions,
        const ClothSettings<Scalar>& settings = {})
      : settings_(settings), x_(positions) {
    if (positions.cols() != mesh.vertex_count() || !positions.allFinite())
      throw std::invalid_argument("abcm::sim::Cloth: need finite 3 x V positions");
    const Index n = positions.cols();
    v_.setZero(3, n);
    prev_ = x_;
    w_.setOnes(n);
    free_w_ = w_;
    ConstraintSettings<Scalar> stretch;
    stretch.compliance = settings.stretch_compliance;
    ConstraintSettings<Scalar> bend;
    bend.compliance = settings.bend_compliance;
    for (const auto& e : mesh.edges)
      solver_.add(DistanceConstraint<Scalar>::equality(
          e[0], e[1], (mesh.rest.col(e[0]) - mesh.rest.col(e[1])).norm(), stretch));
    for (const auto& b : mesh.bend_pairs)
      solver_.add(DistanceConstraint<Scalar>::equality(
          b[0], b[1], (mesh.rest.col(b[0]) - mesh.rest.col(b[1])).norm(), bend));
    min_z_.resize(n);
    for (Index i = 0; i < n; ++i) {
      min_z_[i] = settings.contact_margin + mesh.rest(2, i);
      solver_.add(TableContactConstraint<Scalar>{i, min_z_[i], {}});
    }
  }

  /// Positions, 3 x V, table frame.
  const Points3<Scalar>& positions() const { return x_; }
  /// Velocities, 3 x V.
  const Points3<Scalar>& velocities() const { return v_; }
  /// Inverse masses (0 for grasped vertices).
  const VecX<Scalar>& inverse_masses() const { return w_; }
  /// The settings.
  const ClothSettings<Scalar>& settings() const { return settings_; }
  /// The solver with all cloth constraints (e.g. to count them).
  const ClothSolver& solver() const { return solver_; }
  /// Contact height of every vertex above the table.
  const VecX<Scalar>& contact_heights() const { return min_z_; }

  /// @brief Grasps `vertices` with a hand at `hand`: they are pinned and keep their offset
  /// to the hand. Replaces a previous grasp.
  void grasp(const std::vector<Index>& vertices, const Vec3<Scalar>& hand) {
    release();
    for (Index i : vertices) {
      if (i < 0 || i >= x_.cols())
        throw std::invalid_argument("abcm::sim::Cloth::grasp: bad vertex");
      grasped_.push_back(i);
      offsets_.push_back(x_.col(i) - hand);
      w_[i] = Scalar(0);
    }
    hand_ = hand;
    hand_rotation_.setIdentity();
  }
  /// Lets go of all grasped vertices (they keep their current velocity).
  void release() {
    for (Index i : grasped_)
      w_[i] = free_w_[i];
    grasped_.clear();
    offsets_.clear();
  }
  /// @brief Moves the hand to `hand`, rotated by `rotation` relative to the pose at grasp
  /// time; grasped vertices follow at the next step().
  void set_hand(const Vec3<Scalar>& hand, const Eigen::Matrix<Scalar, 3, 3>& rotation =
                                              Eigen::Matrix<Scalar, 3, 3>::Identity()) {
    hand_ = hand;
    hand_rotation_ = rotation;
  }
  /// The grasped vertices.
  const std::vector<Index>& grasped() const { return grasped_; }

  /// @brief Moves free vertex `i` the fraction `weight` in [0, 1] of the way to `target`,
  /// its velocity unchanged (an observation's correction between steps; a grasped vertex
  /// is left to its grasp).
  /// @throws std::invalid_argument for a bad vertex, weight or a non-finite target.
  void move_toward(Index i, const Vec3<Scalar>& target, Scalar weight) {
    if (i < 0 || i >= x_.cols() || !target.allFinite() || !(weight >= Scalar(0)) ||
        !(weight <= Scalar(1)))
      throw std::invalid_argument("abcm::sim::Cloth::move_toward: bad vertex, target or weight");
    if (w_[i] == Scalar(0)) return;
    x_.col(i) += weight * (target - x_.col(i));
  }

  /// @brief Replaces the rigid colliders (capsules, table frame) that the free particles are
  /// pushed out of in every step: after the prediction and again after the constraint
  /// sweeps, so no free particle ends a step inside one. Contact is frictionless; grasped
  /// particles are not pushed. Reuses the list's storage (no allocation for the same count).
  void set_colliders(const std::vector<CapsuleCollider<Scalar>>& colliders) {
    colliders_.assign(colliders.begin(), colliders.end());
  }
  /// The colliders.
  const std::vector<CapsuleCollider<Scalar>>& colliders() const { return colliders_; }
  /// Particle-steps with the predicted position inside a collider, since reset_contacts().
  long contact_count() const { return contact_count_; }
  /// Sum over those particle-steps of the depth pushed out, metres, since reset_contacts().
  Scalar contact_push() const { return contact_push_; }
  /// Sets contact_count() and contact_push() to 0.
  void reset_contacts() {
    contact_count_ = 0;
    contact_push_ = Scalar(0);
  }

  /// @brief Advances the cloth by one fixed time step.
  void step() {
    using std::exp;
    const Scalar dt = settings_.time_step;
    const Scalar keep = exp(-settings_.damping * dt);
    const Index n = x_.cols();
    prev_ = x_;
    for (Index i = 0; i < n; ++i) {
      if (w_[i] == Scalar(0)) continue;
      v_.col(i) *= keep;
      v_(2, i) -= settings_.gravity * dt;
      x_.col(i) += dt * v_.col(i);
    }
    for (std::size_t k = 0; k < grasped_.size(); ++k)
      x_.col(grasped_[k]) = hand_ + hand_rotation_ * offsets_[k];
    collide(true);
    pred_z_ = x_.row(2).transpose();
    SolverSettings<Scalar> s;
    s.iterations = settings_.iterations;
    s.time_step = dt;
    s.measure = false;
    solver_.solve(x_, w_, s);
    collide(false);
    apply_friction();
    const Scalar vmax = settings_.max_speed;
    for (Index i = 0; i < n; ++i) {
      if (!x_.col(i).allFinite()) x_.col(i) = prev_.col(i);  // never propagate NaN
      Vec3<Scalar> vel = (x_.col(i) - prev_.col(i)) / dt;
      const Scalar sp = vel.norm();
      if (sp > vmax) vel *= vmax / sp;
      v_.col(i) = vel;
    }
    ++steps_;
  }

  /// Number of steps taken.
  long steps() const { return steps_; }

 private:
  /// Pushes free particles out of the colliders; `count` adds them to the contact figures.
  void collide(bool count) {
    if (colliders_.empty()) return;
    for (Index i = 0; i < x_.cols(); ++i) {
      if (w_[i] == Scalar(0)) continue;
      Scalar moved = Scalar(0);
      for (const auto& c : colliders_)
        moved += c.push_out(x_.col(i));
      if (moved > Scalar(0)) {
        // a particle pushed into the table by a collider stays above it
        if (x_(2, i) < min_z_[i]) x_(2, i) = min_z_[i];
        if (count) {
          ++contact_count_;
          contact_push_ += moved;
        }
      }
    }
  }

  void apply_friction() {
    using std::sqrt;
    const Scalar mu = settings_.friction;
    for (Index i = 0; i < x_.cols(); ++i) {
      if (w_[i] == Scalar(0)) continue;
      const Scalar depth = min_z_[i] - pred_z_[i];
      if (!(depth > Scalar(0)) || x_(2, i) > min_z_[i] + Scalar(1e-5)) continue;
      const Scalar dx = x_(0, i) - prev_(0, i), dy = x_(1, i) - prev_(1, i);
      const Scalar d = sqrt(dx * dx + dy * dy);
      if (!(d > Scalar(0))) continue;
      const Scalar f = mu * depth >= d ? Scalar(1) : mu * depth / d;
      x_(0, i) -= f * dx;
      x_(1, i) -= f * dy;
    }
  }

  ClothSettings<Scalar> settings_;
  Points3<Scalar> x_, v_, prev_;
  VecX<Scalar> w_, free_w_, min_z_, pred_z_;
  ClothSolver solver_;
  std::vector<Index> grasped_;
  std::vector<Vec3<Scalar>> offsets_;
  std::vector<CapsuleCollider<Scalar>> colliders_;
  long contact_count_ = 0;
  Scalar contact_push_ = Scalar(0);
  Vec3<Scalar> hand_ = Vec3<Scalar>::Zero();
  Eigen::Matrix<Scalar, 3, 3> hand_rotation_ = Eigen::Matrix<Scalar, 3, 3>::Identity();
  long steps_ = 0;
};

}  // namespace abcm::sim
