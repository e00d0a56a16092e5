// SPDX-License-Identifier: BSD-3-Clause
/// @file garment_template.hpp
/// @brief Flat 2D garment templates (Sec. VI): outline polygon, opening segments, template
/// skeleton; validation, random size/shape variation and the template directory lookup.
///
/// The file format that stores a template is described in docs/simulation.md and read by
/// template_io.hpp; this header holds only the in-memory model.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../core/config.hpp"
#if __has_include(<abcm/sim/data_directory.hpp>)
#include <abcm/sim/data_directory.hpp>
#endif

namespace abcm::sim {

/// Version of the template file format this library writes and reads (docs/simulation.md).
inline constexpr int kTemplateFormatVersion = 1;

/// Most outline vertices (and points per skeleton branch) of a valid template: the outline's
/// self-intersection test is quadratic in its vertices, so this bounds its time.
inline constexpr Index kMaxTemplateVertices = 4096;

/// Largest absolute template coordinate in metres: every coordinate and its products stay
/// finite in float.
inline constexpr double kMaxTemplateCoordinate = 1000.0;

/// The garment category names used on the command line and in template files.
inline const std::vector<std::string>& garment_categories() {
  static const std::vector<std::string> names{"leg_warmer", "pants",   "shorts", "skirt",
                                              "t_shirt",    "sweater", "cap"};
  return names;
}

/// 2 x N matrix of 2D points, one point per column.
template <class Scalar>
using Points2 = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

/// 2D vector.
template <class Scalar>
using Vec2 = Eigen::Matrix<Scalar, 2, 1>;

/// @brief One opening of a template: the outline path from vertex `from` to vertex `to`,
/// counter-clockwise (usually a single edge, `to = from + 1`), i.e. the segment
/// \f$ \overline{t_a t_b} \f$ of Sec. VI.
struct TemplateOpening {
  std::string name;  ///< e.g. "waist", "left_leg"
  Index from = 0;    ///< outline index of t_a
  Index to = 0;      ///< outline index of t_b (reached from `from` going counter-clockwise)
};

/// @brief One branch of a star-shaped template skeleton (Sec. V): path points from the
/// central point (exclusive) to the end point at the opening (inclusive, the last column).
template <class Scalar>
struct TemplateBranch {
  std::string opening;     ///< name of the opening the branch ends at
  Points2<Scalar> points;  ///< 2 x K, K >= 1; the last column is the end point
};

/// @brief A garment template: a category's flat 2D outline in metres, its openings and its
/// template skeleton (Sec. VI, "prior knowledge").
template <class Scalar>
struct GarmentTemplate {
  int format_version = kTemplateFormatVersion;  ///< file format version it was read from
  std::string category;                         ///< one of garment_categories() (or a user's)
  std::string size;                             ///< e.g. "child", "adult"
  Points2<Scalar> outline;                      ///< 2 x n counter-clockwise polygon, metres
  std::vector<TemplateOpening> openings;        ///< the opening segments
  std::string entry_opening;                    ///< name of b_0
  Vec2<Scalar> skeleton_center = Vec2<Scalar>::Zero();  ///< central point of the skeleton
  std::vector<TemplateBranch<Scalar>> branches;         ///< one branch per opening

