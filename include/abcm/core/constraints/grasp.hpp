// SPDX-License-Identifier: BSD-3-Clause
/// @file grasp.hpp
/// @brief Grasp constraint: a particle held by a gripper, tied to a point fixed in the
/// gripper's frame whose pose is given per frame (not in the paper; CDCPD2's gripper
/// constraints).
#pragma once

#include <algorithm>
#include <cmath>

#include "constraint.hpp"

namespace abcm {

/// @brief Ties one particle to a point fixed in a rigid frame (a gripper, a tracked hand):
/// \f$ C(p) = |p - q| - \min(|p - q|, r) \f$ with the target \f$ q = R\, l + t \f$, where
/// \f$ l \f$ is the particle's position in the gripper frame at grasp time, \f$ (R, t) \f$
/// the gripper's current pose and \f$ r \ge 0 \f$ a slack radius (how far the held cloth
/// may move in the fingers; 0 = rigidly held). Gradient \f$ (p - q)/|p - q| \f$ outside
/// the slack ball, zero inside.
///
/// The pose is data of the constraint, changed each frame with set_pose(); the solver
/// needs nothing else. A particle on its target (within rounding) gives C = 0 and a zero
/// gradient, never NaN.
template <class Scalar_>
struct GraspConstraint {
  /// Scalar type (float, double or an automatic-differentiation scalar).
  using Scalar = Scalar_;
  /// One particle.
  static constexpr int arity = 1;

  Index particle_index = 0;                    ///< store index of the held particle
  Vec3<Scalar> local = Vec3<Scalar>::Zero();   ///< its position in the gripper frame
  Vec3<Scalar> target = Vec3<Scalar>::Zero();  ///< \f$ q = R l + t \f$ for the current pose
  Scalar slack = Scalar(0);                    ///< slack radius r (>= 0)
  int grasp_id = 0;                            ///< which grasp holds the particle
  ConstraintSettings<Scalar> settings;         ///< strength and compliance

  /// @brief The constraint holding particle `i`, now at `p`, by a gripper at pose (R, t).
  static GraspConstraint hold(Index i, const Vec3<Scalar>& p, const Eigen::Matrix<Scalar, 3, 3>& R,
                              const Vec3<Scalar>& t, Scalar slack = Scalar(0), int id = 0,
                              ConstraintSettings<Scalar> s = {}) {
    GraspConstraint c;
    c.particle_index = i;
    c.local = R.transpose() * (p - t);
    c.target = p;
    c.slack = slack;
    c.grasp_id = id;
    c.settings = s;
    return c;
  }

  /// Moves the target with the gripper, now at pose (R, t).
  void set_pose(const Eigen::Matrix<Scalar, 3, 3>& R, const Vec3<Scalar>& t) {
    target = R * local + t;
  }

  /// Always Equality: zero inside the slack ball.
  ConstraintKind kind() const { return ConstraintKind::Equality; }
  /// 1.
  Index size() const { return 1; }
  /// Store index of the held particle.
  Index particle(Index) const { return particle_index; }

  /// C at positions `x`.
  template <class X>
  Scalar value(const X& x) const {
    using std::min;
    const Scalar d = (Vec3<Scalar>(x.col(particle_index)) - target).norm();
    return d - min(d, slack);
  }

  /// C and its gradient into the 3 x 1 matrix `g`.
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    using std::sqrt;
    const Vec3<Scalar> d = Vec3<Scalar>(x.col(particle_index)) - target;
    const Scalar sq = d.squaredNorm();
    if (!(sq > detail::tiny_squared_norm<Scalar>()) || !(sq > slack * slack)) {
      g.setZero();
      return Scalar(0);
    }
    const Scalar len = sqrt(sq);
    g.col(0) = d / len;
    return len - slack;
  }
};

}  // namespace abcm
