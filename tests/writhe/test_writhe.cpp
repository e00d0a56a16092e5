// SPDX-License-Identifier: BSD-3-Clause
// Writhe (Sec. IV, Eq. 11-12): exact value against independent quadratures of
// the Gauss integral, invariances, the CWF route, Fuller's local formula, the
// analytic gradient against finite differences and automatic differentiation,
// and degenerate input.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <random>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "math_constants.hpp"

namespace {

using abcm::Index;
using abcm::Points3;
using Curve = std::function<Eigen::Vector3d(double)>;
using abcm::test::kPi;

// Smooth closed curves on [0, 2 pi) and their derivatives.
struct Smooth {
  Curve r, dr;
};

Smooth torus_knot(int p, int q, double R = 2.0, double a = 0.8) {
  return {[=](double t) {
            const double rr = R + a * std::cos(q * t);
            return Eigen::Vector3d(rr * std::cos(p * t), rr * std::sin(p * t), a * std::sin(q * t));
          },
          [=](double t) {
            const double rr = R + a * std::cos(q * t), drr = -a * q * std::sin(q * t);
            return Eigen::Vector3d(drr * std::cos(p * t) - p * rr * std::sin(p * t),
                                   drr * std::sin(p * t) + p * rr * std::cos(p * t),
                                   a * q * std::cos(q * t));
          }};
}

Smooth trefoil() {
  return {[](double t) {
            return Eigen::Vector3d(std::sin(t) + 2 * std::sin(2 * t),
                                   std::cos(t) - 2 * std::cos(2 * t), -std::sin(3 * t));
          },
          [](double t) {
            return Eigen::Vector3d(std::cos(t) + 4 * std::cos(2 * t),
                                   -std::sin(t) + 4 * std::sin(2 * t), -3 * std::cos(3 * t));
          }};
}

// A chiral curve on the unit sphere (oscillating latitude).
Smooth on_sphere() {
  return {[](double t) {
            const double phi =
                0.6 * std::sin(3 * t) + 0.4 * std::cos(2 * t + 0.5) + 0.2 * std::sin(5 * t + 1);
            return Eigen::Vector3d(std::cos(t) * std::cos(phi), std::sin(t) * std::cos(phi),
                                   std::sin(phi));
          },
          [](double t) {
            const double phi =
                0.6 * std::sin(3 * t) + 0.4 * std::cos(2 * t + 0.5) + 0.2 * std::sin(5 * t + 1);
            const double dphi =
                1.8 * std::cos(3 * t) - 0.8 * std::sin(2 * t + 0.5) + std::cos(5 * t + 1);
            return Eigen::Vector3d(
                -std::sin(t) * std::cos(phi) - std::cos(t) * std::sin(phi) * dphi,
                std::cos(t) * std::cos(phi) - std::sin(t) * std::sin(phi) * dphi,
                std::cos(phi) * dphi);
          }};
}

Points3<double> sample(const Smooth& c, int n) {
  Points3<double> P(3, n);
  for (int k = 0; k < n; ++k)
    P.col(k) = c.r(2 * kPi * k / n);
  return P;
}

Points3<double> perturbed(Points3<double> P, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (Index k = 0; k < P.size(); ++k)
    P.data()[k] += u(rng);
  return P;
}

// Eq. (11) for a smooth curve: midpoint rule in s and t with the t grid offset
// by half a step (the integrand is continuous, ~ u|u| at the diagonal).
double smooth_gauss_integral(const Smooth& c, int m) {
  const double h = 2 * kPi / m;
  std::vector<Eigen::Vector3d> r0(m), d0(m), r1(m), d1(m);
  for (int k = 0; k < m; ++k) {
    r0[k] = c.r(k * h);
    d0[k] = c.dr(k * h);
    r1[k] = c.r((k + 0.5) * h);
    d1[k] = c.dr((k + 0.5) * h);
  }
  double sum = 0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d d = r0[i] - r1[j];
      const double len = d.norm();
      sum += d0[i].cross(d1[j]).dot(d) / (len * len * len);
    }
  return sum * h * h / (4 * kPi);
}

