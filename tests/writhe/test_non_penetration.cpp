// SPDX-License-Identifier: BSD-3-Clause
// Continuous non-penetration (models/non_penetration.hpp): no step passes a chain through
// itself, so the writhe never jumps by 2; the way out for an entangled chain; the Garment
// and builder wiring.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "math_constants.hpp"

namespace {

using abcm::Index;
using abcm::Points3;
using abcm::test::kPi;

// A figure-eight (lemniscate of Gerono) whose strands cross at the origin, the strand of
// t = pi/2 at height +h, the one of t = 3 pi/2 at -h; no vertex at the crossing.
template <class S>
Points3<S> figure_eight(int n, double h) {
  Points3<S> P(3, n);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * (k + 0.37) / n;
    P.col(k) << S(0.1 * std::cos(t)), S(0.1 * std::sin(t) * std::cos(t)), S(h * std::sin(t));
  }
  return P;
}

// True when the chain passes through itself on the linear way from `a` to `b`: the writhe,
// continuous otherwise, jumps by about 2 between two of 199 samples of the way.
template <class S>
bool passes(const Points3<S>& a, const Points3<S>& b) {
  double prev = abcm::writhe(a.template cast<double>().eval());
  for (int k = 1; k <= 199; ++k) {  // (no sample at the middle of a symmetric way)
    const Points3<double> y = a.template cast<double>() +
                              (k / 199.0) * (b.template cast<double>() - a.template cast<double>());
    const double wr = abcm::writhe(y);
    if (std::abs(wr - prev) > 1.0) return true;
    prev = wr;
  }
  return false;
}

// A cap whose only opening is `rim` (its skeleton: the centre above it, one branch point).
abcm::GarmentGeometry<double> cap_with_rim(const Points3<double>& rim) {
  abcm::GarmentGeometry<double> g;
  g.category = abcm::GarmentCategory::Cap;
  g.openings.push_back({"rim", rim});
  g.center = Eigen::Vector3d(0, 0, 0.1);
  g.branches.push_back(Points3<double>(Eigen::Vector3d(0, 0, 0.02)));
  return g;
}

// True when some pair of non-adjacent segments crosses on the way from `a` to `b` (brute force).
template <class S>
bool any_crossing(const Points3<S>& a, const Points3<S>& b) {
  const Index n = a.cols();
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      const Index i1 = (i + 1) % n, j1 = (j + 1) % n;
      if (abcm::segments_cross_during_motion<S>(a.col(i), a.col(i1), a.col(j), a.col(j1), b.col(i),
                                                b.col(i1), b.col(j), b.col(j1))
              .crosses)
        return true;
    }
  return false;
}

}  // namespace

TEMPLATE_TEST_CASE("non-penetration stops a strand passage", "[writhe][non_penetration]", float,
                   double) {
  using S = TestType;
  const Points3<S> before = figure_eight<S>(40, 0.01);
  Points3<S> x = figure_eight<S>(40, -0.01);  // every z flipped: the strands pass at the origin
  REQUIRE(any_crossing(before, x));
  REQUIRE(passes(before, x));  // without the guard: a passage
  abcm::NonPenetration<S> guard({abcm::BoundaryComponent{0, 40}});
  const abcm::VecX<S> w = abcm::VecX<S>::Ones(40);
  const abcm::NonPenetrationReport r = guard.resolve(before, x, w);
  CHECK(r.crossings >= 1);
  CHECK(r.limited_points >= 4);
  CHECK(r.limited_points < 40);  // only the points near the crossing are held back
  CHECK(r.unresolved == 0);
  CHECK_FALSE(any_crossing(before, x));
  CHECK_FALSE(passes(before, x));
  CHECK(x.allFinite());
  // far from the crossing the step is kept
  const Points3<S> flipped = figure_eight<S>(40, -0.01);
  CHECK(double((x.col(0) - flipped.col(0)).norm()) < 1e-6);
  // pinned points keep their motion; the others give way
  Points3<S> y = flipped;
  abcm::VecX<S> wp = w;
  for (Index k = 0; k < 40; k += 2)
    wp[k] = S(0);
  guard.resolve(before, y, wp);
  for (Index k = 0; k < 40; k += 2)
    CHECK((y.col(k) - flipped.col(k)).norm() == S(0));
}

