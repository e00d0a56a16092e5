// SPDX-License-Identifier: BSD-3-Clause
/// @file garment.hpp
/// @brief A whole-garment model: boundary components (ABCMs, Sec. IV) with the entry opening
/// \f$ b_0 \f$, an Active Skeleton Model (Sec. V), their attachments, and one solver holding
/// every constraint.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "../geometry/rigid_motion.hpp"  // also the Kabsch rotation of perception
#include "../solver/solver.hpp"
#include "abcm_builder.hpp"
#include "boundary_component.hpp"
#include "non_penetration.hpp"
#include "skeleton.hpp"
#include "uncoiling.hpp"

namespace abcm {

/// @brief Garment categories with a built-in default model (garment_factories.hpp).
enum class GarmentCategory {
  LegWarmer,  ///< "leg_warmer": 2 openings (upper end b_0, lower end)
  Pants,      ///< "pants": 3 openings (waist b_0, left leg, right leg)
  Shorts,     ///< "shorts": 3 openings (waist b_0, left leg, right leg)
  Skirt,      ///< "skirt": 2 openings (waist b_0, hem)
  TShirt,     ///< "t_shirt": 4 openings (waist b_0, neck, left sleeve, right sleeve)
  Sweater,    ///< "sweater": 4 openings (waist b_0, neck, left cuff, right cuff), long sleeves
  Cap         ///< "cap": 1 opening (rim b_0); the skeleton is the crown and the rim's end point
};

/// All categories, in enum order.
inline constexpr std::array<GarmentCategory, 7> all_garment_categories() {
  return {GarmentCategory::LegWarmer, GarmentCategory::Pants,  GarmentCategory::Shorts,
          GarmentCategory::Skirt,     GarmentCategory::TShirt, GarmentCategory::Sweater,
          GarmentCategory::Cap};
}

/// @brief Stable name of a category: `leg_warmer`, `pants`, `shorts`, `skirt`, `t_shirt`,
/// `sweater`, `cap` (used in files, JSON and on the command line).
inline const char* garment_category_name(GarmentCategory c) {
  switch (c) {
    case GarmentCategory::LegWarmer:
      return "leg_warmer";
    case GarmentCategory::Pants:
      return "pants";
    case GarmentCategory::Shorts:
      return "shorts";
    case GarmentCategory::Skirt:
      return "skirt";
    case GarmentCategory::TShirt:
      return "t_shirt";
    case GarmentCategory::Sweater:
      return "sweater";
    case GarmentCategory::Cap:
      return "cap";
  }
  return "unknown";
}

/// The category called `name` (see garment_category_name()), or nothing.
inline std::optional<GarmentCategory> garment_category_from_name(std::string_view name) {
  for (GarmentCategory c : all_garment_categories())
    if (name == garment_category_name(c)) return c;
  return std::nullopt;
}

namespace detail {
/// `Solver<Cs..., Extra...>` for `Solver<Cs...>`: a solver type extended by more constraint kinds.
template <class SolverT, class... Extra>
struct ExtendSolver;
/// Specialisation that does the work.
template <class... Cs, class... Extra>
struct ExtendSolver<Solver<Cs...>, Extra...> {
  using type = Solver<Cs..., Extra...>;  ///< the extended solver type
};
}  // namespace detail

/// @brief The solver type of a Garment: every ABCM constraint kind of AbcmSolver (distance,
/// angle, minimum distance, planarity, writhe when AbcmSolver holds it), which also serve
/// the skeleton's stretching and bending, then C5 and C6.
template <class Scalar>
using GarmentSolver =
    typename detail::ExtendSolver<AbcmSolver<Scalar>, ConnectednessConstraint<Scalar>,
                                  AlignmentConstraint<Scalar>>::type;

/// @brief One opening of a garment given by its points (input of the Garment constructor).
template <class Scalar>
struct OpeningGeometry {
  std::string name;      ///< unique name, e.g. "waist", "left_leg"
  Points3<Scalar> loop;  ///< 3 x N closed chain, N >= 3 (reoriented to point into the garment)
};

/// @brief Everything that defines a garment model's shape: openings, entry opening and
/// skeleton. Factories return one (default_garment_geometry()); a simulation or an
/// initialiser fills one from its own data.
template <class Scalar>
struct GarmentGeometry {
  GarmentCategory category = GarmentCategory::Pants;  ///< category
  std::vector<OpeningGeometry<Scalar>> openings;      ///< the boundary components
  Index entry = 0;                                    ///< index of the entry opening b_0
  Vec3<Scalar> center = Vec3<Scalar>::Zero();         ///< the skeleton's central point
  /// One branch per opening (same order): a 3 x K path, K >= 1, from the point next to the
  /// central point out to the end point attached to the opening (normally its centre).
  std::vector<Points3<Scalar>> branches;
};

/// @brief All parameters of a garment model (DESIGN.md: k_s, k_Pl, d_Wr, stretch
/// tolerance, phi_Al, strengths).
template <class Scalar>
struct GarmentParameters {
  AbcmParameters<Scalar> abcm;               ///< ABCM constraints of every opening (Sec. IV)
  SkeletonParameters<Scalar> skeleton;       ///< skeleton stretching and bending (Sec. V)
  AttachmentParameters<Scalar> attachment;   ///< C5 / C6 of every opening (Eq. 21, 24)
  Scalar boundary_inverse_mass = Scalar(1);  ///< inverse mass of boundary points (>= 0)
  Scalar skeleton_inverse_mass = Scalar(1);  ///< inverse mass of skeleton points (>= 0)
  /// Before each Garment::solve(), move the (unpinned) skeleton points by the best rigid
  /// motion of all boundary points since the previous solve (follow_openings()), so that a
  /// rigid motion of the openings moves the skeleton rigidly; the constraints then only
  /// correct deformations. false: the skeleton follows by constraint projection alone (Sec. V).
  bool predict_skeleton = true;
};

/// An opening of a built Garment: its name and its boundary component (a view).
struct GarmentOpening {
  std::string name;             ///< unique name
  BoundaryComponent component;  ///< the points in the garment's store
};

/// Which skeleton branch an opening is attached to (through C5 and C6).
struct Attachment {
  Index opening = 0;  ///< index of the opening
  Index branch = 0;   ///< index of the skeleton branch
};

/// @brief A whole-garment model: one particle store holding the boundary components and the
/// skeleton, the attachments between them and one GarmentSolver with all their constraints,
/// so that one solve() call makes the whole model plausible.
///
/// Opening k is attached to skeleton branch k. Every opening is oriented (right-hand rule,
/// Eq. 14) so that its normal points into the garment, from the opening towards the
/// skeleton: the entry direction of Sec. II and the convention of C6 (Eq. 24).
/// Rest lengths and rest angles are those of the geometry given to the constructor (or of
/// the state when rebuild_constraints() is called).
template <class Scalar_>
class Garment {
 public:
  using Scalar = Scalar_;
  using Solver = GarmentSolver<Scalar>;