// Eq. (11) for a polygon, brute force: composite Gauss-Legendre (pieces x 16
// nodes per segment) over every ordered pair of non-adjacent segments. Shares no
// code with abcm::writhe.
double polygon_gauss_integral(const Points3<double>& P, int pieces) {
  static const double x8[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                               0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                               0.9445750230732326, 0.9894009349916499};
  static const double w8[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                               0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                               0.0622535239386479, 0.0271524594117541};
  std::vector<double> node, weight;
  for (int p = 0; p < pieces; ++p)
    for (int k = 0; k < 8; ++k)
      for (int s = -1; s <= 1; s += 2) {
        node.push_back((p + 0.5 + 0.5 * s * x8[k]) / pieces);
        weight.push_back(0.5 * w8[k] / pieces);
      }
  const Index n = P.cols();
  double sum = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) {
      const Index d = std::abs(i - j);
      if (d <= 1 || d == n - 1) continue;
      const Eigen::Vector3d pi = P.col(i), ai = P.col((i + 1) % n) - pi;
      const Eigen::Vector3d pj = P.col(j), aj = P.col((j + 1) % n) - pj;
      const Eigen::Vector3d c = ai.cross(aj);
      for (std::size_t a = 0; a < node.size(); ++a)
        for (std::size_t b = 0; b < node.size(); ++b) {
          const Eigen::Vector3d r = pi + node[a] * ai - pj - node[b] * aj;
          const double len = r.norm();
          sum += weight[a] * weight[b] * c.dot(r) / (len * len * len);
        }
    }
  return sum / (4 * kPi);
}

Eigen::Matrix3d rotation(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

double rel_err(double a, double b) {
  return std::abs(a - b) / std::max(1e-300, std::abs(b));
}

}  // namespace

TEST_CASE("writhe equals a brute-force quadrature of Eq. (11) per segment pair", "[writhe]") {
  struct Case {
    Points3<double> P;
    int pieces;
  };
  std::vector<Case> cases;
  cases.push_back({sample(torus_knot(2, 3), 32), 3});
  cases.push_back({sample(torus_knot(3, 2), 40), 3});
  cases.push_back({sample(trefoil(), 36), 3});
  cases.push_back({perturbed(sample(torus_knot(2, 5), 48), 0.05, 3u), 2});
  cases.push_back({perturbed(sample(trefoil(), 16), 0.2, 5u), 6});
  for (const auto& c : cases) {
    const double reference = polygon_gauss_integral(c.P, c.pieces);
    const double wr = abcm::writhe(c.P);
    CAPTURE(c.P.cols(), wr, reference);
    CHECK(rel_err(wr, reference) < 1e-10);
    // The generic (two atan2 per pair) path agrees with the fast kernel.
    CHECK(rel_err(abcm::detail::writhe_generic<double>(c.P), wr) < 1e-12);
  }
  // Sign exactly as Eq. (11) prints it: this trefoil is left-handed.
  CHECK(abcm::writhe(sample(trefoil(), 64)) < -3.0);
}

TEST_CASE("planar curves have zero writhe", "[writhe]") {
  // A non-convex star polygon in a tilted plane, and a circle.
  Points3<double> star(3, 40);
  for (int k = 0; k < 40; ++k) {
    const double t = 2 * kPi * k / 40, r = 1.0 + 0.4 * std::cos(5 * t);
    star.col(k) << r * std::cos(t), r * std::sin(t), 0.0;
  }
  CHECK(abcm::writhe(star) == 0.0);
  const Points3<double> tilted = (rotation(7u) * star).colwise() + Eigen::Vector3d(3, -1, 2);
  CHECK(std::abs(abcm::writhe(tilted)) < 1e-13);
  CHECK(std::abs(abcm::writhe_cwf(tilted).writhe) < 1e-12);
  Points3<double> square(3, 4);
  square << 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0;
  CHECK(abcm::writhe(square) == 0.0);
}

