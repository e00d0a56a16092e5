// SPDX-License-Identifier: BSD-3-Clause
/// @file garment.hpp
/// @brief A whole-garment model: boundary components (ABCMs, Sec. IV) with the entry opening
/// \f$ b_0 \f$, an Active Skeleton Model (Sec. V), their attachments, and one solver holding
/// every constraint.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "../constraints/grasp.hpp"
#include "../geometry/rigid_motion.hpp"  // also the Kabsch rotation of perception
#include "../solver/solver.hpp"
#include "abcm_builder.hpp"
#include "boundary_component.hpp"
#include "grasp_settings.hpp"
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
/// the skeleton's stretching and bending, then C5, C6 and, last in every sweep, the grasps
/// (so that held points end each sweep where the gripper holds them).
template <class Scalar>
using GarmentSolver =
    typename detail::ExtendSolver<AbcmSolver<Scalar>, ConnectednessConstraint<Scalar>,
                                  AlignmentConstraint<Scalar>, GraspConstraint<Scalar>>::type;

/// @brief One opening of a garment given by its points (input of the Garment constructor).
template <class Scalar>
struct OpeningGeometry {
  std::string name;      ///< unique name, e.g. "waist", "left_leg"
  Points3<Scalar> loop;  ///< 3 x N closed chain, N >= 3 (reoriented to point into the garment)

  /// The same opening in scalar `Other` (points converted).
  template <class Other>
  OpeningGeometry<Other> cast() const {
    return {name, loop.template cast<Other>()};
  }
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

  /// @brief The same geometry in scalar `Other` (e.g. the `GarmentGeometry<double>` of an
  /// initialiser for a `Garment<float>`): every point converted, names and indices kept.
  template <class Other>
  GarmentGeometry<Other> cast() const {
    GarmentGeometry<Other> g;
    g.category = category;
    for (const auto& o : openings)
      g.openings.push_back(o.template cast<Other>());
    g.entry = entry;
    g.center = center.template cast<Other>();
    for (const auto& b : branches)
      g.branches.push_back(b.template cast<Other>());
    return g;
  }
};