TEST_CASE("non-penetration over a random walk with long steps", "[writhe][non_penetration]") {
  // A figure-eight whose points take random steps of up to a segment length for 150 frames.
  const int n = 40;
  Points3<double> guarded = figure_eight<double>(n, 0.01), free = guarded;
  abcm::NonPenetration<double> guard({abcm::BoundaryComponent{0, n}});
  // no way out: near |Wr| = 1 the figure-eight would otherwise be let through toward lower |Wr|
  guard.settings.untangle_writhe = 0;
  const abcm::VecX<double> w = abcm::VecX<double>::Ones(n);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  int crossings = 0, free_passages = 0;
  bool guarded_passage = false;
  const Points3<double> rest = figure_eight<double>(n, 0.01);
  for (int f = 0; f < 150; ++f) {
    Points3<double> step(3, n);
    for (Index k = 0; k < n; ++k)
      step.col(k) << u(rng), u(rng), 0.5 * u(rng);
    for (int half = 0; half < 2; ++half) {
      // a random step, then a pull back toward the figure-eight (keeps both chains together)
      const Points3<double> prev = guarded, prev_free = free;
      if (half == 0) {
        guarded += step;
        free += step;
      } else {
        guarded += 0.2 * (rest - guarded);
        free += 0.2 * (rest - free);
      }
      crossings += guard.resolve(prev, guarded, w).crossings;
      guarded_passage = guarded_passage || passes(prev, guarded);
      free_passages += passes(prev_free, free) ? 1 : 0;
    }
  }
  INFO("crossings stopped " << crossings << ", passages of the unguarded chain " << free_passages);
  CHECK(free_passages > 0);      // the walk does pass strands through each other...
  CHECK(crossings > 0);          // ...and the guard saw such steps...
  CHECK_FALSE(guarded_passage);  // ...and stopped every one
}

TEST_CASE("non-penetration of a vision step and the solver sweeps", "[writhe][non_penetration]") {
  // A vision-like step pushes the figure-eight's upper strand down by 12 mm per frame, through
  // the lower one 20 mm below, then the ABCM constraints are solved (no segment guard, so only
  // the non-penetration can stop the passage). Four frames: the guard stops the step each
  // frame a tenth of the remaining gap short (backoff), so the strands come within a few
  // micrometres, not to exact contact, which rounding could not tell apart (the segment guard
  // that add_abcm_constraints() adds by default keeps them from getting there). Unguarded, the
  // constraints of this model happen to push the strand back, so only the pushes are checked.
  auto run = [](bool guarded) {
    abcm::ParticleStore<double> store;
    const auto bc = abcm::add_boundary_component(store, figure_eight<double>(40, 0.01));
    abcm::AbcmSolver<double> solver;
    abcm::AbcmParameters<double> p;
    p.use_writhe = false;
    p.use_segment_distance = false;
    abcm::add_abcm_constraints(solver, store, bc, p);
    abcm::NonPenetration<double> guard({bc});
    guard.settings.untangle_writhe = 0;
    guard.reset(store.positions());
    bool passage = false;
    for (int f = 0; f < 4; ++f) {
      const Points3<double> before = bc.points(store);
      for (Index k = 0; k < 40; ++k)
        if (before(2, k) > 0.005) store.positions()(2, k) -= 0.012;
      if (guarded)
        guard.solve(solver, store);
      else
        solver.solve(store);
      passage = passage || passes(before, Points3<double>(bc.points(store)));
    }
    return passage;
  };
  // the pushes of two frames alone carry the strand through
  const Points3<double> a = figure_eight<double>(40, 0.01);
  Points3<double> b = a;
  for (Index k = 0; k < 40; ++k)
    if (a(2, k) > 0.005) b(2, k) -= 0.024;
  REQUIRE(passes(a, b));
  CHECK_FALSE(run(true));
}