TEST_CASE("closed curves on a sphere have zero writhe to discretisation accuracy", "[writhe]") {
  const Smooth c = on_sphere();
  CHECK(std::abs(smooth_gauss_integral(c, 800)) < 1e-6);
  double previous = 1.0;
  for (int n : {64, 128, 256, 512}) {
    const double wr = std::abs(abcm::writhe(sample(c, n)));
    CAPTURE(n, wr);
    CHECK(wr < previous);
    previous = wr;
  }
  CHECK(previous < 2e-5);
  // Not a property of this curve alone: squashed onto an ellipsoid it writhes.
  Points3<double> squashed = sample(c, 256);
  squashed.row(2) *= 1.3;
  CHECK(std::abs(abcm::writhe(squashed)) > 1e-3);
}

TEST_CASE("polygon writhe converges to the smooth Gauss integral (torus knots, trefoil)",
          "[writhe]") {
  const std::vector<Smooth> curves = {torus_knot(2, 3), torus_knot(3, 2), torus_knot(2, 5),
                                      trefoil()};
  for (const auto& c : curves) {
    const double reference = smooth_gauss_integral(c, 2400);
    CHECK(std::abs(reference - smooth_gauss_integral(c, 1200)) < 1e-5);  // quadrature converged
    double previous = 1e9;
    for (int n : {32, 64, 128, 256, 512}) {
      const double err = std::abs(abcm::writhe(sample(c, n)) - reference);
      CAPTURE(reference, n, err);
      CHECK(err < previous);
      previous = err;
    }
    CHECK(previous < 2e-3 * std::abs(reference));
  }
}

TEST_CASE("writhe invariances and mirror symmetry", "[writhe]") {
  const Points3<double> P = perturbed(sample(torus_knot(2, 3), 48), 0.1, 11u);
  const double wr = abcm::writhe(P);
  REQUIRE(std::abs(wr) > 1.0);
  const Points3<double> moved = (rotation(3u) * P).colwise() + Eigen::Vector3d(1e3, -2e3, 5e2);
  CHECK(rel_err(abcm::writhe(moved), wr) < 1e-9);
  CHECK(rel_err(abcm::writhe((1e-3 * P).eval()), wr) < 1e-12);
  CHECK(rel_err(abcm::writhe((1e3 * P).eval()), wr) < 1e-12);
  Points3<double> shifted(3, P.cols());
  for (Index k = 0; k < P.cols(); ++k)
    shifted.col(k) = P.col((k + 17) % P.cols());
  CHECK(rel_err(abcm::writhe(shifted), wr) < 1e-12);
  const Points3<double> reversed = P.rowwise().reverse();
  CHECK(rel_err(abcm::writhe(reversed), wr) < 1e-12);
  Points3<double> mirrored = P;
  mirrored.row(2) *= -1.0;
  CHECK(rel_err(abcm::writhe(mirrored), -wr) < 1e-12);
  // float input is computed in double internally.
  const Points3<float> Pf = P.cast<float>();
  CHECK(std::abs(double(abcm::writhe(Pf)) - wr) < 1e-5);
  // Any 3 x N expression: a block of a larger matrix.
  Points3<double> big(3, P.cols() + 5);
  big.setRandom();
  big.middleCols(2, P.cols()) = P;
  CHECK(abcm::writhe(big.middleCols(2, P.cols())) == wr);
}

TEST_CASE("CWF route Wr = Lk - Tw (Eq. 12) agrees with the solid-angle writhe", "[writhe]") {
  std::vector<Points3<double>> curves = {sample(torus_knot(2, 3), 32),
                                         sample(torus_knot(3, 2), 64),
                                         sample(torus_knot(2, 5), 100),
                                         sample(trefoil(), 48),
                                         sample(on_sphere(), 40),
                                         perturbed(sample(torus_knot(2, 3), 40), 0.15, 2u),
                                         perturbed(sample(trefoil(), 24), 0.2, 9u)};
  for (const auto& P : curves) {
    const auto cwf = abcm::writhe_cwf(P);
    const double wr = abcm::writhe(P);
    CAPTURE(P.cols(), wr, cwf.writhe, cwf.linking_number, cwf.twist);
    CHECK(cwf.status == abcm::WritheStatus::Ok);
    CHECK(std::abs(cwf.writhe - wr) < 1e-9);
    CHECK(cwf.linking_residual < 1e-6);
    CHECK(std::abs(cwf.twist) <= 0.5);
    CHECK(std::abs(cwf.linking_number - cwf.twist - cwf.writhe) < 1e-12);
  }
}

