// SPDX-License-Identifier: BSD-3-Clause
// Garment models: factories, the whole-model solve (ABCMs + skeleton + attachments),
// dressing paths, and the behaviour of Sec. V under rigid motion, dragging and misalignment.
#include <abcm/abcm.hpp>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "constraint_checks.hpp"

namespace {

using abcm::GarmentCategory;
using abcm::Index;
using abcm::Points3;
using abcm::Vec3;

struct Expected {
  GarmentCategory category;
  const char* name;
  std::vector<std::string> openings;
};

const std::vector<Expected>& expected_categories() {
  static const std::vector<Expected> e = {
      {GarmentCategory::LegWarmer, "leg_warmer", {"upper", "lower"}},
      {GarmentCategory::Pants, "pants", {"waist", "left_leg", "right_leg"}},
      {GarmentCategory::Shorts, "shorts", {"waist", "left_leg", "right_leg"}},
      {GarmentCategory::Skirt, "skirt", {"waist", "hem"}},
      {GarmentCategory::TShirt, "t_shirt", {"waist", "neck", "left_sleeve", "right_sleeve"}},
      {GarmentCategory::Sweater, "sweater", {"waist", "neck", "left_cuff", "right_cuff"}},
      {GarmentCategory::Cap, "cap", {"rim"}}};
  return e;
}

/// Pins every boundary point of `g` (the tracker moves them; the skeleton follows).
template <class S>
void pin_openings(abcm::Garment<S>& g) {
  for (const auto& o : g.openings())
    for (Index k = 0; k < o.component.count; ++k)
      g.store().pin(o.component.particle(k));
}

/// Angle between the last skeleton segment of branch `b` and the normal of opening `b`.
template <class S>
double alignment_angle(const abcm::Garment<S>& g, Index b) {
  const auto& x = g.store().positions();
  const Vec3<S> u =
      (x.col(g.skeleton().inner_point(b)) - x.col(g.skeleton().end_point(b))).normalized();
  return std::acos(std::max(-1.0, std::min(1.0, double(u.dot(g.opening_normal(b))))));
}

/// Smallest internal angle along branch `b` (pi = straight).
template <class S>
double min_branch_angle(const abcm::Garment<S>& g, Index b) {
  const auto P = g.skeleton().path(g.store(), b);
  double m = EIGEN_PI;
  for (Index k = 1; k + 1 < P.cols(); ++k) {
    const Vec3<S> a = P.col(k - 1) - P.col(k), c = P.col(k + 1) - P.col(k);
    m = std::min(m, double(std::atan2(a.cross(c).norm(), a.dot(c))));
  }
  return m;
}

abcm::SolverSettings<double> many_iterations() {
  abcm::SolverSettings<double> s;
  s.iterations = 400;
  s.tolerance = 1e-7;
  return s;
}

}  // namespace

TEST_CASE("category names are stable and round-trip", "[skeleton][garment]") {
  for (const auto& e : expected_categories()) {
    CHECK(std::string(abcm::garment_category_name(e.category)) == e.name);
    REQUIRE(abcm::garment_category_from_name(e.name).has_value());
    CHECK(*abcm::garment_category_from_name(e.name) == e.category);
  }
  CHECK_FALSE(abcm::garment_category_from_name("trousers").has_value());
  CHECK(abcm::all_garment_categories().size() == expected_categories().size());
}

