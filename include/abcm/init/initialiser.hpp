// SPDX-License-Identifier: BSD-3-Clause
/// @file initialiser.hpp
/// @brief Polygon-based model initialisation (Sec. VI): classification by turning-function
/// matching against garment priors, opening search, skeleton deformation and back-projection
/// to a 3D Garment model on the table.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../core/models/garment.hpp"
#include "opening_search.hpp"

namespace abcm::init {

/// @brief Prior knowledge of one garment category (Sec. VI): its flat 2D outline
/// (counter-clockwise, any unit), which outline segments are openings, b_0 and the template
/// skeleton. Fill it from a template file (e.g. abcm::sim::load_shipped_template) or by hand.
struct GarmentPrior {
  std::string category;      ///< category name (garment_category_from_name() spelling)
  Eigen::Matrix2Xd outline;  ///< 2 x n counter-clockwise outline
  /// One opening: a segment of the outline from t_a to t_b.
  struct Opening {
    std::string name;  ///< opening name
    Index from = 0;    ///< outline index of t_a
    Index to = 0;      ///< outline index of t_b
  };
  std::vector<Opening> openings;                     ///< the opening segments
  Index entry = 0;                                   ///< index of b_0 in `openings`
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< skeleton central point
  std::vector<Eigen::Matrix2Xd> branches;  ///< per opening, 2 x K path ending at its end point
};

/// @brief A GarmentPrior from any garment template type with the members of
/// abcm::sim::GarmentTemplate (`category`, `outline`, `openings` with `name`, `from`,
/// `to`, `entry_index()`, `skeleton_center`, `branches` with `opening` and `points`), e.g. a
/// template file read by abcm::sim::load_template().
template <class Template>
GarmentPrior prior_from_template(const Template& t) {
  GarmentPrior p;
  p.category = t.category;
  p.outline = t.outline.template cast<double>();
  for (const auto& o : t.openings)
    p.openings.push_back({o.name, o.from, o.to});
  p.entry = t.entry_index();
  p.center = t.skeleton_center.template cast<double>();
  for (const auto& o : t.openings)
    for (const auto& b : t.branches)
      if (b.opening == o.name) p.branches.push_back(b.points.template cast<double>());
  return p;
}

/// @brief Classification and openings of one extracted polygon.
struct InitialisationResult {
  std::string category;  ///< best-matching prior
  /// per prior (same order): turning-function distance, plus the size term when
  /// OpeningSearchSettings::size_weight > 0; the smallest wins
  std::vector<double> scores;
  Index prior = -1;                                  ///< index of the best prior
  TurningFunctionMatch<double> match;                ///< its alignment
  Overlay overlay;                                   ///< template-to-polygon similarity
  std::vector<FoundOpening> openings;                ///< per opening of the prior
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< deformed skeleton's central point
  std::vector<Eigen::Matrix2Xd> branches;            ///< deformed branches (polygon frame)
};

/// @brief Classifies `polygon` (2 x m, in the table plane after perspective correction, or in
/// image coordinates for colour-only input) against `priors`, then finds its openings and
/// deforms the winning prior's skeleton (Sec. VI, steps 2-4).
/// @throws std::invalid_argument if there is no prior or the polygon is degenerate.
inline InitialisationResult initialise_polygon(const Eigen::Matrix2Xd& polygon,
                                               const std::vector<GarmentPrior>& priors,
                                               const OpeningSearchSettings& settings = {}) {
  if (priors.empty()) throw std::invalid_argument("abcm::init::initialise_polygon: no priors");
  Eigen::Matrix2Xd P = polygon;
  if (abcm::detail::signed_area_2d(P) < 0) P = P.rowwise().reverse().eval();
  InitialisationResult r;
  double best = std::numeric_limits<double>::infinity();
  const double area = abcm::detail::signed_area_2d(P);
  for (std::size_t k = 0; k < priors.size(); ++k) {
    const auto m = turning_function_distance(priors[k].outline, P);
    double score = m.distance;
    if (settings.size_weight > 0) {
      const double prior_area = std::abs(abcm::detail::signed_area_2d(priors[k].outline));
      if (!(prior_area > 0) || !(area > 0))
        throw std::invalid_argument("abcm::init::initialise_polygon: an outline has no area");
      const double l = std::log(area / prior_area);
      score += settings.size_weight * l * l;
    }
    r.scores.push_back(score);
    if (score < best) {
      best = score;
      r.prior = Index(k);
      r.match = m;
    }
  }
  r.overlay = overlay_template(priors[std::size_t(r.prior)].outline, P, r.match);
  if (settings.refine) {
    // the close candidates by turning distance are told apart by how well each outline fits
    // after the overlay refinement (mean closest-point distance)
    double best_fit = std::numeric_limits<double>::infinity();
    const Index first = r.prior;
    const TurningFunctionMatch<double> first_match = r.match;
    for (std::size_t k = 0; k < priors.size(); ++k) {
      if (!(r.scores[k] <= settings.candidate_ratio * r.scores[std::size_t(first)])) continue;
      const auto m =
          Index(k) == first ? first_match : turning_function_distance(priors[k].outline, P);
      double fit = 0;
      const Overlay o =
          refine_overlay(priors[k].outline, P, overlay_template(priors[k].outline, P, m),
                         settings.refinement, &fit);
      if (fit < best_fit) {
        best_fit = fit;
        r.prior = Index(k);
        r.match = m;
        r.overlay = o;
      }
    }
  }
  const GarmentPrior& g = priors[std::size_t(r.prior)];
  r.category = g.category;
  const Index ref_a = r.match.reference_a;
  Index ref_b = r.match.reference_b;
  if (settings.refine) ref_b = detail::nearest_column(P, r.overlay.apply(g.outline.col(ref_a)));
  r.center = r.overlay.apply(g.center);
  for (std::size_t k = 0; k < g.openings.size(); ++k) {
    const auto& o = g.openings[k];
    r.openings.push_back(
        find_opening(g.outline, o.from, o.to, P, r.overlay, ref_a, ref_b, settings));
    const Eigen::Vector2d mid = 0.5 * (r.openings.back().a + r.openings.back().b);
    r.branches.push_back(k < g.branches.size()
                             ? deform_branch(g.branches[k], g.center, r.overlay, mid)
                             : Eigen::Matrix2Xd(mid));
  }
  return r;
}

/// @brief Back-projection (Sec. VI, step 5) of an initialisation in the table plane z = 0
/// (polygon coordinates in metres): openings become rectangular boundary components 1 cm
/// high with `points` points, the skeleton lies `skeleton_height` above the table.
inline GarmentGeometry<double> garment_geometry_on_table(const InitialisationResult& r,
                                                         const GarmentPrior& prior, Index points,
                                                         double skeleton_height = 0.01) {
  GarmentGeometry<double> g;
  const auto cat = garment_category_from_name(prior.category);
  if (!cat) throw std::invalid_argument("abcm::init: unknown category '" + prior.category + "'");
  g.category = *cat;
  g.entry = prior.entry;
  g.center = Eigen::Vector3d(r.center.x(), r.center.y(), skeleton_height);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (std::size_t k = 0; k < r.openings.size(); ++k) {
    const auto& o = r.openings[k];
    g.openings.push_back({prior.openings[k].name,
                          rectangular_opening(Eigen::Vector3d(o.a.x(), o.a.y(), 0),
                                              Eigen::Vector3d(o.b.x(), o.b.y(), 0), up, points)});
    const auto& b2 = r.branches[k];
    Eigen::Matrix3Xd b3(3, b2.cols());
    b3.topRows<2>() = b2;
    b3.row(2).setConstant(skeleton_height);
    b3.col(b2.cols() - 1) = mean_point(g.openings.back().loop);
    g.branches.push_back(b3);
  }
  return g;
}

}  // namespace abcm::init
