// SPDX-License-Identifier: BSD-3-Clause
/// @file opening_search.hpp
/// @brief Template overlay, the heuristic search for opening segments (Eq. 25) and the
/// skeleton deformation of Sec. VI (steps 3-4).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

#include "../core/geometry/polygon.hpp"
#include "turning_function.hpp"

namespace abcm::init {

/// @brief A similarity transform x -> scale R(rotation) x + translation in the plane: how
/// the template is laid on top of the extracted polygon.
struct Overlay {
  double scale = 1;                                       ///< extracted / template perimeter
  double rotation = 0;                                    ///< radians, counter-clockwise
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  ///< after scaling and rotating
  /// Applies the transform to one point.
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const {
    const double c = std::cos(rotation), s = std::sin(rotation);
    return scale * Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y()) + translation;
  }
};

/// Perimeter of a closed 2 x N polygon.
inline double perimeter_2d(const Eigen::Matrix2Xd& P) {
  double l = 0;
  for (Index i = 0; i < P.cols(); ++i)
    l += (P.col((i + 1) % P.cols()) - P.col(i)).norm();
  return l;
}

/// Area centroid of a closed 2 x N polygon (the vertex mean for a zero-area one).
inline Eigen::Vector2d centroid_2d(const Eigen::Matrix2Xd& P) {
  double a = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (Index i = 0; i < P.cols(); ++i) {
    const Eigen::Vector2d p = P.col(i), q = P.col((i + 1) % P.cols());
    const double w = p.x() * q.y() - q.x() * p.y();
    a += w;
    c += w * (p + q);
  }
  if (std::abs(a) < 1e-300) return P.rowwise().mean();
  return c / (3 * a);
}

/// @brief The overlay of Sec. VI: the template scaled to the extracted polygon's perimeter,
/// rotated by the turning-function match's rotation, centroids on top of each other.
inline Overlay overlay_template(const Eigen::Matrix2Xd& template_outline,
                                const Eigen::Matrix2Xd& polygon,
                                const TurningFunctionMatch<double>& match) {
  Overlay o;
  o.scale = perimeter_2d(polygon) / perimeter_2d(template_outline);
  o.rotation = match.rotation;
  o.translation = Eigen::Vector2d::Zero();
  o.translation = centroid_2d(polygon) - o.apply(centroid_2d(template_outline));
  return o;
}

namespace detail {
/// `count` points evenly spaced by arc length along the closed polygon P.
inline Eigen::Matrix2Xd sample_closed_2d(const Eigen::Matrix2Xd& P, Index count) {
  const double L = perimeter_2d(P);
  Eigen::Matrix2Xd out(2, count);
  Index e = 0;
  double start = 0;  // arc position of vertex e
  for (Index k = 0; k < count; ++k) {
    const double s = L * double(k) / double(count);
    double len = (P.col((e + 1) % P.cols()) - P.col(e)).norm();
    while (start + len < s && e + 1 < P.cols()) {
      start += len;
      ++e;
      len = (P.col((e + 1) % P.cols()) - P.col(e)).norm();
    }
    const double f = len > 0 ? std::min(1.0, (s - start) / len) : 0.0;
    out.col(k) = P.col(e) + f * (P.col((e + 1) % P.cols()) - P.col(e));
  }
  return out;
}
/// Index of the column of Q nearest to p.
inline Index nearest_column(const Eigen::Matrix2Xd& Q, const Eigen::Vector2d& p) {
  Index best = 0;
  (Q.colwise() - p).colwise().squaredNorm().minCoeff(&best);
  return best;
}
}  // namespace detail

/// @brief Settings of refine_overlay().
struct OverlayRefinement {
  int iterations = 25;      ///< similarity-ICP iterations per start
  Index samples = 160;      ///< outline samples of template and polygon
  int start_rotations = 4;  ///< starts: the match's rotation plus k 2 pi / this (k = 0..)
};

