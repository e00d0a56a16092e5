// SPDX-License-Identifier: BSD-3-Clause
/// @file garment_factories.hpp
/// @brief Default garment models (child sizes, metres) for every GarmentCategory.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "garment.hpp"

namespace abcm {

/// @brief A closed elliptic chain of `count` points, evenly spaced by arc length, with its mean
/// point at `center`, in the plane perpendicular to `normal` and oriented along it (right-hand
/// rule, Eq. 14).
/// @param center mean point of the chain.
/// @param normal direction of the opening (need not be unit, must be non-zero).
/// @param major_hint direction of the first semi-axis (projected onto the plane; a hint
///        parallel to `normal` falls back to a fixed perpendicular).
/// @param a semi-axis along `major_hint` (> 0).
/// @param b the other semi-axis (> 0).
/// @param count number of points (>= 3).
/// @throws std::invalid_argument for a zero normal, non-positive semi-axes or count < 3.
template <class Scalar>
Points3<Scalar> elliptic_opening(const Vec3<Scalar>& center, const Vec3<Scalar>& normal,
                                 const Vec3<Scalar>& major_hint, Scalar a, Scalar b, Index count) {
  if (!(normal.squaredNorm() > detail::tiny_squared_norm<Scalar>()) || !(a > Scalar(0)) ||
      !(b > Scalar(0)) || count < 3 || !center.allFinite() || !major_hint.allFinite())
    throw std::invalid_argument(
        "abcm::elliptic_opening: need a non-zero normal, semi-axes > 0 and >= 3 points");
  const Vec3<Scalar> n = normal.normalized();
  Vec3<Scalar> e1 = major_hint - n * n.dot(major_hint);
  if (!(e1.squaredNorm() > Scalar(1e-6) * major_hint.squaredNorm()) ||
      !(e1.squaredNorm() > detail::tiny_squared_norm<Scalar>()))
    e1 = detail::alignment_perpendicular(n);
  e1.normalize();
  const Vec3<Scalar> e2 = n.cross(e1);
  const Index dense = 16 * count;
  Points3<Scalar> fine(3, dense);
  for (Index i = 0; i < dense; ++i) {
    using std::cos;
    using std::sin;
    const Scalar t = Scalar(2) * Scalar(EIGEN_PI) * Scalar(i) / Scalar(dense);
    fine.col(i) = a * cos(t) * e1 + b * sin(t) * e2;
  }
  Points3<Scalar> loop = resample_closed(fine, count);
  const Vec3<Scalar> shift = center - mean_point(loop);
  loop.colwise() += shift;
  return loop;
}

/// @brief Options of default_garment_geometry().
template <class Scalar>
struct DefaultGarmentOptions {
  Index points_per_opening = 32;  ///< N of every boundary component (>= 3)
  Scalar scale = Scalar(1);       ///< uniform scale of the child-size defaults (> 0)
  Scalar flatness = Scalar(0.5);  ///< height / width of the opening ellipses, (0, 1]
};

namespace detail {
/// One opening of a default layout: name, centre (x, y), semi-axis across, path points.
template <class Scalar>
struct OpeningLayout {
  const char* name;
  Scalar x, y;   // centre in the table plane (m)
  Scalar width;  // semi-axis in the table plane (m)
  Index points;  // branch points, end point included
};

/// Straight branch from `c` to `end` with `points` points, the last one `end`.
template <class Scalar>
Points3<Scalar> straight_branch(const Vec3<Scalar>& c, const Vec3<Scalar>& end, Index points) {
  Points3<Scalar> P(3, points);
  for (Index k = 1; k <= points; ++k)
    P.col(k - 1) = c + (end - c) * (Scalar(k) / Scalar(points));
  return P;
}
}  // namespace detail

/// @brief Default geometry of a category: a child-size garment spread on a table.
///
/// Frame: metres, the table is the plane z = 0 with z up; the garment lies front side up
/// with its entry opening b_0 towards +y for pants, shorts, skirts and leg warmers and
/// towards -y for tops; "left" is the wearer's left (+x). Every opening is an ellipse
/// standing on the table (semi-axis `width` across, `flatness * width` high), perpendicular
/// to its straight skeleton branch, whose end point is the opening's centre. Openings (and
/// the number of branch points, end point included):
/// - leg_warmer: upper (b_0, width 0.05, 2), lower (0.04, 2); 0.30 long.
/// - pants: waist (b_0, 0.11, 2), left_leg, right_leg (0.06, 4); waist 0.20 and legs
///   0.43 from the crotch.
/// - shorts: waist (b_0, 0.11, 2), left_leg, right_leg (0.075, 2).
/// - skirt: waist (b_0, 0.10, 2), hem (0.17, 2).
/// - t_shirt: waist (b_0, 0.16, 2), neck (0.07, 2), left_sleeve, right_sleeve (0.065, 2).
/// - sweater: waist (b_0, 0.15, 2), neck (0.07, 2), left_cuff, right_cuff (0.045, 4);
///   long sleeves reaching 0.45 sideways.
/// - cap: rim (b_0, 0.10); the central point is the crown, 0.18 from the rim, and the only
///   branch is the rim's end point (no path points).
/// @throws std::invalid_argument for options out of range.
template <class Scalar>
GarmentGeometry<Scalar> default_garment_geometry(
    GarmentCategory category, const DefaultGarmentOptions<Scalar>& options = {}) {
  if (options.points_per_opening < 3 || !(options.scale > Scalar(0)) ||
      !(options.flatness > Scalar(0) && options.flatness <= Scalar(1)))
    throw std::invalid_argument(
        "abcm::default_garment_geometry: need >= 3 points, scale > 0, flatness in (0, 1]");
  using L = detail::OpeningLayout<Scalar>;
  std::vector<L> layout;
  Vec3<Scalar> c2(0, 0, 0);  // central point in the table plane; z is set below
  switch (category) {
    case GarmentCategory::LegWarmer:
      layout = {{"upper", 0, Scalar(0.15), Scalar(0.05), 2},
                {"lower", 0, Scalar(-0.15), Scalar(0.04), 2}};
      break;
    case GarmentCategory::Pants:
      layout = {{"waist", 0, Scalar(0.20), Scalar(0.11), 2},
                {"left_leg", Scalar(0.09), Scalar(-0.42), Scalar(0.06), 4},
                {"right_leg", Scalar(-0.09), Scalar(-0.42), Scalar(0.06), 4}};
      break;
    case GarmentCategory::Shorts:
      layout = {{"waist", 0, Scalar(0.18), Scalar(0.11), 2},
                {"left_leg", Scalar(0.11), Scalar(-0.14), Scalar(0.075), 2},
                {"right_leg", Scalar(-0.11), Scalar(-0.14), Scalar(0.075), 2}};
      break;
    case GarmentCategory::Skirt:
      layout = {{"waist", 0, Scalar(0.15), Scalar(0.10), 2},
                {"hem", 0, Scalar(-0.18), Scalar(0.17), 2}};
      break;
    case GarmentCategory::TShirt:
      layout = {{"waist", 0, Scalar(-0.20), Scalar(0.16), 2},
                {"neck", 0, Scalar(0.16), Scalar(0.07), 2},
                {"left_sleeve", Scalar(0.25), Scalar(0.08), Scalar(0.065), 2},
                {"right_sleeve", Scalar(-0.25), Scalar(0.08), Scalar(0.065), 2}};
      break;
    case GarmentCategory::Sweater:
      layout = {{"waist", 0, Scalar(-0.20), Scalar(0.15), 2},
                {"neck", 0, Scalar(0.16), Scalar(0.07), 2},
                {"left_cuff", Scalar(0.45), Scalar(-0.05), Scalar(0.045), 4},
                {"right_cuff", Scalar(-0.45), Scalar(-0.05), Scalar(0.045), 4}};
      break;
    case GarmentCategory::Cap:
      layout = {{"rim", 0, Scalar(-0.09), Scalar(0.10), 1}};
      c2 = Vec3<Scalar>(0, Scalar(0.09), 0);
      break;
    default:
      throw std::invalid_argument("abcm::default_garment_geometry: unknown category");
  }
  const Scalar s = options.scale;
  GarmentGeometry<Scalar> g;
  g.category = category;
  g.entry = 0;
  Scalar mean_height(0);
  for (const auto& o : layout)
    mean_height += options.flatness * o.width;
  mean_height /= Scalar(layout.size());
  g.center = s * Vec3<Scalar>(c2.x(), c2.y(), mean_height);
  for (const auto& o : layout) {
    const Vec3<Scalar> end = s * Vec3<Scalar>(o.x, o.y, options.flatness * o.width);
    Points3<Scalar> branch = detail::straight_branch(g.center, end, o.points);
    const Vec3<Scalar> inner = o.points >= 2 ? Vec3<Scalar>(branch.col(o.points - 2)) : g.center;
    const Vec3<Scalar> normal = inner - end;  // into the garment (Eq. 24)
    const Vec3<Scalar> across = normal.cross(Vec3<Scalar>::UnitZ());
    g.openings.push_back(
        {o.name, elliptic_opening(end, normal, across, s * o.width, s * options.flatness * o.width,
                                  options.points_per_opening)});
    g.branches.push_back(std::move(branch));
  }
  return g;
}

/// @brief A Garment of `category` with its default geometry (default_garment_geometry()).
/// @throws std::invalid_argument for options or parameters out of range.
template <class Scalar>
Garment<Scalar> make_garment(GarmentCategory category, const GarmentParameters<Scalar>& params = {},
                             const DefaultGarmentOptions<Scalar>& options = {}) {
  return Garment<Scalar>(default_garment_geometry(category, options), params);
}

}  // namespace abcm
