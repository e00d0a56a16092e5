// SPDX-License-Identifier: BSD-3-Clause
// sim::ClothPrior: the template's fit to a flat model, prediction (pull), correction, the held
// cloth, and bad input; sim::Cloth::move_toward.
#include <abcm/sim/cloth_prior.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "../../examples/cli/track_session.hpp"

namespace {

// A flat pants model from frame 0 of `lift` (a varied template: size, aspect, jitter).
abcm::Garment<double> flat_model(std::uint64_t seed, int points = 32) {
  abcm::cli::TrackOptions opt;
  opt.scenario = "lift";
  opt.seed = seed;
  abcm::sim::Scenario<double> sc(opt.category, opt.scenario, opt.seed,
                                 abcm::cli::scenario_options(opt));
  const auto frame = sc.render();
  return abcm::cli::garment_from_truth(frame.truth, abcm::cli::garment_parameters("constrained"),
                                       points);
}

const abcm::sim::GarmentTemplate<double>& pants() {
  static const auto t = abcm::sim::load_shipped_template<double>("pants", "child");
  return t;
}

// Mean distance of every model point of every opening to the cloth's rim at its fraction.
double prior_gap(const abcm::sim::ClothPrior<double>& prior, const abcm::Garment<double>& g) {
  double sum = 0;
  int n = 0;
  for (abcm::Index k = 0; k < g.opening_count(); ++k) {
    const auto P = g.opening_points(k);
    for (abcm::Index i = 0; i < P.cols(); ++i) {
      double best = 1e9;  // nearest rim point (the fraction's match is checked by pull())
      for (int j = 0; j < 400; ++j)
        best = std::min(best, (prior.rim_at(std::size_t(k), j / 400.0) - P.col(i)).norm());
      sum += best;
      ++n;
    }
  }
  return sum / n;
}

// Holds the cloth of `prior` where the waist's point 8 of `g` is, for one frame, still.
void hold_still(abcm::sim::ClothPrior<double>& prior, const abcm::Garment<double>& g) {
  const abcm::RigidMotion<double> hand{Eigen::Matrix3d::Identity(), g.opening_points(0).col(8)};
  prior.advance(hand, false);
  prior.advance(hand, true);
}

}  // namespace

TEST_CASE("cloth prior: the template fits a varied flat garment, any start and direction",
          "[perception][cloth_prior]") {
  for (std::uint64_t seed : {3u, 8u}) {
    abcm::Garment<double> g = flat_model(seed);
    const abcm::sim::ClothPrior<double> prior(pants(), g);
    INFO("seed " << seed << ": fit " << 1000 * prior.fit_error() << " mm");
    CHECK(prior.fit_error() < 0.006);
    CHECK(prior_gap(prior, g) < 0.006);
    // the cloth lies flat on the table, at rest
    CHECK(prior.cloth().positions().row(2).maxCoeff() < 0.01);
    // pulling the model fully onto the cloth moves no point by more than the fit allows
    abcm::Garment<double> pulled = g;
    abcm::sim::ClothPriorSettings<double> s;
    s.held_pull = s.free_pull = 1.0;
    abcm::sim::ClothPrior<double> full(pants(), g, s);
    full.pull(pulled);  // not held: the model is left alone
    CHECK((pulled.store().positions() - g.store().positions()).cwiseAbs().maxCoeff() == 0.0);
    hold_still(full, g);
    REQUIRE(full.holding());
    full.pull(pulled);
    const double moved =
        (pulled.store().positions() - g.store().positions()).colwise().norm().maxCoeff();
    CHECK(moved < 0.02);
    CHECK(moved > 0.0);
  }
  // the openings' points numbered from another start: the start is searched
  abcm::Garment<double> g = flat_model(3);
  abcm::GarmentGeometry<double> geo = g.geometry();
  for (std::size_t k = 0; k < geo.openings.size(); ++k) {
    const abcm::Points3<double> P = geo.openings[k].loop;
    for (abcm::Index i = 0; i < P.cols(); ++i)
      geo.openings[k].loop.col(i) =
          k == 1 ? P.col((P.cols() + 5 - i) % P.cols())  // the other way round
                 : P.col((i + 7 + 3 * abcm::Index(k)) % P.cols());
  }
  const abcm::Garment<double> shifted(geo, abcm::cli::garment_parameters("constrained"));
  const abcm::sim::ClothPrior<double> prior(pants(), shifted);
  CHECK(prior.fit_error() < 0.006);
  abcm::Garment<double> pulled = shifted;
  abcm::sim::ClothPriorSettings<double> s;
  s.held_pull = s.free_pull = 1.0;
  abcm::sim::ClothPrior<double> full(pants(), shifted, s);
  hold_still(full, shifted);
  full.pull(pulled);
  CHECK((pulled.store().positions() - shifted.store().positions()).colwise().norm().maxCoeff() <
        0.02);
}