/// @brief All parameters of a garment model (docs/garments.md "Parameters": k_s, k_Pl, d_Wr,
/// stretch tolerance, phi_Al, strengths).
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

  /// The same parameters in scalar `Other`.
  template <class Other>
  GarmentParameters<Other> cast() const {
    GarmentParameters<Other> p;
    p.abcm = abcm.template cast<Other>();
    p.skeleton = skeleton.template cast<Other>();
    p.attachment = attachment.template cast<Other>();
    p.boundary_inverse_mass = Other(boundary_inverse_mass);
    p.skeleton_inverse_mass = Other(skeleton_inverse_mass);
    p.predict_skeleton = predict_skeleton;
    return p;
  }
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
  /// The scalar type (float or double).
  using Scalar = Scalar_;
  /// The solver of the garment's constraints (GarmentSolver).
  using Solver = GarmentSolver<Scalar>;

  /// @brief Builds the model from its geometry.
  /// @throws std::invalid_argument when the geometry is inconsistent (no opening, a branch
  /// count different from the opening count, an empty branch, a chain with fewer than 3
  /// points, empty or duplicate names, entry out of range, non-finite points) or a
  /// parameter is out of range.
  explicit Garment(const GarmentGeometry<Scalar>& geometry,
                   const GarmentParameters<Scalar>& params = {})
      : Garment(geometry, params, true) {}

  /// @brief This garment in scalar `Other` (e.g. a `Garment<float>` of a `Garment<double>`
  /// from the initialiser): the same openings, skeleton, parameters, current positions,
  /// inverse masses (pinned grasp points stay pinned), grasps (Garment::grasp()) and rest
  /// lengths and angles (those of construction or of the last rebuild_constraints()), each
  /// value converted; the particle
  /// order is kept, so store indices carry over.
  template <class Other>
  Garment<Other> cast() const {
    Garment<Other> out(geometry_at(rest_).template cast<Other>(), params_.template cast<Other>(),
                       false);
    out.store_.positions() = store_.positions().template cast<Other>();
    out.store_.inverse_masses() = store_.inverse_masses().template cast<Other>();
    out.reference_ = reference_.template cast<Other>();
    // the grasps, with their last poses
    for (const auto& c : solver_.template constraints<GraspConstraint<Scalar>>()) {
      GraspConstraint<Other> d;
      d.particle_index = c.particle_index;
      d.local = c.local.template cast<Other>();
      d.target = c.target.template cast<Other>();
      d.slack = Other(c.slack);
      d.grasp_id = c.grasp_id;
      d.settings = {Other(c.settings.strength), Other(c.settings.compliance)};
      out.solver_.add(d);
    }
    for (const auto& g : grasp_poses_) {
      GraspSettings<Other> gs;
      gs.radius = Other(g.settings.radius);
      gs.reach = Other(g.settings.reach);
      gs.slack = Other(g.settings.slack);
      gs.strength = Other(g.settings.strength);
      gs.carry_length = Other(g.settings.carry_length);
      out.grasp_poses_.push_back(
          {g.id,
           {g.pose.rotation.template cast<Other>(), g.pose.translation.template cast<Other>()},
           gs});
    }
    return out;
  }

 private:
  template <class>
  friend class Garment;
  // orient: orient each opening into the garment (the public constructor); false keeps the
  // given order (cast(), whose geometry is already oriented).
  Garment(const GarmentGeometry<Scalar>& geometry, const GarmentParameters<Scalar>& params,
          bool orient)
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
      const Vec3<Scalar> into = orient ? Vec3<Scalar>(inner - end) : Vec3<Scalar>::Zero();
      GarmentOpening opening{
          o.name, add_boundary_component(store_, o.loop, into, params.boundary_inverse_mass)};
      openings_.push_back(std::move(opening));
    }
    skeleton_ =
        add_skeleton(store_, geometry.center, geometry.branches, params.skeleton_inverse_mass);
    for (std::size_t k = 0; k < n; ++k)
      attachments_.push_back({static_cast<Index>(k), static_cast<Index>(k)});
    rebuild_constraints();
  }

 public:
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
  /// (UncoilingPolicy). With AbcmParameters::writhe_recovery_passes, a solve that leaves an
  /// opening above its writhe bound (plus `writhe_recovery_margin`) is run again, at most
  /// that many times (the statistics are those of the last run).
  SolverStatistics<Scalar> solve(const SolverSettings<Scalar>& settings = {}) {
    if (params_.predict_skeleton) follow_openings();
    SolverStatistics<Scalar> stats = solve_constraints(settings);
    NonPenetrationReport report = guard_.last_report();
    for (int pass = 0; pass < params_.abcm.writhe_recovery_passes && above_writhe_bound(); ++pass) {
      stats = solve_constraints(settings);
      if (params_.abcm.use_non_penetration) report += guard_.last_report();
    }
    non_penetration_report_ = report;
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
  /// What the non-penetration limited in the last solve() (its writhe recovery passes included).
  const NonPenetrationReport& last_non_penetration() const { return non_penetration_report_; }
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
  /// @brief Grasp `id` holds the model points `particles` (store indices) from now on, the
  /// gripper being at `pose` (model frame): each is tied (GraspConstraint) to the point of the
  /// gripper frame where it is now. Replaces an earlier grasp with the same id.
  /// @throws std::invalid_argument for an index out of range, a non-finite pose or bad settings.
  void grasp(int id, const std::vector<Index>& particles, const RigidMotion<Scalar>& pose,
             const GraspSettings<Scalar>& settings = {}) {
    check_grasp(pose, settings);
    for (Index i : particles)
      if (i < 0 || i >= store_.size())
        throw std::invalid_argument("abcm::Garment::grasp: particle index out of range");
    release(id);
    const auto& x = store_.positions();
    for (Index i : particles)
      add_grasp_constraint(GraspConstraint<Scalar>::hold(
          i, x.col(i), pose.rotation, pose.translation, settings.slack, id,
          ConstraintSettings<Scalar>{settings.strength, Scalar(0)}));
    grasp_poses_.push_back({id, pose, settings});
  }

  /// @brief Grasp `id` at the gripper's tool point `point` (model frame), the gripper being
  /// at `pose`: the boundary point nearest to `point` and its neighbours along its chain, as
  /// far as they are within `settings.radius` of `point`, are held rigidly (one piece of one
  /// rim: of a flat opening, not the layer under it; with `settings.facing` known, of the
  /// layer facing the fingers, see GraspSettings::facing);
  /// when none is that close, the nearest boundary point within `settings.reach` is tethered:
  /// held at its present offset in the gripper's frame, within `settings.tether_slack` (the
  /// fingers close on the cloth behind the rim, and the cloth between them and the rim goes
  /// where they go). Returns the particles held (empty: nothing within reach, no grasp made).
  /// @throws std::invalid_argument for a non-finite point or pose or bad settings.
  std::vector<Index> grasp_near(int id, const Vec3<Scalar>& point, const RigidMotion<Scalar>& pose,
                                const GraspSettings<Scalar>& settings = {}) {
    check_grasp(pose, settings);
    if (!point.allFinite())
      throw std::invalid_argument("abcm::Garment::grasp_near: non-finite grasp point");
    release(id);
    const auto& x = store_.positions();
    std::vector<Index> held;
    Index nearest = -1;
    const BoundaryComponent* chain = nullptr;
    Scalar best = std::numeric_limits<Scalar>::infinity();
    // the nearest point; with `facing` known, the nearest one of the layer facing the fingers
    // within reach, when there is one
    for (int pass = settings.facing.isZero() ? 1 : 0; pass < 2 && !chain; ++pass)
      for (std::size_t k = 0; k < openings_.size(); ++k) {
        const BoundaryComponent& bc = openings_[k].component;
        const Vec3<Scalar> side =
            pass == 0 ? facing_layer_direction(Index(k), settings.facing) : Vec3<Scalar>::Zero();
        for (Index j = 0; j < bc.count; ++j) {
          const Index i = bc.particle(j);
          const Scalar d = (x.col(i) - point).norm();
          if (!(d < best) || (pass == 0 && d > settings.reach)) continue;
          if (pass == 0 &&
              !((x.col(bc.particle(j + 1)) - x.col(bc.particle(j - 1))).dot(side) > Scalar(0)))
            continue;
          best = d;
          nearest = i;
          chain = &bc;
        }
      }
    if (chain && best <= settings.radius) {
      // the fingers pinch one piece of one rim: the run of the nearest point's chain within
      // the radius around it (not the layer under it, which is as near in a flat opening)
      const Index n = chain->count, k0 = nearest - chain->first;
      const auto within = [&](Index k) {
        return (x.col(chain->particle(k)) - point).norm() <= settings.radius;
      };
      Index back = 0, ahead = 0;
      while (ahead + 1 < n && within(k0 + ahead + 1))
        ++ahead;
      while (back + ahead + 1 < n && within(k0 - back - 1))
        ++back;
      for (Index j = -back; j <= ahead; ++j)
        held.push_back(chain->particle(k0 + j));
    }
    const ConstraintSettings<Scalar> cs{settings.strength, Scalar(0)};
    if (!held.empty()) {
      for (Index i : held)
        add_grasp_constraint(GraspConstraint<Scalar>::hold(
            i, x.col(i), pose.rotation, pose.translation, settings.slack, id, cs));
    } else if (nearest >= 0 && best <= settings.reach) {
      // a tether: the target is the tool point, the slack the present distance
      GraspConstraint<Scalar> c = GraspConstraint<Scalar>::hold(
          nearest, x.col(nearest), pose.rotation, pose.translation, settings.tether_slack, id, cs);
      add_grasp_constraint(c);
      held.push_back(nearest);
    }
    if (!held.empty()) grasp_poses_.push_back({id, pose, settings});
    return held;
  }

  /// @brief The gripper of grasp `id` is now at `pose`: the targets of its points move with
  /// it, and every rigidly held point is put on its target at once (so that the vision step
  /// of the next frame starts from there); tethered points are pulled in by the next solve().
  /// Does nothing for an unknown id.
  /// @throws std::invalid_argument for a non-finite pose.
  void set_grasp_pose(int id, const RigidMotion<Scalar>& pose) {
    if (!pose.rotation.allFinite() || !pose.translation.allFinite())
      throw std::invalid_argument("abcm::Garment::set_grasp_pose: non-finite pose");
    auto& x = store_.positions();
    for (auto& g : grasp_poses_)
      if (g.id == id) {
        if (g.settings.carry_length > Scalar(0)) carry(id, g.pose, pose, g.settings.carry_length);
        g.pose = pose;
      }
    for (auto& c : solver_.template constraints<GraspConstraint<Scalar>>()) {
      if (c.grasp_id != id) continue;
      c.set_pose(pose.rotation, pose.translation);
      if (c.slack == Scalar(0)) x.col(c.particle_index) = c.target;
    }
  }

  /// Lets go of grasp `id` (its points are free again). Does nothing for an unknown id.
  void release(int id) {
    auto& cs = solver_.template constraints<GraspConstraint<Scalar>>();
    cs.erase(std::remove_if(cs.begin(), cs.end(), [&](const auto& c) { return c.grasp_id == id; }),
             cs.end());
    grasp_poses_.erase(std::remove_if(grasp_poses_.begin(), grasp_poses_.end(),
                                      [&](const auto& g) { return g.id == id; }),
                       grasp_poses_.end());
  }
  /// True while grasp `id` holds points.
  bool holds(int id) const {
    for (const auto& g : grasp_poses_)
      if (g.id == id) return true;
    return false;
  }
  /// The particles grasp `id` holds (empty for an unknown id).
  std::vector<Index> held_points(int id) const {
    std::vector<Index> p;
    for (const auto& c : solver_.template constraints<GraspConstraint<Scalar>>())
      if (c.grasp_id == id) p.push_back(c.particle_index);
    return p;
  }
  /// True when particle `i` is held by some grasp.
  bool is_held(Index i) const {
    for (const auto& c : solver_.template constraints<GraspConstraint<Scalar>>())
      if (c.particle_index == i) return true;
    return false;
  }

  /// Largest violation of any constraint in the current state (0 = plausible).
  Scalar max_violation() const { return solver_.max_violation(store_.positions()); }

  /// @brief Rebuilds every constraint with rest lengths and angles from the current positions.
  /// @throws std::invalid_argument for parameters out of range (the model is then unchanged).
  void rebuild_constraints() {
    Solver s;
    // grasps survive a rebuild
    for (const auto& c : solver_.template constraints<GraspConstraint<Scalar>>())
      s.add(c);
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
    rest_ = store_.positions();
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
  GarmentGeometry<Scalar> geometry() const { return geometry_at(store_.positions()); }

 private:
  // The geometry of this garment's layout at positions x (the store's or rest_).
  GarmentGeometry<Scalar> geometry_at(const Points3<Scalar>& x) const {
    GarmentGeometry<Scalar> g;
    g.category = category_;
    g.entry = entry_;
    g.center = x.col(skeleton_.center);
    for (const auto& o : openings_)
      g.openings.push_back({o.name, x.middleCols(o.component.first, o.component.count)});
    for (Index b = 0; b < skeleton_.branch_count(); ++b)
      g.branches.push_back(x.middleCols(skeleton_.branch(b).first, skeleton_.branch(b).count));
    return g;
  }

  struct GraspPose {
    int id;
    RigidMotion<Scalar> pose;
    GraspSettings<Scalar> settings;
  };
  // GraspSettings::carry_length: the free points of the openings grasp `id` holds follow the
  // gripper's motion from `from` to `to`, weighted by their distance to the held points.
  void carry(int id, const RigidMotion<Scalar>& from, const RigidMotion<Scalar>& to,
             Scalar length) {
    const Eigen::Matrix<Scalar, 3, 3> R = to.rotation * from.rotation.transpose();
    const Vec3<Scalar> t = to.translation - R * from.translation;
    auto& x = store_.positions();
    const auto& grasps = solver_.template constraints<GraspConstraint<Scalar>>();
    for (const auto& o : openings_) {
      const Index f = o.component.first, n = o.component.count;
      bool holds_it = false;
      for (const auto& c : grasps)
        holds_it =
            holds_it || (c.grasp_id == id && c.particle_index >= f && c.particle_index < f + n);
      if (!holds_it) continue;
      for (Index i = f; i < f + n; ++i) {
        if (is_held(i) || !(store_.inverse_masses()[i] > Scalar(0))) continue;
        Scalar d2 = std::numeric_limits<Scalar>::infinity();
        for (const auto& c : grasps)
          if (c.grasp_id == id)
            d2 = std::min(d2, (x.col(i) - x.col(c.particle_index)).squaredNorm());
        const Scalar w = std::exp(-d2 / (Scalar(2) * length * length));
        x.col(i) += w * (R * x.col(i) + t - x.col(i));
      }
    }
  }
  // The direction d x u in which opening k runs through its layer facing the side u (see
  // GraspSettings::facing); d, into the garment, from the end point of the opening's skeleton
  // branch to its inner point. Zero for a zero-length last segment.
  Vec3<Scalar> facing_layer_direction(Index k, const Vec3<Scalar>& u) const {
    const auto& x = store_.positions();
    const Index b = attachments_.at(std::size_t(k)).branch;
    const Vec3<Scalar> d = x.col(skeleton_.inner_point(b)) - x.col(skeleton_.end_point(b));
    return d.cross(u);
  }
  static void check_grasp(const RigidMotion<Scalar>& pose, const GraspSettings<Scalar>& s) {
    if (!pose.rotation.allFinite() || !pose.translation.allFinite())
      throw std::invalid_argument("abcm::Garment: non-finite grasp pose");
    if (!s.facing.allFinite()) throw std::invalid_argument("abcm::Garment: non-finite facing");
    if (!(s.slack >= Scalar(0)) || !(s.radius >= Scalar(0)) || !(s.reach >= Scalar(0)) ||
        !(s.tether_slack >= Scalar(0)) || !(s.strength > Scalar(0) && s.strength <= Scalar(1)))
      throw std::invalid_argument("abcm::Garment: bad grasp settings");
  }
  void add_grasp_constraint(const GraspConstraint<Scalar>& c) { solver_.add(c); }

  GarmentCategory category_;
  Index entry_;
  GarmentParameters<Scalar> params_;
  ParticleStore<Scalar> store_;
  std::vector<GarmentOpening> openings_;
  Skeleton skeleton_;
  std::vector<Attachment> attachments_;
  // One solver call (with the non-penetration and the uncoiling policy when they are on).
  SolverStatistics<Scalar> solve_constraints(const SolverSettings<Scalar>& settings) {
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
    return stats;
  }
  // Does an opening with a writhe constraint exceed its bound by more than the recovery margin?
  bool above_writhe_bound() const {
    if (!params_.abcm.use_writhe) return false;
    using std::abs;
    const Scalar bound = params_.abcm.max_writhe + params_.abcm.writhe_recovery_margin;
    for (Index k = 0; k < Index(openings_.size()); ++k)
      if (abs(writhe(opening_points(k))) > bound) return true;
    return false;
  }
  bool uses_uncoiling() const {
    return params_.abcm.use_uncoiling && params_.abcm.use_planarity && params_.abcm.use_writhe;
  }

  Solver solver_;
  Points3<Scalar> reference_;           // positions after the last solve (for follow_openings())
  std::vector<GraspPose> grasp_poses_;  // the grasps made, with their last pose
  Points3<Scalar> rest_;                // positions the constraints were built from (for cast())
  NonPenetration<Scalar> guard_;
  std::vector<UncoilingPolicy<Scalar>> uncoiling_;  // one per opening
  NonPenetrationReport non_penetration_report_;     // of the last solve()
};

/// Double-precision garment.
using Garmentd = Garment<double>;
/// Single-precision garment.
using Garmentf = Garment<float>;

}  // namespace abcm
