// SPDX-License-Identifier: BSD-3-Clause
/// @file serial_chain.hpp
/// @brief Serial revolute kinematic chains in Denavit-Hartenberg form: forward
/// kinematics, the geometric Jacobian and joint limits (Sec. VIII-C).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "../core/config.hpp"

namespace abcm::robot {

/// @brief One revolute joint in standard Denavit-Hartenberg convention:
/// \f$ T_i = R_z(\theta_i + \theta_{0}) T_z(d) T_x(a) R_x(\alpha) \f$.
template <class Scalar>
struct DhJoint {
  Scalar alpha = Scalar(0);              ///< link twist (rad)
  Scalar a = Scalar(0);                  ///< link length (m)
  Scalar d = Scalar(0);                  ///< link offset (m)
  Scalar theta_offset = Scalar(0);       ///< joint angle offset (rad)
  Scalar min_angle = Scalar(-EIGEN_PI);  ///< lower joint limit (rad)
  Scalar max_angle = Scalar(EIGEN_PI);   ///< upper joint limit (rad)
};

/// @brief A serial chain of revolute joints between a base pose and a tool pose.
///
/// The tool transform (flange to tool centre point) makes a held object, e.g. the
/// rod of Sec. VIII-C, an extension of the kinematic chain.
template <class Scalar_>
class SerialChain {
 public:
  using Scalar = Scalar_;                                         ///< the scalar type
  using Isometry = Eigen::Transform<Scalar, 3, Eigen::Isometry>;  ///< a rigid pose
  using JointVector = VecX<Scalar>;                               ///< one value per joint
  /// Geometric Jacobian: linear velocity (rows 0-2) and angular velocity (rows 3-5) per joint.
  using Jacobian = Eigen::Matrix<Scalar, 6, Eigen::Dynamic>;

  SerialChain() = default;
  /// A chain of `joints`, mounted at `base` (world from base), with tool transform `tool`.
  SerialChain(std::vector<DhJoint<Scalar>> joints, const Isometry& base = Isometry::Identity(),
              const Isometry& tool = Isometry::Identity())
      : joints_(std::move(joints)), base_(base), tool_(tool) {}

  /// Number of joints.
  Index dof() const { return static_cast<Index>(joints_.size()); }
  /// The joints.
  const std::vector<DhJoint<Scalar>>& joints() const { return joints_; }
  /// World from base.
  const Isometry& base() const { return base_; }
  /// Flange from tool centre point.
  const Isometry& tool() const { return tool_; }
  /// Sets the base pose (world from base).
  void set_base(const Isometry& base) { base_ = base; }
  /// Sets the tool transform (flange from tool centre point).
  void set_tool(const Isometry& tool) { tool_ = tool; }

  /// Lower joint limits.
  JointVector lower_limits() const {
    JointVector l(dof());
    for (Index i = 0; i < dof(); ++i)
      l[i] = joints_[static_cast<std::size_t>(i)].min_angle;
    return l;
  }
  /// Upper joint limits.
  JointVector upper_limits() const {
    JointVector u(dof());
    for (Index i = 0; i < dof(); ++i)
      u[i] = joints_[static_cast<std::size_t>(i)].max_angle;
    return u;
  }
  /// `q` clamped into the joint limits.
  JointVector clamp_to_limits(const JointVector& q) const {
    return q.cwiseMax(lower_limits()).cwiseMin(upper_limits());
  }
  /// True when every joint of `q` is within its limits.
  bool within_limits(const JointVector& q) const {
    return q.size() == dof() && (q.array() >= lower_limits().array()).all() &&
           (q.array() <= upper_limits().array()).all();
  }

  /// @brief World pose of the tool centre point at joint angles `q`.
  /// @throws std::invalid_argument if `q` has the wrong size or is not finite.
  Isometry forward(const JointVector& q) const {
    check(q);
    Isometry T = base_;
    for (Index i = 0; i < dof(); ++i)
      T = T * link(i, q[i]);
    return T * tool_;
  }

  /// @brief Geometric Jacobian (6 x dof: linear velocity of the tool centre point on
  /// top, angular velocity below) in the world frame: column i is
  /// \f$ [z_{i} \times (p - o_{i});\ z_{i}] \f$.
  Jacobian jacobian(const JointVector& q) const {
    check(q);
    std::vector<Isometry> frames;
    frames.reserve(joints_.size() + 1);
    Isometry T = base_;
    frames.push_back(T);
    for (Index i = 0; i < dof(); ++i) {
      T = T * link(i, q[i]);
      frames.push_back(T);
    }
    const Vec3<Scalar> p = (T * tool_).translation();
    Jacobian J(6, dof());
    for (Index i = 0; i < dof(); ++i) {
      const Isometry& F = frames[static_cast<std::size_t>(i)];
      const Vec3<Scalar> z = F.linear().col(2);
      J.template block<3, 1>(0, i) = z.cross(p - F.translation());
      J.template block<3, 1>(3, i) = z;
    }
    return J;
  }

 private:
  void check(const JointVector& q) const {
    if (q.size() != dof())
      throw std::invalid_argument("abcm::robot::SerialChain: wrong joint count");
    if (!q.allFinite())
      throw std::invalid_argument("abcm::robot::SerialChain: non-finite joint angle");
  }

  Isometry link(Index i, Scalar q) const {
    const DhJoint<Scalar>& j = joints_[static_cast<std::size_t>(i)];
    using std::cos;
    using std::sin;
    const Scalar th = q + j.theta_offset;
    const Scalar ct = cos(th), st = sin(th), ca = cos(j.alpha), sa = sin(j.alpha);
    Isometry T = Isometry::Identity();
    T.matrix() << ct, -st * ca, st * sa, j.a * ct,  //
        st, ct * ca, -ct * sa, j.a * st,            //
        Scalar(0), sa, ca, j.d,                     //
        Scalar(0), Scalar(0), Scalar(0), Scalar(1);
    return T;
  }

  std::vector<DhJoint<Scalar>> joints_;
  Isometry base_ = Isometry::Identity();
  Isometry tool_ = Isometry::Identity();
};

}  // namespace abcm::robot