TEMPLATE_TEST_CASE("every factory builds a model that satisfies its constraints",
                   "[skeleton][garment]", float, double) {
  using S = TestType;
  for (const auto& e : expected_categories()) {
    INFO(e.name);
    const auto g = abcm::make_garment<S>(e.category);
    CHECK(g.category() == e.category);
    REQUIRE(g.opening_count() == Index(e.openings.size()));
    CHECK(g.entry_index() == 0);
    CHECK(g.entry().name == e.openings[0]);
    for (Index k = 0; k < g.opening_count(); ++k) {
      CHECK(g.opening(k).name == e.openings[std::size_t(k)]);
      CHECK(g.find_opening(e.openings[std::size_t(k)]) == k);
      CHECK(g.opening(k).component.count == 32);
      // Openings are child-sized (circumference 0.15 .. 1.0 m) and point into the garment.
      const double L = double(abcm::arc_length(g.opening_points(k)));
      CHECK(L > 0.15);
      CHECK(L < 1.0);
      CHECK(double(g.opening_normal(k).norm()) == Approx(1.0).epsilon(1e-4));
      CHECK(alignment_angle(g, k) < 1e-3);
    }
    REQUIRE(g.skeleton().branch_count() == g.opening_count());
    CHECK(g.attachments().size() == std::size_t(g.opening_count()));
    CHECK(g.store().size() == 32 * g.opening_count() + g.skeleton().size());
    CHECK(g.store().positions().row(2).minCoeff() > S(-1e-3));  // on or above the table
    // Every constraint holds: ABCMs, skeleton, attachments, all in one solver.
    CHECK(double(g.max_violation()) < (sizeof(S) == 4 ? 1e-5 : 1e-9));
    using Solver = typename abcm::Garment<S>::Solver;
    CHECK(g.solver().template constraints<abcm::ConnectednessConstraint<S>>().size() ==
          std::size_t(g.opening_count()));
    CHECK(g.solver().template constraints<abcm::AlignmentConstraint<S>>().size() ==
          std::size_t(g.opening_count()));
    CHECK(g.solver().template constraints<abcm::PlanarityConstraint<S>>().size() ==
          std::size_t(g.opening_count()));
    static_assert(Solver::template holds<abcm::AngleConstraint<S>>, "ABCM kinds");
    // One solve of the untouched model changes nothing noticeable.
    auto h = g;
    const auto stats = h.solve();
    CHECK(double(stats.max_violation_after) < (sizeof(S) == 4 ? 1e-5 : 1e-9));
    CHECK(double((h.store().positions() - g.store().positions()).cwiseAbs().maxCoeff()) < 1e-5);
  }
  const auto cap = abcm::make_garment<S>(GarmentCategory::Cap);
  CHECK(cap.skeleton().branch(0).count == 1);  // only the rim's end point beyond the crown
  CHECK(cap.skeleton().inner_point(0) == cap.skeleton().center);
}

#if __has_include(<abcm/core/constraints/writhe.hpp>)
TEST_CASE("the garment solver holds the writhe constraint", "[skeleton][garment]") {
  static_assert(abcm::GarmentSolver<double>::holds<abcm::WritheConstraint<double>>,
                "GarmentSolver extends AbcmSolver, which holds C3");
  const auto g = abcm::make_garment<double>(GarmentCategory::Pants);
  CHECK(g.solver().constraints<abcm::WritheConstraint<double>>().size() == 3);
}
#endif

TEST_CASE("a garment built from given loops and skeleton points", "[skeleton][garment]") {
  // As a simulation would: its own loops (here: the default pants, re-ordered clockwise,
  // i.e. pointing out of the garment) and its own skeleton points.
  auto geo = abcm::default_garment_geometry<double>(GarmentCategory::Pants);
  for (auto& o : geo.openings)
    o.loop = o.loop.rowwise().reverse().eval();
  const abcm::Garmentd g(geo);
  for (Index k = 0; k < g.opening_count(); ++k)
    CHECK(alignment_angle(g, k) < 1e-3);
  CHECK(g.max_violation() < 1e-9);
  // The state round-trips through geometry().
  const abcm::Garmentd h(g.geometry());
  CHECK((h.store().positions() - g.store().positions()).cwiseAbs().maxCoeff() < 1e-15);

  auto bad = geo;
  bad.branches.pop_back();
  CHECK_THROWS_AS(abcm::Garmentd(bad), std::invalid_argument);
  bad = geo;
  bad.openings[1].name = "waist";
  CHECK_THROWS_AS(abcm::Garmentd(bad), std::invalid_argument);
  bad = geo;
  bad.entry = 3;
  CHECK_THROWS_AS(abcm::Garmentd(bad), std::invalid_argument);
  bad = geo;
  bad.branches[2] = Points3<double>(3, 0);
  CHECK_THROWS_AS(abcm::Garmentd(bad), std::invalid_argument);
  bad = geo;
  bad.openings[0].loop(0, 3) = std::nan("");
  CHECK_THROWS_AS(abcm::Garmentd(bad), std::invalid_argument);
  abcm::GarmentParameters<double> p;
  p.attachment.alignment_tolerance = -0.1;
  CHECK_THROWS_AS(abcm::Garmentd(geo, p), std::invalid_argument);
  auto ok = abcm::Garmentd(geo);
  CHECK_THROWS_AS(ok.set_parameters(p), std::invalid_argument);
  CHECK(ok.parameters().attachment.alignment_tolerance > 0.0);  // unchanged
}