  /// @brief Builds the model from its geometry.
  /// @throws std::invalid_argument when the geometry is inconsistent (no opening, a branch
  /// count different from the opening count, an empty branch, a chain with fewer than 3
  /// points, empty or duplicate names, entry out of range, non-finite points) or a
  /// parameter is out of range.
  explicit Garment(const GarmentGeometry<Scalar>& geometry,
                   const GarmentParameters<Scalar>& params = {})
      : category_(geometry.category), entry_(geometry.entry), params_(params) {
    const std::size_t n = geometry.openings.size();
    if (n == 0) throw std::invalid_argument("abcm::Garment: a garment needs at least one opening");
    if (geometry.branches.size() != n)
      throw std::invalid_argument("abcm::Garment: one skeleton branch per opening is required");
    if (entry_ < 0 || entry_ >= static_cast<Index>(n))
      throw std::invalid_argument("abcm::Garment: entry opening index out of range");
    if (!geometry.center.allFinite())
      throw std::invalid_argument("abcm::Garment: non-finite central point");
    if (!(params.boundary_inverse_mass >= Scalar(0)) ||
        !(params.skeleton_inverse_mass >= Scalar(0)))
      throw std::invalid_argument("abcm::Garment: inverse masses must be >= 0");
    for (std::size_t k = 0; k < n; ++k) {
      const auto& o = geometry.openings[k];
      if (o.name.empty()) throw std::invalid_argument("abcm::Garment: every opening needs a name");
      for (std::size_t j = 0; j < k; ++j)
        if (geometry.openings[j].name == o.name)
          throw std::invalid_argument("abcm::Garment: duplicate opening name '" + o.name + "'");
      if (geometry.branches[k].cols() < 1 || !geometry.branches[k].allFinite())
        throw std::invalid_argument("abcm::Garment: branch of opening '" + o.name +
                                    "' needs finite points, at least its end point");
    }
    for (std::size_t k = 0; k < n; ++k) {
      const auto& branch = geometry.branches[k];
      const Index c = branch.cols();
      const Vec3<Scalar> end = branch.col(c - 1);
      const Vec3<Scalar> inner = c >= 2 ? Vec3<Scalar>(branch.col(c - 2)) : geometry.center;
      const auto& o = geometry.openings[k];
      GarmentOpening opening{o.name,
                             add_boundary_component(store_, o.loop, Vec3<Scalar>(inner - end),
                                                    params.boundary_inverse_mass)};
      openings_.push_back(std::move(opening));
    }
    skeleton_ =
        add_skeleton(store_, geometry.center, geometry.branches, params.skeleton_inverse_mass);
    for (std::size_t k = 0; k < n; ++k)
      attachments_.push_back({static_cast<Index>(k), static_cast<Index>(k)});
    rebuild_constraints();
  }