  /// Index in `openings` of the opening called `name`, or -1.
  Index opening_index(const std::string& name) const {
    for (std::size_t i = 0; i < openings.size(); ++i)
      if (openings[i].name == name) return Index(i);
    return -1;
  }
  /// Index in `openings` of b_0.
  Index entry_index() const { return opening_index(entry_opening); }
  /// Outline indices of the path of opening `k`, from `from` to `to` counter-clockwise.
  std::vector<Index> opening_path(std::size_t k) const {
    std::vector<Index> path;
    const Index n = outline.cols();
    for (Index i = openings[k].from;; i = (i + 1) % n) {
      path.push_back(i);
      if (i == openings[k].to) break;
    }
    return path;
  }
  /// The same template in another scalar type.
  template <class T>
  GarmentTemplate<T> cast() const {
    GarmentTemplate<T> t;
    t.format_version = format_version;
    t.category = category;
    t.size = size;
    t.outline = outline.template cast<T>();
    t.openings = openings;
    t.entry_opening = entry_opening;
    t.skeleton_center = skeleton_center.template cast<T>();
    for (const auto& b : branches)
      t.branches.push_back({b.opening, b.points.template cast<T>()});
    return t;
  }
};

namespace detail {

/// Twice the signed area of a 2D polygon (> 0 for counter-clockwise).
template <class Scalar>
Scalar signed_area2(const Points2<Scalar>& p) {
  Scalar a(0);
  const Index n = p.cols();
  for (Index i = 0; i < n; ++i) {
    const Index j = (i + 1) % n;
    a += p(0, i) * p(1, j) - p(0, j) * p(1, i);
  }
  return a;
}

/// True when segments [a,b] and [c,d] properly intersect or touch.
template <class Scalar>
bool segments_intersect(const Vec2<Scalar>& a, const Vec2<Scalar>& b, const Vec2<Scalar>& c,
                        const Vec2<Scalar>& d) {
  auto orient = [](const Vec2<Scalar>& p, const Vec2<Scalar>& q, const Vec2<Scalar>& r) {
    return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
  };
  const Scalar d1 = orient(c, d, a), d2 = orient(c, d, b);
  const Scalar d3 = orient(a, b, c), d4 = orient(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

/// True when a closed 2D polygon has no two crossing non-adjacent edges.
template <class Scalar>
bool is_simple_polygon(const Points2<Scalar>& p) {
  const Index n = p.cols();
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (segments_intersect<Scalar>(p.col(i), p.col((i + 1) % n), p.col(j), p.col((j + 1) % n)))
        return false;
    }
  return true;
}

}  // namespace detail

namespace detail {

/// Whether every coordinate is finite with magnitude at most kMaxTemplateCoordinate.
template <class Derived>
bool within_template_range(const Eigen::MatrixBase<Derived>& m) {
  for (Index c = 0; c < m.cols(); ++c)
    for (Index r = 0; r < m.rows(); ++r)
      if (!(std::abs(double(m(r, c))) <= kMaxTemplateCoordinate)) return false;
  return true;
}

/// @brief The problem of opening `k` alone (name, end vertices, overlap with the openings
/// already marked in `used`, which it then marks), or an empty string.
template <class Scalar>
std::string opening_problem(const GarmentTemplate<Scalar>& t, std::size_t k,
                            std::vector<int>& used) {
  const Index n = t.outline.cols();
  const auto& o = t.openings[k];
  if (o.name.empty()) return "opening " + std::to_string(k) + " has no name";
  if (o.from < 0 || o.from >= n || o.to < 0 || o.to >= n)
    return "opening '" + o.name + "' refers to an outline vertex out of range [0, " +
           std::to_string(n - 1) + "]";
  if (o.from == o.to) return "opening '" + o.name + "' has identical end vertices";
  for (Index i = o.from; i != o.to; i = (i + 1) % n)
    if (used[static_cast<std::size_t>(i)]++)
      return "opening '" + o.name + "' overlaps another opening";
  return {};
}

}  // namespace detail

/// @brief Checks a template's consistency.
/// @return an empty string when valid, else a description of the first problem found.
template <class Scalar>
std::string template_problem(const GarmentTemplate<Scalar>& t) {
  const Index n = t.outline.cols();
  if (t.category.empty()) return "empty category";
  if (n < 3) return "the outline needs at least 3 vertices";
  if (n > kMaxTemplateVertices)
    return "the outline has " + std::to_string(n) + " vertices, at most " +
           std::to_string(kMaxTemplateVertices) + " are supported";
  if (!t.outline.allFinite()) return "non-finite outline coordinate";
  if (!detail::within_template_range(t.outline))
    return "outline coordinate beyond " + std::to_string(int(kMaxTemplateCoordinate)) + " m";
  for (Index i = 0; i < n; ++i)
    if ((t.outline.col(i) - t.outline.col((i + 1) % n)).norm() < Scalar(1e-4))
      return "outline vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
             " coincide";
  if (!(detail::signed_area2(t.outline) > Scalar(0)))
    return "the outline is not counter-clockwise (its signed area is not positive)";
  if (!detail::is_simple_polygon(t.outline)) return "the outline intersects itself";
  if (t.openings.empty()) return "no openings";
  std::vector<int> used(static_cast<std::size_t>(n), 0);
  for (std::size_t k = 0; k < t.openings.size(); ++k) {
    const std::string p = detail::opening_problem(t, k, used);
    if (!p.empty()) return p;
  }
  // Names sorted once: duplicate and lookup checks in O(k log k), not O(k^2).
  std::vector<std::string> names;
  for (const auto& o : t.openings)
    names.push_back(o.name);
  std::sort(names.begin(), names.end());
  for (std::size_t k = 1; k < names.size(); ++k)
    if (names[k] == names[k - 1]) return "duplicate opening name '" + names[k] + "'";
  const auto known = [&](const std::string& name) {
    return std::binary_search(names.begin(), names.end(), name);
  };
  if (!known(t.entry_opening))
    return "entry opening (b_0) '" + t.entry_opening + "' is not one of the openings";
  if (!detail::within_template_range(t.skeleton_center))
    return "non-finite skeleton centre, or beyond " + std::to_string(int(kMaxTemplateCoordinate)) +
           " m";
  for (const auto& b : t.branches) {
    if (!known(b.opening)) return "skeleton branch refers to unknown opening '" + b.opening + "'";
    if (b.points.cols() < 1 || b.points.cols() > kMaxTemplateVertices ||
        !detail::within_template_range(b.points))
      return "skeleton branch '" + b.opening + "' needs 1 to " +
             std::to_string(kMaxTemplateVertices) + " points with coordinates within " +
             std::to_string(int(kMaxTemplateCoordinate)) + " m";
  }
  return {};
}

/// @brief Throws std::invalid_argument naming `where` and the problem when `t` is invalid.
template <class Scalar>
void validate_template(const GarmentTemplate<Scalar>& t, const std::string& where = "template") {
  const std::string p = template_problem(t);
  if (!p.empty()) throw std::invalid_argument(where + ": " + p);
}

/// @brief Random size and shape variation of a template.
template <class Scalar>
struct TemplateVariation {
  Scalar scale = Scalar(0.06);   ///< uniform scale factor in [1 - scale, 1 + scale]
  Scalar aspect = Scalar(0.04);  ///< extra x and y scale factors in [1 - aspect, 1 + aspect]
  Scalar vertex_jitter = Scalar(0.004);  ///< std deviation of per-vertex jitter, metres
};

/// @brief A randomly varied copy of `t` (deterministic from `seed`): a random uniform and
/// anisotropic scale about the skeleton centre plus a small per-vertex jitter of the outline
/// (retried smaller if it would make the outline self-intersecting).
template <class Scalar>
GarmentTemplate<Scalar> vary_template(const GarmentTemplate<Scalar>& t, std::uint64_t seed,
                                      const TemplateVariation<Scalar>& v = {}) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const Scalar s = Scalar(1) + v.scale * Scalar(u(rng));
  const Scalar sx = s * (Scalar(1) + v.aspect * Scalar(u(rng)));
  const Scalar sy = s * (Scalar(1) + v.aspect * Scalar(u(rng)));
  GarmentTemplate<Scalar> out = t;
  const Vec2<Scalar> c = t.skeleton_center;
  auto map = [&](const Vec2<Scalar>& p) {
    return Vec2<Scalar>(c.x() + sx * (p.x() - c.x()), c.y() + sy * (p.y() - c.y()));
  };
  for (Index i = 0; i < t.outline.cols(); ++i)
    out.outline.col(i) = map(t.outline.col(i));
  out.skeleton_center = map(t.skeleton_center);
  for (auto& b : out.branches)
    for (Index i = 0; i < b.points.cols(); ++i)
      b.points.col(i) = map(b.points.col(i));
  Points2<Scalar> jitter(2, t.outline.cols());
  for (Index i = 0; i < jitter.cols(); ++i)
    jitter.col(i) << Scalar(g(rng)), Scalar(g(rng));
  for (Scalar amount = v.vertex_jitter; amount > Scalar(1e-5); amount *= Scalar(0.5)) {
    GarmentTemplate<Scalar> trial = out;
    trial.outline += amount * jitter;
    if (template_problem(trial).empty()) return trial;
  }
  return out;
}

/// @brief The directory holding the shipped templates.
///
/// Looks, in order, at the environment variable `ABCM_TEMPLATE_DIR`, the generated header
/// <abcm/sim/data_directory.hpp> (reached through the abcm::sim CMake target or the abcm-sim
/// pkg-config module: the source tree's share/abcm/templates in a build tree,
/// `<prefix>/share/abcm/templates` once installed), and finally the relative path
/// "share/abcm/templates" (headers used without abcm's build files).
inline std::string template_directory() {
  if (const char* env = std::getenv("ABCM_TEMPLATE_DIR"); env && *env) return env;
#if __has_include(<abcm/sim/data_directory.hpp>)
  return detail::kInstalledTemplateDirectory;
#else
  return "share/abcm/templates";
#endif
}

/// File name of the shipped template of `category` in `size`: `<category>_<size>.json`.
inline std::string template_file_name(const std::string& category, const std::string& size) {
  return category + "_" + size + ".json";
}

}  // namespace abcm::sim