/// @brief Refines the overlay of Sec. VI by a symmetric closest-point fit (similarity ICP,
/// closed-form 2D Umeyama) of the template outline to the extracted polygon, started from `initial`
/// and from its rotations by multiples of 2 pi / `start_rotations` (the turning function can
/// confuse nearly symmetric outlines, e.g. the two ends of a leg warmer). Returns the start with
/// the smallest mean closest-point distance; `residual` (if given) receives it, relative to the
/// polygon's perimeter.
inline Overlay refine_overlay(const Eigen::Matrix2Xd& template_outline,
                              const Eigen::Matrix2Xd& polygon, const Overlay& initial,
                              const OverlayRefinement& s = {}, double* residual = nullptr) {
  const Index N = std::max<Index>(8, s.samples);
  const Eigen::Matrix2Xd T = detail::sample_closed_2d(template_outline, N);
  const Eigen::Matrix2Xd V = detail::sample_closed_2d(polygon, N);
  const Eigen::Vector2d ct = centroid_2d(template_outline), cv = centroid_2d(polygon);
  Overlay best = initial;
  double best_res = std::numeric_limits<double>::infinity();
  Eigen::Matrix2Xd src(2, 2 * N), dst(2, 2 * N);
  for (int k = 0; k < std::max(1, s.start_rotations); ++k) {
    Overlay o = initial;
    o.rotation += 2 * EIGEN_PI * double(k) / double(std::max(1, s.start_rotations));
    o.translation = Eigen::Vector2d::Zero();
    o.translation = cv - o.apply(ct);
    double res = 0;
    for (int it = 0; it <= s.iterations; ++it) {
      Eigen::Matrix2Xd X(2, N);
      for (Index i = 0; i < N; ++i)
        X.col(i) = o.apply(T.col(i));
      res = 0;
      for (Index i = 0; i < N; ++i) {  // template -> polygon
        const Index j = detail::nearest_column(V, X.col(i));
        src.col(i) = T.col(i);
        dst.col(i) = V.col(j);
        res += (X.col(i) - V.col(j)).norm();
      }
      for (Index j = 0; j < N; ++j) {  // polygon -> template
        const Index i = detail::nearest_column(X, V.col(j));
        src.col(N + j) = T.col(i);
        dst.col(N + j) = V.col(j);
        res += (X.col(i) - V.col(j)).norm();
      }
      res /= double(2 * N);
      if (it == s.iterations) break;
      // least-squares similarity src -> dst in closed form (2D Umeyama)
      const Eigen::Vector2d ms = src.rowwise().mean(), md = dst.rowwise().mean();
      double dot = 0, cross = 0, norm = 0;
      for (Index i = 0; i < 2 * N; ++i) {
        const Eigen::Vector2d x = src.col(i) - ms, y = dst.col(i) - md;
        dot += x.dot(y);
        cross += x.x() * y.y() - x.y() * y.x();
        norm += x.squaredNorm();
      }
      if (!(norm > 0)) break;
      o.rotation = std::atan2(cross, dot);
      o.scale = std::hypot(dot, cross) / norm;
      o.translation = Eigen::Vector2d::Zero();
      o.translation = md - o.apply(ms);
    }
    if (res < best_res) {
      best_res = res;
      best = o;
    }
  }
  if (residual) *residual = best_res / perimeter_2d(polygon);
  return best;
}

/// @brief Weights and thresholds of the opening search (Eq. 25). Lengths are relative
/// to the extracted polygon's perimeter, angles in radians.
struct OpeningSearchSettings {
  double alpha_arc = 1.0;     ///< \f$ \alpha_1 \f$: arc-length mismatch of the end points
  double alpha_dist = 1.0;    ///< \f$ \alpha_2 \f$: distance between segment centres
  double alpha_orient = 0.1;  ///< \f$ \alpha_3 \f$: angle between the segments
  double alpha_length = 1.0;  ///< \f$ \alpha_4 \f$: length difference
  /// A candidate \f$ \overline{v_i v_j} \f$ is "approximately linear" when no intermediate
  /// vertex is farther than this fraction of the perimeter from the chord.
  double linearity = 0.01;
  /// Refine the turning-function overlay by refine_overlay() before the search (the
  /// reference v_r is then the polygon vertex nearest to the overlaid t_r).
  bool refine = false;
  OverlayRefinement refinement;  ///< its settings
  /// With `refine`: priors whose turning distance is within this factor of the best one are
  /// candidates, and the one whose refined overlay fits the polygon best wins.
  double candidate_ratio = 1.3;
  /// Weight of the size term of the classification score, (log(polygon area / prior
  /// area))^2, added to the turning distance. Only meaningful when polygon and priors share
  /// a unit (perspective-corrected polygon in metres): a cap and a child's skirt have
  /// similar outlines but areas 3 times apart. 0 (the default, the paper's scale-invariant
  /// matching) for image coordinates.
  double size_weight = 0.0;
};