  /// The garment category.
  GarmentCategory category() const { return category_; }
  /// Number of openings (boundary components).
  Index opening_count() const { return static_cast<Index>(openings_.size()); }
  /// All openings, in the order given at construction.
  const std::vector<GarmentOpening>& openings() const { return openings_; }
  /// Opening `k`.
  const GarmentOpening& opening(Index k) const { return openings_.at(static_cast<std::size_t>(k)); }
  /// Index of the opening called `name`, or -1.
  Index find_opening(std::string_view name) const {
    for (std::size_t k = 0; k < openings_.size(); ++k)
      if (openings_[k].name == name) return static_cast<Index>(k);
    return -1;
  }
  /// Index of the entry opening \f$ b_0 \f$.
  Index entry_index() const { return entry_; }
  /// The entry opening \f$ b_0 \f$.
  const GarmentOpening& entry() const { return opening(entry_); }
  /// Indices of the target openings \f$ b_T \f$: every opening except \f$ b_0 \f$.
  std::vector<Index> target_indices() const {
    std::vector<Index> t;
    for (Index k = 0; k < opening_count(); ++k)
      if (k != entry_) t.push_back(k);
    return t;
  }
  /// The skeleton (a view into store()).
  const Skeleton& skeleton() const { return skeleton_; }
  /// Opening-to-branch attachments (C5 and C6 each).
  const std::vector<Attachment>& attachments() const { return attachments_; }
  /// The parameters the constraints were built with.
  const GarmentParameters<Scalar>& parameters() const { return params_; }

  /// The particle store (positions and inverse masses of every model point).
  ParticleStore<Scalar>& store() { return store_; }
  /// The particle store.
  const ParticleStore<Scalar>& store() const { return store_; }
  /// The solver with every constraint of the model.
  Solver& solver() { return solver_; }
  /// The solver with every constraint of the model.
  const Solver& solver() const { return solver_; }