TEST_CASE("a rigid motion of all openings moves the skeleton rigidly", "[skeleton][garment]") {
  struct Case {
    GarmentCategory category;
    bool predict;  // skeleton prediction (default) or constraint projection alone
    double bound;  // largest allowed deviation from the rigidly moved skeleton (m)
  };
  for (const Case& c :
       {Case{GarmentCategory::Pants, true, 1e-9}, Case{GarmentCategory::Sweater, true, 1e-9},
        Case{GarmentCategory::Cap, true, 1e-9}, Case{GarmentCategory::Pants, false, 5e-3},
        Case{GarmentCategory::Sweater, false, 5e-3}}) {
    INFO(abcm::garment_category_name(c.category) << (c.predict ? " predicted" : " projected"));
    abcm::GarmentParameters<double> p;
    p.predict_skeleton = c.predict;
    if (!c.predict) {
      // Projection alone leaves the skeleton anywhere within its tolerances, so make them
      // tight: no stretching, 0.01 rad of bending and misalignment.
      p.skeleton.stretch_tolerance = 0.0;
      p.skeleton.bending_tolerance = 0.01;
      p.attachment.alignment_tolerance = 0.01;
    }
    auto g = abcm::make_garment<double>(c.category, p);
    pin_openings(g);
    const Points3<double> before = g.store().positions();
    const Eigen::Matrix3d R = abcm::test::random_rotation<double>(5);
    const Vec3<double> t(0.25, -0.1, 0.3);
    const Points3<double> moved = (R * before).colwise() + t;
    for (const auto& o : g.openings())
      g.store().positions().middleCols(o.component.first, o.component.count) =
          moved.middleCols(o.component.first, o.component.count);
    const auto stats = g.solve(many_iterations());
    if (!c.predict) CHECK(stats.max_violation_before > 0.05);
    CHECK(stats.max_violation_after < 1e-3);
    const auto& x = g.store().positions();
    double worst = 0.0;
    for (Index i = 0; i < x.cols(); ++i)
      worst = std::max(worst, (x.col(i) - moved.col(i)).norm());
    // Predicted: exact. Projected: 0.01 rad of slack per joint on ~0.45 m leaves a few mm.
    CHECK(worst < c.bound);
    CHECK((before - moved).colwise().norm().minCoeff() > 0.1);  // every point really moved
  }
}

TEST_CASE("moving one opening drags its branch end and bends the branch within tolerance",
          "[skeleton][garment]") {
  // Defaults: 10 % stretch, 30 deg bending, 0.35 rad; with and without skeleton prediction.
  const bool predict = GENERATE(true, false);
  INFO((predict ? "predicted" : "projected"));
  abcm::GarmentParameters<double> p;
  p.predict_skeleton = predict;
  auto g = abcm::make_garment<double>(GarmentCategory::Pants, p);
  pin_openings(g);
  const Index leg = g.find_opening("left_leg");
  const Points3<double> before = g.store().positions();
  const Vec3<double> shift(0.15, 0.12, 0.08);  // sideways, up the body, off the table
  auto P = g.store().positions().middleCols(g.opening(leg).component.first, 32);
  P.colwise() += shift;
  g.solve(many_iterations());
  const auto& sk = g.skeleton();
  const auto& x = g.store().positions();
  // The end point follows to the new centre (C5, d_c = 0).
  CHECK((x.col(sk.end_point(leg)) - g.opening_center(leg)).norm() < 1e-5);
  CHECK((x.col(sk.end_point(leg)) - before.col(sk.end_point(leg)) - shift).norm() < 1e-5);
  // The branch bent: it is no longer straight, but within the bending tolerance ...
  const double tol = double(p.skeleton.bending_tolerance);
  CHECK(min_branch_angle(g, leg) < EIGEN_PI - 0.02);
  CHECK(min_branch_angle(g, leg) >= EIGEN_PI - tol - 1e-4);
  // ... stretched within its tolerance, and still aligned with the opening.
  const auto path = sk.path(g.store(), leg);
  const auto rest = abcm::make_garment<double>(GarmentCategory::Pants)
                        .skeleton()
                        .path(abcm::make_garment<double>(GarmentCategory::Pants).store(), leg);
  for (Index k = 0; k + 1 < path.cols(); ++k) {
    const double d = (path.col(k + 1) - path.col(k)).norm();
    const double d0 = (rest.col(k + 1) - rest.col(k)).norm();
    CHECK(d <= d0 * (1.0 + double(p.skeleton.stretch_tolerance)) + 1e-6);
    CHECK(d >= d0 * (1.0 - double(p.skeleton.stretch_tolerance)) - 1e-6);
  }
  CHECK(alignment_angle(g, leg) <= double(p.attachment.alignment_tolerance) + 1e-4);
  // The other leg's end point stays at its opening.
  const Index other = g.find_opening("right_leg");
  CHECK((x.col(sk.end_point(other)) - g.opening_center(other)).norm() < 1e-5);
  CHECK(g.max_violation() < 1e-5);
}

