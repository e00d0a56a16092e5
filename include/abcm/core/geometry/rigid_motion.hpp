// SPDX-License-Identifier: BSD-3-Clause
/// @file rigid_motion.hpp
/// @brief Rigid motions and their least-squares fit to corresponding points (Kabsch).
#pragma once

#include <Eigen/SVD>

#include "../config.hpp"
#include "polygon.hpp"

namespace abcm {

/// @brief A rigid motion \f$ x \mapsto R x + t \f$.
template <class Scalar>
struct RigidMotion {
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< R
  Vec3<Scalar> translation = Vec3<Scalar>::Zero();                                 ///< t
};

namespace detail {
/// The proper rotation R maximising \f$ \mathrm{tr}(R H) \f$ for the cross-covariance
/// \f$ H = \sum_i (a_i - \bar a)(b_i - \bar b)^T \f$ (Kabsch); identity if not finite.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> kabsch_rotation(const Eigen::Matrix<Scalar, 3, 3>& H) {
  Eigen::JacobiSVD<Eigen::Matrix<Scalar, 3, 3>> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<Scalar, 3, 3> V = svd.matrixV();
  Eigen::Matrix<Scalar, 3, 3> R = V * svd.matrixU().transpose();
  if (R.determinant() < Scalar(0)) {
    V.col(2) = -V.col(2);
    R = V * svd.matrixU().transpose();
  }
  if (!R.allFinite()) R.setIdentity();
  return R;
}

/// @brief The rigid motion taking points with centroid `ca` onto corresponding points with
/// centroid `cb`, given their cross-covariance `H` (see kabsch_rotation()):
/// \f$ R = \mathrm{kabsch}(H) \f$, \f$ t = \bar b - R \bar a \f$.
template <class Scalar>
RigidMotion<Scalar> rigid_motion_from_covariance(const Eigen::Matrix<Scalar, 3, 3>& H,
                                                 const Vec3<Scalar>& ca, const Vec3<Scalar>& cb) {
  RigidMotion<Scalar> m;
  m.rotation = kabsch_rotation(H);
  m.translation = cb - m.rotation * ca;
  return m;
}
}  // namespace detail

/// @brief Least-squares rigid motion taking the points `from` onto `to` (same size, 3 x K,
/// K >= 1): Kabsch's method, a proper rotation (det R = +1). Degenerate point sets (coincident
/// or collinear) give one of the minimisers, never NaN for finite input. No heap allocation.
template <class DerivedA, class DerivedB>
RigidMotion<ScalarOf<DerivedA>> best_rigid_motion(const Eigen::MatrixBase<DerivedA>& from,
                                                  const Eigen::MatrixBase<DerivedB>& to) {
  using S = ScalarOf<DerivedA>;
  ABCM_ASSERT(from.rows() == 3 && to.rows() == 3 && from.cols() == to.cols() && from.cols() >= 1,
              "best_rigid_motion needs two 3 x K matrices, K >= 1");
  const Vec3<S> ca = mean_point(from), cb = mean_point(to);
  Eigen::Matrix<S, 3, 3> H = Eigen::Matrix<S, 3, 3>::Zero();
  for (Index i = 0; i < from.cols(); ++i)
    H.noalias() += (from.col(i) - ca) * (to.col(i) - cb).transpose();
  return detail::rigid_motion_from_covariance(H, ca, cb);
}

}  // namespace abcm