  /// Points of opening `k` (read-only 3 x N block of the store).
  auto opening_points(Index k) const { return opening(k).component.points(store_); }
  /// Points of opening `k` (writable 3 x N block of the store).
  auto opening_points(Index k) { return opening(k).component.points(store_); }
  /// Centre \f$ m_p \f$ of opening `k` (mean point, as in Eq. 21).
  Vec3<Scalar> opening_center(Index k) const { return mean_point(opening_points(k)); }
  /// Unit normal \f$ \hat n_p \f$ (Eq. 14) of opening `k`, pointing into the garment; zero
  /// for a degenerate opening (zero shoelace normal).
  Vec3<Scalar> opening_normal(Index k) const {
    const Vec3<Scalar> n = polygon_normal(opening_points(k));
    if (!(n.squaredNorm() > detail::tiny_squared_norm<Scalar>())) return Vec3<Scalar>::Zero();
    return n.normalized();
  }
  /// Position of the skeleton's central point.
  Vec3<Scalar> center() const { return store_.positions().col(skeleton_.center); }

  /// @brief One solver call over every constraint of the model (ABCMs, skeleton, attachments).
  ///
  /// With GarmentParameters::predict_skeleton (the default) the skeleton first follows the
  /// openings rigidly (follow_openings()); the state after solving is the reference of the
  /// next prediction. With AbcmParameters::use_non_penetration (the default) no opening passes
  /// through itself, neither by the motion since the previous solve (the vision step of a
  /// tracker) nor by any sweep of this one (NonPenetration::solve(); last_non_penetration()
  /// tells what it limited). With AbcmParameters::use_uncoiling an entangled opening
  /// (|Wr| above its writhe bound) runs with lowered planarity until it has uncoiled
  /// (UncoilingPolicy).
  SolverStatistics<Scalar> solve(const SolverSettings<Scalar>& settings = {}) {
    if (params_.predict_skeleton) follow_openings();
    const bool uncoil = uses_uncoiling();
    if (uncoil)
      for (auto& u : uncoiling_)
        u.update(solver_, store_.positions());
    const SolverStatistics<Scalar> stats = params_.abcm.use_non_penetration
                                               ? guard_.solve(solver_, store_, settings)
                                               : solver_.solve(store_, settings);
    if (uncoil)
      for (auto& u : uncoiling_)
        u.update(solver_, store_.positions());
    reference_ = store_.positions();
    return stats;
  }

  /// @brief Makes the current state the reference of the next solve() (its skeleton prediction
  /// and its non-penetration test), as after construction: call it after replacing the
  /// positions wholesale (a re-initialisation), which must not count as one step.
  void reset_reference() {
    reference_ = store_.positions();
    guard_.reset(store_.positions());
  }
  /// What the non-penetration limited in the last solve().
  const NonPenetrationReport& last_non_penetration() const { return guard_.last_report(); }
  /// True while opening `k` is entangled and runs with lowered planarity (use_uncoiling).
  bool uncoiling(Index k) const {
    return uses_uncoiling() && uncoiling_.at(std::size_t(k)).entangled();
  }