TEST_CASE("Fuller: writhe minus its local part is an even integer", "[writhe]") {
  for (int n : {20, 33, 64}) {
    for (const auto& c : {torus_knot(2, 3), torus_knot(3, 4), trefoil(), on_sphere()}) {
      const Points3<double> P = perturbed(sample(c, n), 0.02, unsigned(n));
      const double k = (abcm::writhe(P) - abcm::writhe_mod2(P)) / 2.0;
      CHECK(std::abs(k - std::round(k)) < 1e-9);
      CHECK(abcm::writhe_mod2(P) > -1.0);
      CHECK(abcm::writhe_mod2(P) <= 1.0);
    }
  }
}

TEST_CASE("writhe gradient matches finite differences", "[writhe][gradient]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Points3<double> P = perturbed(sample(torus_knot(2, 3), 24), 0.1, seed);
    Points3<double> G(3, P.cols());
    const double wr = abcm::writhe_and_gradient(P, G);
    CHECK(wr == abcm::writhe(P));
    Points3<double> fd(3, P.cols());
    const double h = 1e-6;
    for (Index k = 0; k < P.size(); ++k) {
      Points3<double> a = P, b = P;
      a.data()[k] += h;
      b.data()[k] -= h;
      fd.data()[k] = (abcm::writhe(a) - abcm::writhe(b)) / (2 * h);
    }
    CHECK((fd - G).cwiseAbs().maxCoeff() < 1e-7 * std::max(1.0, G.cwiseAbs().maxCoeff()));
    // Translation invariance: the gradient sums to zero.
    CHECK(G.rowwise().sum().norm() < 1e-12);
  }
}

TEST_CASE("writhe gradient matches Eigen::AutoDiffScalar", "[writhe][gradient]") {
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const Points3<double> P = perturbed(sample(trefoil(), 20), 0.15, 4u);
  const Index n = P.cols();
  Points3<AD> Pa(3, n);
  for (Index k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) {
      Pa(d, k) = AD(P(d, k), Eigen::VectorXd::Zero(3 * n));
      Pa(d, k).derivatives()[3 * k + d] = 1.0;
    }
  const AD wr = abcm::writhe(Pa);  // generic path
  Points3<double> G(3, n);
  abcm::writhe_gradient(P, G);
  CHECK(std::abs(wr.value() - abcm::writhe(P)) < 1e-12);
  for (Index k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d)
      CHECK(std::abs(wr.derivatives()[3 * k + d] - G(d, k)) < 1e-10);
  // float gradient agrees with double
  Points3<float> Gf(3, n);
  abcm::writhe_gradient(P.cast<float>().eval(), Gf);
  CHECK((Gf.cast<double>() - G).cwiseAbs().maxCoeff() < 1e-4 * G.cwiseAbs().maxCoeff());
}

TEST_CASE("collinear runs: gradient finite and exact", "[writhe][gradient]") {
  // A bent rectangle, 4 points per side (collinear neighbours), lifted at one corner.
  Points3<double> P(3, 16);
  for (int k = 0; k < 4; ++k) {
    P.col(k) << k / 4.0, 0, 0;
    P.col(4 + k) << 1, k / 4.0, 0;
    P.col(8 + k) << 1 - k / 4.0, 1, 0;
    P.col(12 + k) << 0, 1 - k / 4.0, 0;
  }
  P(2, 8) = 0.3;
  Points3<double> G(3, 16);
  abcm::writhe_gradient(P, G);
  REQUIRE(G.allFinite());
  for (Index k = 0; k < P.size(); ++k) {
    Points3<double> a = P, b = P;
    a.data()[k] += 1e-6;
    b.data()[k] -= 1e-6;
    CHECK(std::abs((abcm::writhe(a) - abcm::writhe(b)) / 2e-6 - G.data()[k]) < 1e-7);
  }
}