/// @brief The opening segment found on the extracted polygon.
struct FoundOpening {
  Index from = 0;     ///< polygon index of \f$ v_a \f$
  Index to = 0;       ///< polygon index of \f$ v_b \f$ (reached from `from` counter-clockwise)
  Eigen::Vector2d a;  ///< the end point at `from` (\f$ v_a \f$)
  Eigen::Vector2d b;  ///< the end point at `to` (\f$ v_b \f$)
  double cost = 0;    ///< F of Eq. (25)
};

namespace detail {
/// Arc positions (unit perimeter) of the vertices of a closed polygon.
inline std::vector<double> arc_positions(const Eigen::Matrix2Xd& P) {
  const double L = perimeter_2d(P);
  std::vector<double> s(std::size_t(P.cols()), 0.0);
  double acc = 0;
  for (Index i = 0; i < P.cols(); ++i) {
    s[std::size_t(i)] = L > 0 ? acc / L : 0;
    acc += (P.col((i + 1) % P.cols()) - P.col(i)).norm();
  }
  return s;
}
inline double wrap_half(double x) {
  x -= std::floor(x + 0.5);
  return x;  // in [-0.5, 0.5)
}
}  // namespace detail

/// @brief Finds the segment \f$ \overline{v_a v_b} \f$ of the counter-clockwise `polygon` that
/// corresponds to the template opening \f$ \overline{t_a t_b} \f$ (`from`, `to` in the
/// counter-clockwise `template_outline`) by minimising Eq. (25),
/// \f$ F = \alpha_1 F_{arc} + \alpha_2 F_{dist} + \alpha_3 F_{orient} + \alpha_4 F_{length} \f$,
/// over all approximately linear segments. `ov` lays the template on the polygon; template vertex
/// `reference_a` corresponds to polygon vertex `reference_b` (t_r, v_r of Sec. VI).
/// @throws std::invalid_argument for bad indices or polygons with fewer than 3 vertices.
inline FoundOpening find_opening(const Eigen::Matrix2Xd& template_outline, Index from, Index to,
                                 const Eigen::Matrix2Xd& polygon, const Overlay& ov,
                                 Index reference_a, Index reference_b,
                                 const OpeningSearchSettings& settings = {}) {
  const Index n = template_outline.cols(), m = polygon.cols();
  if (n < 3 || m < 3 || from < 0 || to < 0 || from >= n || to >= n || from == to ||
      reference_a < 0 || reference_a >= n || reference_b < 0 || reference_b >= m)
    throw std::invalid_argument("abcm::init::find_opening: bad polygons or opening indices");
  const double L = perimeter_2d(polygon);
  const auto st = detail::arc_positions(template_outline);
  const auto sv = detail::arc_positions(polygon);
  const double sr_t = st[std::size_t(reference_a)], sr_v = sv[std::size_t(reference_b)];
  const Eigen::Vector2d ta = ov.apply(template_outline.col(from)),
                        tb = ov.apply(template_outline.col(to));
  const Eigen::Vector2d tc = 0.5 * (ta + tb), tdir = tb - ta;
  const double tlen = tdir.norm();
  // L(t_i v_j): |signed arc t_r -> t_i minus signed arc v_r -> v_j|, minor arc, unit perimeter
  auto arc = [&](Index ti, Index vj) {
    return std::abs(detail::wrap_half((st[std::size_t(ti)] - sr_t) - (sv[std::size_t(vj)] - sr_v)));
  };
  FoundOpening best;
  best.cost = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < m; ++i)
    for (Index k = 1; k < m; ++k) {
      const Index j = (i + k) % m;
      const Eigen::Vector2d a = polygon.col(i), b = polygon.col(j), ab = b - a;
      const double len = ab.norm();
      if (!(len > 0)) continue;
      double dev = 0;
      for (Index q = 1; q < k && dev <= settings.linearity * L; ++q) {
        const Eigen::Vector2d ap = polygon.col((i + q) % m) - a;
        dev = std::max(dev, std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / len);
      }
      if (dev > settings.linearity * L) break;  // longer candidates from i are not linear either
      const double f_arc = arc(from, i) + arc(to, j);
      const double f_dist = (0.5 * (a + b) - tc).norm() / L;
      const double cosang =
          tlen > 0 ? std::max(-1.0, std::min(1.0, ab.dot(tdir) / (len * tlen))) : 1.0;
      const double f_orient = std::acos(cosang);
      const double f_length = std::abs(len - tlen) / L;
      const double F = settings.alpha_arc * f_arc + settings.alpha_dist * f_dist +
                       settings.alpha_orient * f_orient + settings.alpha_length * f_length;
      if (F < best.cost) {
        best = {i, j, a, b, F};
      }
    }
  return best;
}

