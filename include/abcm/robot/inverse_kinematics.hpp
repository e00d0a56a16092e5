// SPDX-License-Identifier: BSD-3-Clause
/// @file inverse_kinematics.hpp
/// @brief Damped least-squares inverse kinematics with joint limits.
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "serial_chain.hpp"

namespace abcm::robot {

/// What an IK target constrains.
enum class IkMode {
  Pose,            ///< position and full orientation of the tool (6 DOF)
  PositionAndAxis  ///< position and the direction of the tool z axis (5 DOF; the roll about
                   ///< the axis is free, as for a rod)
};

/// @brief Target of an inverse-kinematics query.
template <class Scalar>
struct IkTarget {
  Vec3<Scalar> position = Vec3<Scalar>::Zero();  ///< tool centre point
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< IkMode::Pose
  Vec3<Scalar> axis = Vec3<Scalar>::UnitZ();  ///< tool z direction for IkMode::PositionAndAxis
  IkMode mode = IkMode::Pose;                 ///< which of the above are used
};

/// @brief Settings of solve_ik().
template <class Scalar>
struct IkSettings {
  int max_iterations = 200;                     ///< iteration cap
  Scalar damping = Scalar(0.05);                ///< DLS damping \f$ \lambda \f$
  Scalar position_tolerance = Scalar(1e-4);     ///< m
  Scalar orientation_tolerance = Scalar(1e-3);  ///< rad
  Scalar max_step = Scalar(0.2);                ///< largest joint change per iteration (rad)
  Scalar orientation_weight = Scalar(0.3);      ///< m per rad in the error vector
};

/// @brief Result of solve_ik().
template <class Scalar>
struct IkResult {
  VecX<Scalar> q;                        ///< joint angles (always within limits)
  bool converged = false;                ///< both tolerances met
  Scalar position_error = Scalar(0);     ///< m
  Scalar orientation_error = Scalar(0);  ///< rad
  int iterations = 0;                    ///< iterations used
};

/// @brief Tool pose error (position error, orientation error as a rotation vector) of
/// `current` against `target`.
template <class Scalar>
Eigen::Matrix<Scalar, 6, 1> pose_error(const typename SerialChain<Scalar>::Isometry& current,
                                       const IkTarget<Scalar>& target) {
  Eigen::Matrix<Scalar, 6, 1> e;
  e.template head<3>() = target.position - current.translation();
  if (target.mode == IkMode::Pose) {
    const Eigen::AngleAxis<Scalar> aa(target.rotation * current.linear().transpose());
    e.template tail<3>() = aa.axis() * aa.angle();
  } else {
    const Vec3<Scalar> z = current.linear().col(2);
    const Vec3<Scalar> t = target.axis.normalized();
    const Vec3<Scalar> c = z.cross(t);
    using std::atan2;
    const Scalar s = c.norm();
    const Scalar angle = atan2(s, z.dot(t));
    if (s > Scalar(1e-12)) {
      e.template tail<3>() = c / s * angle;
    } else if (angle > Scalar(1)) {  // anti-parallel: any perpendicular axis
      const Vec3<Scalar> p = z.unitOrthogonal();
      e.template tail<3>() = p * angle;
    } else {
      e.template tail<3>().setZero();
    }
  }
  return e;
}

/// @brief Damped least-squares IK: \f$ \Delta q = J^T (J J^T + \lambda^2 I)^{-1} e \f$, iterated
/// from `q0` with every iterate clamped to the joint limits; the damping adapts
/// (raised when a step does not reduce the error, lowered when it does).
/// @throws std::invalid_argument for a wrong-sized or non-finite `q0` or target.
template <class Scalar>
IkResult<Scalar> solve_ik(const SerialChain<Scalar>& chain, const IkTarget<Scalar>& target,
                          const VecX<Scalar>& q0, const IkSettings<Scalar>& settings = {}) {
  if (!target.position.allFinite() || !target.rotation.allFinite() || !target.axis.allFinite() ||
      (target.mode == IkMode::PositionAndAxis && !(target.axis.squaredNorm() > Scalar(0))))
    throw std::invalid_argument("abcm::robot::solve_ik: non-finite or degenerate target");
  IkResult<Scalar> r;
  r.q = chain.clamp_to_limits(q0);
  const Scalar w = settings.orientation_weight;
  auto weighted_error = [&](const VecX<Scalar>& q, typename SerialChain<Scalar>::Isometry& T) {
    T = chain.forward(q);
    Eigen::Matrix<Scalar, 6, 1> e = pose_error<Scalar>(T, target);
    e.template tail<3>() *= w;
    return e;
  };
  typename SerialChain<Scalar>::Isometry T;
  Eigen::Matrix<Scalar, 6, 1> e = weighted_error(r.q, T);
  Scalar lambda = settings.damping;
  for (int it = 0;; ++it) {
    r.position_error = e.template head<3>().norm();
    r.orientation_error = e.template tail<3>().norm() / w;
    r.iterations = it;
    if (r.position_error <= settings.position_tolerance &&
        r.orientation_error <= settings.orientation_tolerance) {
      r.converged = true;
      break;
    }
    if (it == settings.max_iterations) break;
    auto J = chain.jacobian(r.q);
    J.template bottomRows<3>() *= w;
    if (target.mode == IkMode::PositionAndAxis) {
      // Remove the roll about the tool axis from the orientation rows.
      const Vec3<Scalar> z = T.linear().col(2);
      const Eigen::Matrix<Scalar, 3, 3> P =
          Eigen::Matrix<Scalar, 3, 3>::Identity() - z * z.transpose();
      J.template bottomRows<3>() = P * J.template bottomRows<3>();
    }
    // Levenberg-Marquardt style damping: a step that does not reduce the error is
    // rejected and the damping raised; an accepted step lowers it again.
    const Eigen::Matrix<Scalar, 6, 6> JJt = J * J.transpose();
    bool accepted = false;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      const Eigen::Matrix<Scalar, 6, 6> A =
          JJt + lambda * lambda * Eigen::Matrix<Scalar, 6, 6>::Identity();
      VecX<Scalar> dq = J.transpose() * A.ldlt().solve(e);
      const Scalar m = dq.cwiseAbs().maxCoeff();
      if (m > settings.max_step) dq *= settings.max_step / m;
      if (!dq.allFinite()) break;
      const VecX<Scalar> q_next = chain.clamp_to_limits(VecX<Scalar>(r.q + dq));
      typename SerialChain<Scalar>::Isometry T_next;
      const Eigen::Matrix<Scalar, 6, 1> e_next = weighted_error(q_next, T_next);
      if (e_next.squaredNorm() < e.squaredNorm()) {
        r.q = q_next;
        e = e_next;
        T = T_next;
        lambda = std::max(lambda * Scalar(0.5), Scalar(1e-4));
        accepted = true;
      } else {
        lambda *= Scalar(4);
      }
    }
    if (!accepted) break;  // a local minimum (e.g. the target is out of reach)
  }
  return r;
}

}  // namespace abcm::robot