TEST_CASE("degenerate input: repeated points, near-coplanar pairs, self-intersection",
          "[writhe][degenerate]") {
  const Points3<double> P = perturbed(sample(torus_knot(2, 3), 30), 0.05, 8u);
  SECTION("repeated points contribute nothing") {
    Points3<double> Q(3, 33);
    Q << P.leftCols(10), P.col(9), P.col(9), P.middleCols(10, 20), P.col(0);
    CHECK(std::abs(abcm::writhe(Q) - abcm::writhe(P)) < 1e-12);
    const auto r = abcm::writhe_with_status(Q);
    CHECK(r.status == abcm::WritheStatus::Ok);
    CHECK(std::abs(abcm::writhe_cwf(Q).writhe - abcm::writhe(P)) < 1e-9);
    Points3<double> G(3, 33);
    abcm::writhe_gradient(Q, G);
    CHECK(G.allFinite());
    Points3<double> all_same = Points3<double>::Ones(3, 8);
    CHECK(abcm::writhe(all_same) == 0.0);
    CHECK(abcm::writhe_with_status(all_same).status == abcm::WritheStatus::TooFewPoints);
  }
  SECTION("nearly coplanar segment pairs are exact") {
    Points3<double> flat(3, 24);
    for (int k = 0; k < 24; ++k) {
      const double t = 2 * kPi * k / 24, r = 1.0 + 0.3 * std::cos(3 * t);
      flat.col(k) << r * std::cos(t), r * std::sin(t), 0.0;
    }
    for (double eps : {1e-4, 1e-7}) {
      Points3<double> Q = flat;
      std::mt19937 rng(1);
      std::uniform_real_distribution<double> u(-eps, eps);
      for (Index k = 0; k < Q.cols(); ++k)
        Q(2, k) = u(rng);
      const double reference = polygon_gauss_integral(Q, 3);
      const double wr = abcm::writhe(Q);
      CAPTURE(eps, wr, reference);
      CHECK(std::abs(wr - reference) < 1e-7 * std::abs(reference) + 1e-16);
      CHECK(std::abs(abcm::writhe_cwf(Q).writhe - wr) < 1e-9);
    }
  }
  SECTION("self-intersecting and nearly self-intersecting chains are reported") {
    // Figure-eight (lemniscate of Gerono), crossing at the origin.
    Points3<double> eight(3, 40);
    for (int k = 0; k < 40; ++k) {
      const double t = 2 * kPi * (k + 0.5) / 40;
      eight.col(k) << std::sin(t), std::sin(t) * std::cos(t), 0.0;
    }
    // Make the two strands cross exactly between vertices at the origin.
    const auto r = abcm::writhe_with_status(eight);
    CHECK(r.status == abcm::WritheStatus::SelfIntersecting);
    CHECK(std::isfinite(r.value));
    CHECK_FALSE(r.defined());
    Points3<double> lifted = eight;
    for (int k = 0; k < 40; ++k)
      lifted(2, k) = 1e-5 * std::cos(2 * kPi * (k + 0.5) / 40);
    const auto near = abcm::writhe_with_status(lifted);
    CHECK(near.status == abcm::WritheStatus::NearlySelfIntersecting);
    CHECK(std::abs(std::abs(near.value) - 1.0) < 0.1);  // the crossing counts fully
    Points3<double> G(3, 40);
    abcm::writhe_gradient(eight, G);
    CHECK(G.allFinite());
    // Fold-back: a chain that retraces itself.
    Points3<double> fold(3, 6);
    fold << 0, 1, 2, 3, 2, 1, 0, 0, 0, 0, 0, 0, 0, 0.1, 0, 0, 0, 0;
    CHECK(std::isfinite(abcm::writhe(fold)));
    abcm::writhe_gradient(fold, G.leftCols(6));
    CHECK(G.leftCols(6).allFinite());
    CHECK(abcm::writhe_with_status(fold).status == abcm::WritheStatus::SelfIntersecting);
  }
  SECTION("non-finite input and too few points never give NaN") {
    Points3<double> bad = P;
    bad(1, 4) = std::numeric_limits<double>::quiet_NaN();
    CHECK(abcm::writhe(bad) == 0.0);
    CHECK(abcm::writhe_with_status(bad).status == abcm::WritheStatus::NonFinite);
    CHECK(abcm::writhe_cwf(bad).writhe == 0.0);
    Points3<double> G(3, P.cols());
    abcm::writhe_gradient(bad, G);
    CHECK(G.isZero());
    bad(1, 4) = std::numeric_limits<double>::infinity();
    CHECK(abcm::writhe(bad) == 0.0);
    CHECK(abcm::writhe(P.leftCols(3)) == 0.0);
    CHECK(abcm::writhe_with_status(P.leftCols(3)).status == abcm::WritheStatus::TooFewPoints);
  }
}