TEST_CASE("cloth prior: held at the grasp the cloth rises; pull and correct move what they say",
          "[perception][cloth_prior]") {
  abcm::Garment<double> g = flat_model(5);
  abcm::sim::ClothPrior<double> prior(pants(), g);
  // a hand on the waist's front panel, then 15 cm up over 30 frames
  const abcm::Points3<double> waist = g.opening_points(0);
  const abcm::Vec3<double> start = waist.col(8);
  abcm::RigidMotion<double> hand{Eigen::Matrix3d::Identity(), start};
  prior.advance(hand, false);
  for (int f = 1; f <= 30; ++f) {
    hand.translation = start + abcm::Vec3<double>(0, 0, 0.005 * f);
    prior.advance(hand, true);
  }
  const auto& X = prior.cloth().positions();
  REQUIRE(X.allFinite());
  REQUIRE(!prior.cloth().grasped().empty());
  CHECK(X.row(2).maxCoeff() > 0.13);
  // pull: zero weights leave the model alone; held_pull acts on the held opening only
  abcm::sim::ClothPriorSettings<double> none;
  none.held_pull = none.free_pull = 0.0;
  abcm::Garment<double> same = g;
  abcm::sim::ClothPrior<double> still(pants(), g, none);
  hold_still(still, g);
  still.pull(same);
  CHECK((same.store().positions() - g.store().positions()).cwiseAbs().maxCoeff() == 0.0);
  abcm::Garment<double> pulled = g;
  prior.pull(pulled);  // free_pull 0.2 on every opening (none is held in this model)
  const double rise = pulled.opening_points(0).row(2).maxCoeff();
  CHECK(rise > 0.02);
  // correct: the cloth's rim moves toward the model (here: back down toward the table)
  const double before = prior.rim_at(0, 0.25).z();
  prior.correct(g);
  CHECK(prior.rim_at(0, 0.25).z() <= before + 1e-12);
  // the held vertices are not moved by a correction
  const abcm::Vec3<double> held = X.col(prior.cloth().grasped().front());
  prior.correct(g);
  CHECK((prior.cloth().positions().col(prior.cloth().grasped().front()) - held).norm() == 0.0);
  // release: the cloth falls back toward the table
  prior.advance(hand, false);
  CHECK(prior.cloth().grasped().empty());
}

TEST_CASE("cloth prior: bad input is refused", "[perception][cloth_prior]") {
  abcm::Garment<double> g = flat_model(3);
  abcm::sim::ClothPriorSettings<double> s;
  s.held_pull = 1.5;
  CHECK_THROWS_AS(abcm::sim::ClothPrior<double>(pants(), g, s), std::invalid_argument);
  s = {};
  s.steps_per_frame = 0;
  CHECK_THROWS_AS(abcm::sim::ClothPrior<double>(pants(), g, s), std::invalid_argument);
  // another garment's template (a cap has one opening)
  const auto cap = abcm::sim::load_shipped_template<double>("cap", "child");
  CHECK_THROWS_AS(abcm::sim::ClothPrior<double>(cap, g), std::invalid_argument);
  // a model that is not where the template can lie: one opening moved 20 cm away
  abcm::Garment<double> far = g;
  const auto& bc = far.opening(1).component;
  far.store().positions().middleCols(bc.first, bc.size()).row(0).array() += 0.2;
  CHECK_THROWS_AS(abcm::sim::ClothPrior<double>(pants(), far), std::invalid_argument);
  // non-finite model and hand pose
  abcm::Garment<double> bad = g;
  bad.store().positions()(0, 3) = std::nan("");
  CHECK_THROWS_AS(abcm::sim::ClothPrior<double>(pants(), bad), std::invalid_argument);
  abcm::sim::ClothPrior<double> prior(pants(), g);
  abcm::RigidMotion<double> hand;
  hand.translation.x() = std::nan("");
  CHECK_THROWS_AS(prior.advance(hand, true), std::invalid_argument);
  // Cloth::move_toward
  abcm::sim::Cloth<double> cloth(prior.mesh(), prior.cloth().positions());
  const abcm::Vec3<double> p0 = cloth.positions().col(0);
  cloth.move_toward(0, p0 + abcm::Vec3<double>(0.1, 0, 0), 0.5);
  CHECK((cloth.positions().col(0) - p0).x() == Approx(0.05));
  CHECK_THROWS_AS(cloth.move_toward(0, abcm::Vec3<double>(std::nan(""), 0, 0), 0.5),
                  std::invalid_argument);
  CHECK_THROWS_AS(cloth.move_toward(-1, p0, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(cloth.move_toward(0, p0, 2.0), std::invalid_argument);
}
