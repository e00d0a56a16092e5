// SPDX-License-Identifier: BSD-3-Clause
/// @file constraint_checks.hpp
/// @brief Shared checks for any constraint type meeting the requirements of
/// include/abcm/core/constraints/constraint.hpp: gradients against central
/// finite differences and against Eigen::AutoDiffScalar, and the projection
/// properties every kind must have. Write a property once, check it for every kind.
#pragma once

#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <unsupported/Eigen/AutoDiff>

namespace abcm::test {

/// Automatic-differentiation scalar used by the gradient checks.
using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

/// Regular N-gon of radius r in the z = 0 plane, counter-clockwise (normal +z).
template <class S>
Points3<S> circle(Index n, S radius = S(0.1)) {
  Points3<S> P(3, n);
  for (Index i = 0; i < n; ++i) {
    const double t = 2.0 * EIGEN_PI * double(i) / double(n);
    P.col(i) << S(double(radius) * std::cos(t)), S(double(radius) * std::sin(t)), S(0);
  }
  return P;
}

/// Adds uniform noise in [-amplitude, amplitude] to every coordinate (deterministic in `seed`).
template <class S>
Points3<S> perturbed(const Points3<S>& P, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Points3<S> Q = P;
  for (Index i = 0; i < Q.size(); ++i)
    Q.data()[i] = S(double(Q.data()[i]) + u(rng));
  return Q;
}

/// A random rotation (deterministic in `seed`).
template <class S>
Eigen::Matrix<S, 3, 3> random_rotation(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix().cast<S>();
}

/// Analytic gradient of `c` at `x`, 3 x c.size(); the value goes to `value`.
template <class C>
Points3<typename C::Scalar> analytic_gradient(const C& c, const Points3<typename C::Scalar>& x,
                                              typename C::Scalar* value = nullptr) {
  using S = typename C::Scalar;
  Points3<S> g(3, c.size());
  g.setConstant(S(12345));  // evaluate() must overwrite every entry
  Eigen::Ref<Points3<S>> gref(g);
  const S v = c.evaluate(x, gref);
  if (value) *value = v;
  return g;
}

/// Central finite-difference gradient of `c.value` at `x` (step h), 3 x c.size().
template <class C>
Points3<typename C::Scalar> numeric_gradient(const C& c, Points3<typename C::Scalar> x,
                                             typename C::Scalar h) {
  using S = typename C::Scalar;
  Points3<S> g(3, c.size());
  for (Index k = 0; k < c.size(); ++k) {
    const Index p = c.particle(k);
    for (int d = 0; d < 3; ++d) {
      const S keep = x(d, p);
      x(d, p) = keep + h;
      const S plus = c.value(x);
      x(d, p) = keep - h;
      const S minus = c.value(x);
      x(d, p) = keep;
      g(d, k) = (plus - minus) / (S(2) * h);
    }
  }
  return g;
}

/// Gradient of an AutoDiff-scalar constraint `c_ad` at the double positions `x`,
/// 3 x c_ad.size(): every coordinate of the involved particles is seeded.
template <class Cad>
Points3<double> autodiff_gradient(const Cad& c_ad, const Points3<double>& x) {
  const Index n = c_ad.size();
  Points3<AutoDiff> xa(3, x.cols());
  for (Index j = 0; j < x.cols(); ++j)
    for (int d = 0; d < 3; ++d)
      xa(d, j) = AutoDiff(x(d, j), Eigen::VectorXd::Zero(3 * n));
  for (Index k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d)
      xa(d, c_ad.particle(k)).derivatives()[3 * k + d] = 1.0;
  const AutoDiff v = c_ad.value(xa);
  Points3<double> g(3, n);
  for (Index k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d)
      g(d, k) = v.derivatives().size() ? v.derivatives()[3 * k + d] : 0.0;
  return g;
}

/// Checks the analytic gradient against central differences; `rel` is the
/// tolerance relative to the gradient's largest entry (or 1, whichever is larger).
template <class C>
void check_gradient_fd(const C& c, const Points3<typename C::Scalar>& x, double h, double rel) {
  const auto ga = analytic_gradient(c, x);
  const auto gn = numeric_gradient(c, x, typename C::Scalar(h));
  const double scale = std::max(1.0, double(ga.cwiseAbs().maxCoeff()));
  INFO("analytic:\n" << ga << "\nnumeric:\n" << gn);
  CHECK(double((ga - gn).cwiseAbs().maxCoeff()) <= rel * scale);
}

/// Checks the analytic gradient of the double constraint `c` against the AutoDiff
/// gradient of the same constraint instantiated with AutoDiff (`c_ad`).
template <class C, class Cad>
void check_gradient_autodiff(const C& c, const Cad& c_ad, const Points3<double>& x, double rel) {
  const auto ga = analytic_gradient(c, x);
  const auto gd = autodiff_gradient(c_ad, x);
  const double scale = std::max(1.0, ga.cwiseAbs().maxCoeff());
  INFO("analytic:\n" << ga << "\nautodiff:\n" << gd);
  CHECK((ga - gd).cwiseAbs().maxCoeff() <= rel * scale);
}

/// One projection of a violated constraint reduces its violation, and the
/// positions stay finite.
template <class C>
void check_projection_reduces_violation(const C& c, Points3<typename C::Scalar> x) {
  using S = typename C::Scalar;
  const S before = violation(c.kind(), c.value(x));
  REQUIRE(before > S(0));
  Solver<C> solver;
  solver.add(c);
  solver.iterate(x, VecX<S>::Ones(x.cols()));
  const S after = violation(c.kind(), c.value(x));
  CHECK(x.allFinite());
  CHECK(after < before);
}

/// A satisfied constraint leaves every position bit-identical.
template <class C>
void check_satisfied_untouched(const C& c, const Points3<typename C::Scalar>& x) {
  using S = typename C::Scalar;
  REQUIRE(violation(c.kind(), c.value(x)) == S(0));
  Points3<S> y = x;
  Solver<C> solver;
  solver.add(c);
  solver.iterate(y, VecX<S>::Ones(y.cols()));
  CHECK((y.array() == x.array()).all());
}

/// Particles with inverse mass 0 never move, whatever the violation.
template <class C>
void check_pinned_never_move(const C& c, Points3<typename C::Scalar> x, Index pinned) {
  using S = typename C::Scalar;
  const Vec3<S> keep = x.col(pinned);
  VecX<S> w = VecX<S>::Ones(x.cols());
  w[pinned] = S(0);
  Solver<C> solver;
  solver.add(c);
  for (int i = 0; i < 5; ++i)
    solver.iterate(x, w);
  CHECK((x.col(pinned).array() == keep.array()).all());
  CHECK(x.allFinite());
}

/// Value invariant and gradient covariant under a rigid motion x -> R x + t.
template <class C>
void check_rigid_invariance(const C& c, const Points3<typename C::Scalar>& x, unsigned seed,
                            double tol) {
  using S = typename C::Scalar;
  const Eigen::Matrix<S, 3, 3> R = random_rotation<S>(seed);
  const Vec3<S> t(S(0.3), S(-0.2), S(0.5));
  const Points3<S> y = (R * x).colwise() + t;
  S vx, vy;
  const auto gx = analytic_gradient(c, x, &vx);
  const auto gy = analytic_gradient(c, y, &vy);
  CHECK(std::abs(double(vx - vy)) <= tol * std::max(1.0, std::abs(double(vx))));
  const double scale = std::max(1.0, double(gx.cwiseAbs().maxCoeff()));
  CHECK(double((R * gx - gy).cwiseAbs().maxCoeff()) <= tol * scale);
}

/// Value and gradient are finite at `x` (typically degenerate), and a few
/// projections keep the positions finite.
template <class C>
void check_finite_on(const C& c, Points3<typename C::Scalar> x) {
  using S = typename C::Scalar;
  S v;
  const auto g = analytic_gradient(c, x, &v);
  CHECK(std::isfinite(double(v)));
  CHECK(g.allFinite());
  Solver<C> solver;
  solver.add(c);
  for (int i = 0; i < 3; ++i)
    solver.iterate(x, VecX<S>::Ones(x.cols()));
  CHECK(x.allFinite());
}

}  // namespace abcm::test