TEST_CASE("non-penetration: the way out of an entangled chain", "[writhe][non_penetration]") {
  // The figure-eight with its upper strand pushed down through the lower one near the crossing
  // (|Wr| > 1): the step back lowers |Wr| and is allowed (the way out); the step into it is
  // stopped.
  const int n = 40;
  const Points3<double> a = figure_eight<double>(n, 0.01);
  Points3<double> b = a;
  for (Index k = 0; k < n; ++k)
    if (a(2, k) > 0.009) b(2, k) = -0.02;
  const double wa = abcm::writhe(a), wb = abcm::writhe(b);
  INFO("Wr " << wa << " -> " << wb);
  REQUIRE(any_crossing(a, b));
  REQUIRE(std::abs(wb) > 1.0);
  REQUIRE(std::abs(wa) < std::abs(wb));
  abcm::NonPenetration<double> guard({abcm::BoundaryComponent{0, n}});
  const abcm::VecX<double> w = abcm::VecX<double>::Ones(n);
  Points3<double> x = a;
  const auto r = guard.resolve(b, x, w);
  CHECK(r.untangled == 1);
  CHECK((x - a).norm() == 0.0);  // the untangling step is kept whole
  x = b;
  const auto r2 = guard.resolve(a, x, w);
  CHECK(r2.untangled == 0);
  CHECK(r2.crossings >= 1);
  CHECK_FALSE(any_crossing(a, x));
  guard.settings.untangle_writhe = 0;  // never: the way back is stopped too
  x = a;
  CHECK(guard.resolve(b, x, w).untangled == 0);
  CHECK_FALSE(any_crossing(b, x));
}

TEST_CASE("garment: non-penetration on by default, off when unconstrained",
          "[writhe][non_penetration]") {
  const abcm::GarmentGeometry<double> g = cap_with_rim(figure_eight<double>(40, 0.01));
  for (bool constrained : {true, false}) {
    abcm::GarmentParameters<double> p;
    if (!constrained) {
      p.abcm = abcm::AbcmParameters<double>::unconstrained();
      p.attachment.use_connectedness = p.attachment.use_alignment = false;
    }
    abcm::Garment<double> garment(g, p);
    CHECK(garment.solver().constraints<abcm::SegmentDistanceConstraint<double>>().empty() ==
          !constrained);
    auto P = garment.opening_points(0);
    const Points3<double> before = P;
    for (Index k = 0; k < P.cols(); ++k)
      P(2, k) = -P(2, k);  // a vision step through the crossing
    garment.solve();
    INFO("constrained " << constrained);
    CHECK(passes(before, Points3<double>(garment.opening_points(0))) == !constrained);
    CHECK((garment.last_non_penetration().crossings > 0) == constrained);
  }
}

TEST_CASE("garment: writhe recovery solves again while an opening is above its writhe bound",
          "[writhe][uncoiling]") {
  // An opening entangled at initialisation (the figure-eight, |Wr| well above d_Wr = 0.25)
  // and a solve of 2 iterations: one solve leaves it above the bound; with the recovery
  // passes the solve is run again and |Wr| comes lower. An opening under its bound is solved
  // once either way.
  const abcm::GarmentGeometry<double> g = cap_with_rim(figure_eight<double>(40, 0.02));
  abcm::SolverSettings<double> settings;
  settings.iterations = 2;
  auto solved_writhe = [&](int passes, const Points3<double>& rim) {
    abcm::GarmentParameters<double> p;
    p.abcm.writhe_recovery_passes = passes;
    abcm::Garment<double> garment(cap_with_rim(rim), p);
    garment.solve(settings);
    return std::abs(abcm::writhe(Points3<double>(garment.opening_points(0))));
  };
  const Points3<double> rim = figure_eight<double>(40, 0.02);
  const double start = std::abs(abcm::writhe(rim));
  const double once = solved_writhe(0, rim), recovered = solved_writhe(3, rim);
  INFO("|Wr| at the start " << start << ", one solve " << once << ", with recovery " << recovered);
  REQUIRE(start > 0.5);
  CHECK(once > 0.3);
  CHECK(recovered < once - 0.05);
  // under the bound: no pass, the same result as without recovery
  Points3<double> ring(3, 40);
  for (int k = 0; k < 40; ++k)
    ring.col(k) << 0.1 * std::cos(2 * kPi * k / 40), 0.1 * std::sin(2 * kPi * k / 40),
        0.01 * std::sin(6 * kPi * k / 40);
  REQUIRE(std::abs(abcm::writhe(ring)) < 0.25);
  CHECK(solved_writhe(0, ring) == solved_writhe(3, ring));
  // bad settings are refused
  abcm::GarmentParameters<double> bad;
  bad.abcm.writhe_recovery_passes = -1;
  CHECK_THROWS_AS(abcm::Garment<double>(g, bad), std::invalid_argument);
}