  /// @brief Moves every unpinned skeleton point by the best rigid motion (best_rigid_motion())
  /// of all boundary points from the reference state (the state after the previous solve(),
  /// follow_openings(), rebuild_constraints() or construction) to the current one, and makes
  /// the current state the reference. Does nothing if the store changed size since then.
  void follow_openings() {
    auto& x = store_.positions();
    if (reference_.cols() != x.cols()) return;
    Index nb = 0;
    Vec3<Scalar> ca = Vec3<Scalar>::Zero(), cb = Vec3<Scalar>::Zero();
    for (const auto& o : openings_) {
      const Index f = o.component.first, c = o.component.count;
      ca += reference_.middleCols(f, c).rowwise().sum();
      cb += x.middleCols(f, c).rowwise().sum();
      nb += c;
    }
    ca /= Scalar(nb);
    cb /= Scalar(nb);
    Eigen::Matrix<Scalar, 3, 3> H = Eigen::Matrix<Scalar, 3, 3>::Zero();
    for (const auto& o : openings_)
      for (Index i = o.component.first; i < o.component.first + o.component.count; ++i)
        H.noalias() += (reference_.col(i) - ca) * (x.col(i) - cb).transpose();
    const RigidMotion<Scalar> m = detail::rigid_motion_from_covariance(H, ca, cb);
    const auto& w = store_.inverse_masses();
    auto move = [&](Index p) {
      if (w[p] > Scalar(0)) x.col(p) = (m.rotation * x.col(p) + m.translation).eval();
    };
    move(skeleton_.center);
    for (const auto& br : skeleton_.branches)
      for (Index i = 0; i < br.count; ++i)
        move(br.first + i);
    reference_ = x;  // calling it again before the next solve moves nothing
  }
  /// Largest violation of any constraint in the current state (0 = plausible).
  Scalar max_violation() const { return solver_.max_violation(store_.positions()); }

  /// @brief Rebuilds every constraint with rest lengths and angles from the current positions.
  /// @throws std::invalid_argument for parameters out of range (the model is then unchanged).
  void rebuild_constraints() {
    Solver s;
    for (const auto& o : openings_)
      add_abcm_constraints(s, store_, o.component, params_.abcm);
    add_skeleton_constraints(s, store_, skeleton_, params_.skeleton);
    for (const auto& a : attachments_)
      add_attachment_constraints(s, store_, opening(a.opening).component, skeleton_, a.branch,
                                 params_.attachment);
    solver_ = std::move(s);
    std::vector<BoundaryComponent> chains;
    uncoiling_.clear();
    for (const auto& o : openings_) {
      chains.push_back(o.component);
      uncoiling_.emplace_back(o.component);
      uncoiling_.back().max_writhe = params_.abcm.max_writhe;
    }
    guard_ = NonPenetration<Scalar>(chains, params_.abcm.non_penetration);
    reset_reference();
  }
  /// Replaces the parameters and rebuilds the constraints from the current positions.
  /// @throws std::invalid_argument for parameters out of range (the model is then unchanged).
  void set_parameters(const GarmentParameters<Scalar>& params) {
    const GarmentParameters<Scalar> old = params_;
    params_ = params;
    try {
      rebuild_constraints();
    } catch (...) {
      params_ = old;
      throw;
    }
  }

  /// The current state as a geometry (openings as stored, i.e. oriented into the garment).
  GarmentGeometry<Scalar> geometry() const {
    GarmentGeometry<Scalar> g;
    g.category = category_;
    g.entry = entry_;
    g.center = center();
    for (const auto& o : openings_)
      g.openings.push_back({o.name, o.component.points(store_)});
    for (Index b = 0; b < skeleton_.branch_count(); ++b)
      g.branches.push_back(
          store_.positions().middleCols(skeleton_.branch(b).first, skeleton_.branch(b).count));
    return g;
  }

 private:
  GarmentCategory category_;
  Index entry_;
  GarmentParameters<Scalar> params_;
  ParticleStore<Scalar> store_;
  std::vector<GarmentOpening> openings_;
  Skeleton skeleton_;
  std::vector<Attachment> attachments_;
  bool uses_uncoiling() const {
    return params_.abcm.use_uncoiling && params_.abcm.use_planarity && params_.abcm.use_writhe;
  }

  Solver solver_;
  Points3<Scalar> reference_;  // positions after the last solve (for follow_openings())
  NonPenetration<Scalar> guard_;
  std::vector<UncoilingPolicy<Scalar>> uncoiling_;  // one per opening
};

/// Double-precision garment.
using Garmentd = Garment<double>;
/// Single-precision garment.
using Garmentf = Garment<float>;

}  // namespace abcm