TEST_CASE("WritheTracker: exact O(N) updates between resyncs", "[writhe][tracker]") {
  Points3<double> P = perturbed(sample(torus_knot(2, 3), 40), 0.05, 21u);
  abcm::WritheTracker<double> tracker(25);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  int local_updates = 0;
  for (int step = 0; step < 120; ++step) {
    for (Index k = 0; k < P.size(); ++k)
      P.data()[k] += u(rng);
    const double tracked = tracker.update(P);
    if (!tracker.resynced()) ++local_updates;
    CHECK(std::abs(tracked - abcm::writhe(P)) < 1e-10);
  }
  CHECK(local_updates > 100);
  // A strand passage is invisible locally: after a jump, invalidate() resyncs.
  Points3<double> mirrored = P;
  mirrored.row(2) *= -1.0;
  tracker.invalidate();
  CHECK(std::abs(tracker.update(mirrored) + abcm::writhe(P)) < 1e-10);
  CHECK(tracker.resynced());
}

namespace {

/// A circle of `n` points, radius `r`, centre `c`, in the plane spanned by `u`, `v`.
template <class S>
Points3<S> circle_in_plane(int n, double r, const Eigen::Vector3d& c, const Eigen::Vector3d& u,
                           const Eigen::Vector3d& v) {
  Points3<S> P(3, n);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    P.col(k) = (c + r * (std::cos(t) * u + std::sin(t) * v)).cast<S>();
  }
  return P;
}

}  // namespace

TEMPLATE_TEST_CASE("linking number of two closed polygons: Hopf link, unlinked, signs", "[writhe]",
                   float, double) {
  using S = TestType;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  const auto a = circle_in_plane<S>(24, 1.0, Eigen::Vector3d::Zero(), ex, ey);
  // a circle in the xz plane through the disc of a: a Hopf link
  const auto b = circle_in_plane<S>(17, 1.0, ex, ex, ez);
  const auto lk = abcm::linking_number(a, b);
  CHECK(std::abs(lk.value) == 1);
  CHECK(lk.residual < 1e-3);
  // reversing one curve flips the sign, swapping does not
  const Points3<S> b_rev = b.rowwise().reverse();
  CHECK(abcm::linking_number(a, b_rev).value == -lk.value);
  CHECK(abcm::linking_number(b, a).value == lk.value);
  // right-handed: a counter-clockwise about +z, b passing up (+z) through its disc
  const auto up = circle_in_plane<S>(20, 1.0, ex, -ex, ez);  // at the origin going +z
  CHECK(abcm::gauss_linking_integral(a, up) == Approx(1.0).margin(1e-3));
  // the same circle moved beside a: unlinked
  const auto c = circle_in_plane<S>(17, 1.0, Eigen::Vector3d(3.5, 0, 0), ex, ez);
  CHECK(abcm::linking_number(a, c).value == 0);
  CHECK(std::abs(abcm::gauss_linking_integral(a, c)) < 1e-6);
  // degenerate input: no NaN, 0
  Points3<S> bad = b;
  bad(0, 3) = std::numeric_limits<S>::quiet_NaN();
  CHECK(abcm::gauss_linking_integral(a, bad) == 0.0);
  CHECK(abcm::linking_number(a, Points3<S>(3, 1)).value == 0);
}
