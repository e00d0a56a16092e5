// SPDX-License-Identifier: BSD-3-Clause
/// @file metrics.hpp
/// @brief Tracking accuracy measures: the boundary error between a model opening and the
/// true loop (both closed polygons), and how much of a true loop the edges show.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <vector>

#include "registration.hpp"

namespace abcm::perception {

/// @brief Directed mean distance from the vertices of closed polygon `A` to closed polygon
/// `B` (point-to-segment distances, averaged over A's vertices).
/// @throws std::invalid_argument when either polygon is empty.
template <class DA, class DB>
typename DA::Scalar directed_mean_distance(const Eigen::MatrixBase<DA>& A,
                                           const Eigen::MatrixBase<DB>& B) {
  using S = typename DA::Scalar;
  if (A.cols() == 0 || B.cols() == 0)
    throw std::invalid_argument("abcm::perception::directed_mean_distance: empty polygon");
  const Points3<S> Bs = B.template cast<S>();
  S sum(0);
  for (Index i = 0; i < A.cols(); ++i) {
    Vec3<S> q;
    Index nearest;
    // The nearest vertex's two segments hold the closest point for fine polygons; scan all
    // segments to be exact for coarse ones.
    S best = detail::closest_on_loop(Bs, Vec3<S>(A.col(i)), q, nearest);
    for (Index j = 0; j < Bs.cols(); ++j) {
      const Vec3<S> a = Bs.col(j), ab = Bs.col((j + 1) % Bs.cols()) - a;
      const S len2 = ab.squaredNorm();
      S t = len2 > S(0) ? ab.dot(Vec3<S>(A.col(i)) - a) / len2 : S(0);
      t = t < S(0) ? S(0) : (t > S(1) ? S(1) : t);
      best = std::min(best, (a + t * ab - Vec3<S>(A.col(i))).squaredNorm());
    }
    sum += std::sqrt(best);
  }
  return sum / S(A.cols());
}

/// @brief The boundary error between a model opening and the true loop: the mean of the two
/// directed mean distances (model -> truth and truth -> model), in the units of the input.
template <class DA, class DB>
typename DA::Scalar boundary_error(const Eigen::MatrixBase<DA>& model,
                                   const Eigen::MatrixBase<DB>& truth) {
  using S = typename DA::Scalar;
  return S(0.5) * (directed_mean_distance(model, truth) +
                   directed_mean_distance(truth.template cast<S>(), model));
}

/// @brief Edge coverage of a loop: the fraction of its vertices that have at least one edge
/// point within `radius`. It measures how much of a true opening the camera shows at all
/// (a rim hidden under cloth has none), which bounds what any edge-driven tracker can follow.
/// Non-finite edge points are skipped; no edge points give 0.
/// @throws std::invalid_argument for an empty loop or a radius that is not positive.
template <class DL, class DE>
double edge_coverage(const Eigen::MatrixBase<DL>& loop, const Eigen::MatrixBase<DE>& edges,
                     double radius) {
  if (loop.cols() == 0 || !(radius > 0))
    throw std::invalid_argument("abcm::perception::edge_coverage: empty loop or bad radius");
  const Eigen::Matrix<double, 3, Eigen::Dynamic> L = loop.template cast<double>();
  const Eigen::Vector3d lo = L.rowwise().minCoeff().array() - radius;
  const Eigen::Vector3d hi = L.rowwise().maxCoeff().array() + radius;
  const double r2 = radius * radius;
  std::vector<char> covered(std::size_t(L.cols()), 0);
  for (Index e = 0; e < edges.cols(); ++e) {
    const Eigen::Vector3d q = edges.col(e).template cast<double>();
    if (!q.allFinite() || (q.array() < lo.array()).any() || (q.array() > hi.array()).any())
      continue;
    for (Index i = 0; i < L.cols(); ++i)
      if ((L.col(i) - q).squaredNorm() <= r2) covered[std::size_t(i)] = 1;
  }
  return double(std::count(covered.begin(), covered.end(), 1)) / double(L.cols());
}

}  // namespace abcm::perception
