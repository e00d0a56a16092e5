// SPDX-License-Identifier: BSD-3-Clause
/// @file hand_estimate.hpp
/// @brief Where a hand holds the cloth, from its pixels in an organized cloud (a skin
/// segmentation or a robot's own mask): the hand end of the arm, a sphere fitted to it, and
/// the sphere's lowest point.
///
/// Not in the paper. When no kinematics tell the tracker where the grasp is (a human hand),
/// the foreign-object mask the tracker is given anyway still shows the hand. The masked
/// points form an arm reaching down to the cloth: their principal axis, oriented downward,
/// ends at the hand; the points within `tip_length` of that end are the hand's visible
/// surface, a cap of a rounded fist; the sphere through them (algebraic least squares) has
/// its lowest point where the fingers meet the cloth.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "../core/config.hpp"
#include "cloud_traits.hpp"

namespace abcm::perception {

/// @brief Parameters of HandEstimator (every field has a working default).
template <class Scalar>
struct HandEstimateSettings {
  /// Length of the arm's end taken as the hand (m), along the arm's axis.
  Scalar tip_length = Scalar(0.07);
  int min_points = 50;  ///< fewer masked points with depth: no estimate
  /// A fitted sphere smaller than this (m) is not a hand: no estimate.
  Scalar min_radius = Scalar(0.01);
  Scalar max_radius = Scalar(0.15);  ///< nor one larger than this (m)
  /// A fit whose RMS distance of the hand's points to the sphere exceeds this fraction of
  /// its radius is not a hand (a flat patch, two objects): no estimate.
  Scalar max_residual = Scalar(0.15);
};

/// @brief Result of HandEstimator::estimate().
template <class Scalar>
struct HandEstimate {
  bool found = false;                          ///< a hand was seen and fitted
  Vec3<Scalar> grasp = Vec3<Scalar>::Zero();   ///< lowest point of the sphere (model frame)
  Vec3<Scalar> centre = Vec3<Scalar>::Zero();  ///< sphere centre (model frame)
  Scalar radius = Scalar(0);                   ///< sphere radius (m)
  int points = 0;                              ///< masked points with depth
  int tip_points = 0;                          ///< of them, in the hand's end (the fit)
  Scalar residual = Scalar(0);                 ///< RMS distance of those points to the sphere (m)
};

/// @brief Estimates the hand of the masked pixels of organized clouds (see the file comment).
/// Reuses its buffers: no allocation once they have grown to a frame's masked point count.
template <class Scalar>
class HandEstimator {
 public:
  /// @throws std::invalid_argument for settings out of range.
  explicit HandEstimator(const HandEstimateSettings<Scalar>& settings = {}) : settings_(settings) {
    if (!(settings.tip_length > Scalar(0)) || settings.min_points < 4 ||
        !(settings.min_radius > Scalar(0)) || !(settings.max_radius > settings.min_radius) ||
        !(settings.max_residual > Scalar(0)))
      throw std::invalid_argument(
          "abcm::perception::HandEstimateSettings: need tip_length > 0, min_points >= 4, "
          "0 < min_radius < max_radius, max_residual > 0");
  }

  /// @brief The hand of the pixels with a non-zero `mask` entry (row-major, width x height
  /// of `cloud`) in `cloud`, moved to the model frame by `p_model = rotation * p + translation`;
  /// `up` is the model frame's upward direction (the table normal).
  /// Pixels without finite depth are skipped. A null mask: no estimate.
  template <class Cloud>
  HandEstimate<Scalar> estimate(const Cloud& cloud, const std::uint8_t* mask,
                                const Eigen::Matrix<Scalar, 3, 3>& rotation,
                                const Vec3<Scalar>& translation,
                                const Vec3<Scalar>& up = Vec3<Scalar>::UnitZ()) {
    HandEstimate<Scalar> out;
    if (!mask) return out;
    using Traits = CloudTraits<Cloud>;
    const Index W = Traits::width(cloud), H = Traits::height(cloud);
    points_.clear();
    for (Index v = 0; v < H; ++v)
      for (Index u = 0; u < W; ++u) {
        if (!mask[std::size_t(v) * std::size_t(W) + std::size_t(u)]) continue;
        const Vec3<Scalar> p = Traits::point(cloud, u, v).template cast<Scalar>();
        if (p.allFinite()) points_.push_back(rotation * p + translation);
      }
    out.points = int(points_.size());
    if (out.points < settings_.min_points) return out;
    // the arm's axis, oriented downward: its far end is the hand
    Vec3<Scalar> mean = Vec3<Scalar>::Zero();
    for (const auto& p : points_)
      mean += p;
    mean /= Scalar(points_.size());
    Eigen::Matrix<Scalar, 3, 3> C = Eigen::Matrix<Scalar, 3, 3>::Zero();
    for (const auto& p : points_)
      C += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 3, 3>> es(C);
    Vec3<Scalar> axis = es.eigenvectors().col(2);
    if (axis.dot(up) > Scalar(0)) axis = -axis;
    Scalar end = -std::numeric_limits<Scalar>::infinity();
    for (const auto& p : points_)
      end = std::max(end, axis.dot(p - mean));
    // sphere through the hand's end: |p|^2 = 2 c.p + k, k = r^2 - |c|^2 (about `mean`)
    Eigen::Matrix<Scalar, 4, 4> AtA = Eigen::Matrix<Scalar, 4, 4>::Zero();
    Eigen::Matrix<Scalar, 4, 1> Atb = Eigen::Matrix<Scalar, 4, 1>::Zero();
    int n = 0;
    for (const auto& p : points_) {
      if (axis.dot(p - mean) < end - settings_.tip_length) continue;
      const Vec3<Scalar> q = p - mean;
      Eigen::Matrix<Scalar, 4, 1> a;
      a << Scalar(2) * q, Scalar(1);
      AtA += a * a.transpose();
      Atb += a * q.squaredNorm();
      ++n;
    }
    out.tip_points = n;
    if (n < settings_.min_points) return out;
    const Eigen::Matrix<Scalar, 4, 1> x = AtA.colPivHouseholderQr().solve(Atb);
    const Vec3<Scalar> c = x.template head<3>();
    const Scalar r2 = x[3] + c.squaredNorm();
    if (!x.allFinite() || !(r2 > Scalar(0))) return out;
    const Scalar r = std::sqrt(r2);
    if (r < settings_.min_radius || r > settings_.max_radius) return out;
    double sum = 0.0;
    for (const auto& p : points_)
      if (axis.dot(p - mean) >= end - settings_.tip_length) {
        const Scalar d = (p - mean - c).norm() - r;
        sum += double(d * d);
      }
    out.residual = Scalar(std::sqrt(sum / double(n)));
    out.centre = c + mean;
    out.radius = r;
    if (!(out.residual <= settings_.max_residual * r)) return out;
    out.found = true;
    out.grasp = out.centre - r * up.normalized();
    return out;
  }

  /// The settings.
  const HandEstimateSettings<Scalar>& settings() const { return settings_; }

 private:
  HandEstimateSettings<Scalar> settings_;
  std::vector<Vec3<Scalar>> points_;
};

}  // namespace abcm::perception