TEST_CASE("alignment pulls a misaligned end segment to within phi_Al", "[skeleton][garment]") {
  abcm::GarmentParameters<double> p;
  p.attachment.alignment_tolerance = 0.2;
  for (GarmentCategory c : {GarmentCategory::Pants, GarmentCategory::Cap}) {
    INFO(abcm::garment_category_name(c));
    auto g = abcm::make_garment<double>(c, p);
    pin_openings(g);
    const Index k = c == GarmentCategory::Cap ? 0 : g.find_opening("right_leg");
    // Turn the opening by 0.7 rad about a horizontal axis through its centre.
    const Vec3<double> m = g.opening_center(k);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3<double>::UnitX()).toRotationMatrix();
    auto P = g.store().positions().middleCols(g.opening(k).component.first, 32);
    P = (R * (P.colwise() - m)).colwise() + m;
    REQUIRE(alignment_angle(g, k) > 0.6);
    g.solve(many_iterations());
    CHECK(alignment_angle(g, k) <= 0.2 + 1e-4);
    CHECK(g.max_violation() < 1e-5);
  }
}

TEMPLATE_TEST_CASE("the garment solve never produces NaN on degenerate openings",
                   "[skeleton][garment]", float, double) {
  using S = TestType;
  auto g = abcm::make_garment<S>(GarmentCategory::TShirt);
  auto& x = g.store().positions();
  // Neck collapsed onto a line (zero normal), left sleeve onto a single point.
  const auto neck = g.opening(g.find_opening("neck")).component;
  for (Index k = 0; k < neck.count; ++k)
    x.col(neck.particle(k)) = Vec3<S>(S(0.005) * S(k), S(0.16), S(0.03));
  const auto sleeve = g.opening(g.find_opening("left_sleeve")).component;
  for (Index k = 0; k < sleeve.count; ++k)
    x.col(sleeve.particle(k)) = Vec3<S>(S(0.25), S(0.08), S(0.03));
  CHECK(g.opening_normal(g.find_opening("neck")).isZero());
  abcm::SolverSettings<S> s;
  s.iterations = 50;
  const auto stats = g.solve(s);
  CHECK(g.store().positions().allFinite());
  CHECK(std::isfinite(double(stats.max_violation_after)));
  for (const auto& path : abcm::dressing_paths(g)) {
    CHECK(path.points.allFinite());
    CHECK(path.start_tangent.allFinite());
    CHECK(path.end_tangent.allFinite());
  }
}