/// @brief find_opening() with the overlay and reference points of the turning-function match
/// (`match` = turning_function_distance(template, polygon)), as Sec. VI describes.
inline FoundOpening find_opening(const Eigen::Matrix2Xd& template_outline, Index from, Index to,
                                 const Eigen::Matrix2Xd& polygon,
                                 const TurningFunctionMatch<double>& match,
                                 const OpeningSearchSettings& settings = {}) {
  if (template_outline.cols() < 3 || polygon.cols() < 3)
    throw std::invalid_argument("abcm::init::find_opening: bad polygons or opening indices");
  return find_opening(template_outline, from, to, polygon,
                      overlay_template(template_outline, polygon, match), match.reference_a,
                      match.reference_b, settings);
}

/// @brief Skeleton deformation (Sec. VI, step 4): the central point stays where the overlay
/// puts it; each branch (2 x K, last column its end point, in template coordinates) is rotated
/// and stretched about the central point so that its end point lands on `new_end`.
inline Eigen::Matrix2Xd deform_branch(const Eigen::Matrix2Xd& branch, const Eigen::Vector2d& center,
                                      const Overlay& overlay, const Eigen::Vector2d& new_end) {
  const Eigen::Vector2d c = overlay.apply(center);
  const Eigen::Vector2d e = overlay.apply(branch.col(branch.cols() - 1));
  const std::complex<double> from(e.x() - c.x(), e.y() - c.y()),
      to(new_end.x() - c.x(), new_end.y() - c.y());
  const std::complex<double> k = std::abs(from) > 0 ? to / from : std::complex<double>(1, 0);
  Eigen::Matrix2Xd out(2, branch.cols());
  for (Index i = 0; i < branch.cols(); ++i) {
    const Eigen::Vector2d p = overlay.apply(branch.col(i));
    const std::complex<double> z = k * std::complex<double>(p.x() - c.x(), p.y() - c.y());
    out.col(i) << c.x() + z.real(), c.y() + z.imag();
  }
  out.col(branch.cols() - 1) = new_end;
  return out;
}

/// @brief Back-projection of an opening segment (Sec. VI, step 5): the rectangular boundary
/// component of height `height` standing on the table above the segment from `a` to `b`
/// (3D points on the table, `up` the table's unit normal), resampled to `points` points.
inline Eigen::Matrix3Xd rectangular_opening(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            const Eigen::Vector3d& up, Index points,
                                            double height = 0.01) {
  if (points < 4 || !(height > 0) || !(a - b).allFinite() || !((a - b).norm() > 0))
    throw std::invalid_argument(
        "abcm::init::rectangular_opening: need a segment, height > 0, >= 4 points");
  Eigen::Matrix3Xd corners(3, 4);
  corners << a, b, b + height * up, a + height * up;
  return resample_closed(corners, points);
}

}  // namespace abcm::init