TEST_CASE("dressing paths run from b_0 through the central point to each target",
          "[skeleton][garment]") {
  auto g = abcm::make_garment<double>(GarmentCategory::Pants);
  const auto paths = abcm::dressing_paths(g);
  REQUIRE(paths.size() == 2);
  for (const auto& path : paths) {
    CHECK(path.entry == 0);
    REQUIRE(path.target >= 1);
    const auto& P = path.points;
    CHECK((P.col(0) - g.opening_center(0)).norm() < 1e-12);
    CHECK((P.col(P.cols() - 1) - g.opening_center(path.target)).norm() < 1e-12);
    bool through_center = false;
    for (Index i = 0; i < P.cols(); ++i)
      through_center |= (P.col(i) - g.center()).norm() < 1e-12;
    CHECK(through_center);
    // Enters along the entry opening's normal, leaves against the target's normal.
    CHECK(path.start_tangent.dot(g.opening_normal(0)) > 0.999);
    CHECK(path.end_tangent.dot(-g.opening_normal(path.target)) > 0.999);
    CHECK(path.length() == Approx((g.center() - g.opening_center(0)).norm() +
                                  (g.center() - g.opening_center(path.target)).norm()));
  }
  CHECK(paths[0].target == g.find_opening("left_leg"));
  // Recomputed from the current state: move the left leg and the path follows.
  const Index leg = g.find_opening("left_leg");
  auto P = g.store().positions().middleCols(g.opening(leg).component.first, 32);
  P.colwise() += Vec3<double>(0.1, 0.0, 0.0);
  g.solve(many_iterations());
  const auto moved = abcm::dressing_path(g, leg);
  CHECK((moved.points.rightCols<1>() - g.opening_center(leg)).norm() < 1e-12);
  CHECK((moved.points.rightCols<1>() - paths[0].points.rightCols<1>()).norm() > 0.09);
  CHECK_THROWS_AS(abcm::dressing_path(g, 0), std::invalid_argument);
  // A cap's single path ends at the crown.
  const auto cap = abcm::make_garment<double>(GarmentCategory::Cap);
  const auto cp = abcm::dressing_paths(cap);
  REQUIRE(cp.size() == 1);
  CHECK(cp[0].target == -1);
  CHECK((cp[0].points.rightCols<1>() - cap.center()).norm() < 1e-12);
  CHECK(cp[0].start_tangent.dot(cap.opening_normal(0)) > 0.999);
}

TEST_CASE("skeleton prediction: Kabsch fit, pinned points, idempotence", "[skeleton][garment]") {
  const Points3<double> A = abcm::test::perturbed<double>(abcm::test::circle<double>(12), 0.03, 3);
  const Eigen::Matrix3d R = abcm::test::random_rotation<double>(9);
  const Vec3<double> t(0.1, 0.2, -0.3);
  const auto m = abcm::best_rigid_motion(A, Points3<double>((R * A).colwise() + t));
  CHECK((m.rotation - R).norm() < 1e-12);
  CHECK((m.translation - t).norm() < 1e-12);
  CHECK(m.rotation.determinant() == Approx(1.0));
  // Coincident points: a finite proper rotation.
  const auto d = abcm::best_rigid_motion(Points3<double>::Zero(3, 4), Points3<double>::Ones(3, 4));
  CHECK(d.rotation.allFinite());
  CHECK((d.translation - Vec3<double>::Ones()).norm() < 1e-12);

  auto g = abcm::make_garment<double>(GarmentCategory::Pants);
  const Index pinned = g.skeleton().center;
  g.store().pin(pinned);
  const Points3<double> before = g.store().positions();
  for (const auto& o : g.openings())
    for (Index k = 0; k < o.component.count; ++k) {
      auto p = g.store().positions().col(o.component.particle(k));
      p = R * p + t;
    }
  g.follow_openings();
  const Points3<double> once = g.store().positions();
  const Index end = g.skeleton().end_point(1);
  CHECK((once.col(end) - (R * before.col(end) + t)).norm() < 1e-12);
  CHECK((once.col(pinned) - before.col(pinned)).norm() == 0.0);  // pinned: not moved
  g.follow_openings();
  CHECK((g.store().positions() - once).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("the examples of docs/garments.md work as written", "[skeleton][garment][docs]") {
  abcm::Garmentd pants = abcm::make_garment<double>(abcm::GarmentCategory::Pants);
  const abcm::Index leg = pants.find_opening("left_leg");

  abcm::GarmentGeometry<double> geo;
  geo.category = abcm::GarmentCategory::LegWarmer;
  geo.entry = 0;
  geo.center = abcm::Vec3<double>(0, 0, 0.05);
  const abcm::Vec3<double> up(0, 0.15, 0.05), down(0, -0.15, 0.05);
  geo.openings.push_back(
      {"upper", abcm::elliptic_opening<double>(up, {0, -1, 0}, {1, 0, 0}, 0.05, 0.03, 32)});
  geo.openings.push_back(
      {"lower", abcm::elliptic_opening<double>(down, {0, 1, 0}, {1, 0, 0}, 0.04, 0.025, 32)});
  abcm::Points3<double> upper_branch(3, 2), lower_branch(3, 2);
  upper_branch << 0, 0, 0.075, 0.15, 0.05, 0.05;
  lower_branch << 0, 0, -0.075, -0.15, 0.05, 0.05;
  geo.branches = {upper_branch, lower_branch};
  abcm::GarmentParameters<double> params;
  params.attachment.alignment_tolerance = 0.25;
  abcm::Garmentd warmer(geo, params);
  CHECK(warmer.max_violation() < 1e-9);
  CHECK(warmer.skeleton().end_point(1) == warmer.store().size() - 1);

  auto P = pants.opening_points(leg);
  P.colwise() += abcm::Vec3<double>(0.05, 0.0, 0.02);
  abcm::SolverSettings<double> settings;
  settings.iterations = 10;
  const auto stats = pants.solve(settings);
  CHECK(stats.max_violation_after < stats.max_violation_before);
  const abcm::Vec3<double> centre = pants.opening_center(leg);
  const abcm::Vec3<double> normal = pants.opening_normal(leg);
  const double S = abcm::relative_opening_size(pants.opening_points(pants.entry_index()));
  CHECK(centre.allFinite());
  CHECK(normal.norm() == Approx(1.0));
  CHECK(S > 0.5);
  const auto paths = abcm::dressing_paths(pants);
  CHECK(paths.size() == 2);
  const abcm::DressingPath<double> to_leg = abcm::dressing_path(pants, leg);
  CHECK(to_leg.length() > 0.5);
}

TEST_CASE("garment solves stay finite and bounded under large random perturbations",
          "[skeleton][garment]") {
  for (GarmentCategory c : abcm::all_garment_categories())
    for (double amplitude : {0.01, 0.05, 0.2})
      for (bool predict : {true, false}) {
        INFO(abcm::garment_category_name(c) << " +-" << amplitude << " m, predict " << predict);
        abcm::GarmentParameters<double> p;
        p.predict_skeleton = predict;
        auto g = abcm::make_garment<double>(c, p);
        const double before = g.store().positions().colwise().norm().maxCoeff();
        g.store().positions() = abcm::test::perturbed<double>(g.store().positions(), amplitude, 3u);
        abcm::SolverSettings<double> s;
        s.iterations = 100;
        const auto stats = g.solve(s);
        CHECK(g.store().positions().allFinite());
        CHECK(std::isfinite(stats.max_violation_after));
        CHECK(g.store().positions().colwise().norm().maxCoeff() < before + 2.0 * amplitude + 0.1);
        if (amplitude <= 0.01) CHECK(stats.max_violation_after < stats.max_violation_before);
      }
}

TEST_CASE("a dressing path can start where b_0 is widest", "[skeleton][garment]") {
  auto g = abcm::make_garment<double>(GarmentCategory::Pants);
  const Index leg = g.find_opening("left_leg");
  // the default pants' waist is a circle: its widest point is its centre
  auto path = abcm::dressing_path(g, leg);
  abcm::start_at_widest_point(path, g);
  CHECK((path.points.col(0) - g.opening_center(0)).norm() < 1e-3);
  // squash the waist's lower half onto one line (a rim lifted from a layer on the table): the
  // mean point sinks, the widest point stays inside, farther from the rim than the mean
  auto W = g.opening_points(0);
  const double low = W.row(2).mean();
  for (Index i = 0; i < W.cols(); ++i)
    W(2, i) = std::max(W(2, i), low);
  const Vec3<double> mean = g.opening_center(0);
  auto widest = abcm::dressing_path(g, leg);
  abcm::start_at_widest_point(widest, g);
  const auto w = abcm::widest_point(g.opening_points(0));
  REQUIRE(w.clearance > 0.0);
  CHECK((widest.points.col(0) - w.point).norm() < 1e-12);
  CHECK(widest.points.col(0).z() > mean.z() + 0.005);
  CHECK(widest.start_tangent.isApprox((widest.points.col(1) - widest.points.col(0)).normalized()));
  CHECK(widest.points.rightCols(widest.points.cols() - 1) ==
        abcm::dressing_path(g, leg).points.rightCols(widest.points.cols() - 1));
  // a flat, closed waist (both layers on one line) has no inside: the path keeps its centre
  const double mid_y = W.row(1).mean();
  for (Index i = 0; i < W.cols(); ++i) {
    W(1, i) = mid_y;
    W(2, i) = low;
  }
  auto flat = abcm::dressing_path(g, leg);
  const auto before = flat.points;
  abcm::start_at_widest_point(flat, g);
  CHECK(flat.points == before);
}
