// SPDX-License-Identifier: BSD-3-Clause
/// @file cloth_prior.hpp
/// @brief A physics prior for tracking a held garment: a cloth of the garment's template,
/// fitted to the model's openings, driven by the known grasp and corrected by the tracker.
///
/// Not in the paper. The edges of a rim seen edge-on or hanging behind the cloth do not say
/// where it is (docs/tracking.md); the cloth does: held at the grasp, under gravity, on the
/// table. The idea is that of Schulman et al. ("Tracking Deformable Objects with Point
/// Clouds", ICRA 2013): a simulation of the whole object, grasps included, inside the
/// tracking loop, pulled toward what is observed. Here it is a loop around a Tracker:
///
///     prior.advance(hand_pose, grasped);  // the cloth follows the gripper for one frame
///     prior.pull(garment);                // predict: the model's rims toward the cloth's
///     tracker.track(garment, ...);        // observe: edges, ICP, Voronoi, the constraints
///     prior.correct(garment);             // the cloth's rims toward the tracked model
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../core/geometry/rigid_motion.hpp"
#include "../core/geometry/writhe.hpp"
#include "../core/models/garment.hpp"
#include "cloth.hpp"
#include "garment_mesh.hpp"
#include "garment_template.hpp"

namespace abcm::sim {

/// @brief Parameters of a ClothPrior (every field has a working default).
template <class Scalar>
struct ClothPriorSettings {
  /// Fraction of the way each free point of a held opening (one with a grasped point) moves
  /// toward the cloth's rim before the vision step, per frame.
  Scalar held_pull = Scalar(0.5);
  /// The same for the other openings (they are seen well; the cloth drifts there).
  Scalar free_pull = Scalar(0.2);
  /// Fraction of the way each rim vertex of the cloth moves toward the tracked model after
  /// the vision step, per frame, for a held opening (small: its edges mislead).
  Scalar held_correction = Scalar(0.2);
  /// The same for the other openings.
  Scalar free_correction = Scalar(0.5);
  Scalar frame_rate = Scalar(30);  ///< frames per second of the tracked sequence
  int steps_per_frame = 4;         ///< cloth steps per frame
  /// Grasped cloth vertices: front-panel vertices within this distance of the hand, on the
  /// table plane, when the grasp begins (m).
  Scalar grasp_radius = Scalar(0.015);
  /// A pull that changes an opening's writhe by more than this is halved (up to three times,
  /// then not made): the cloth must not pull a rim through itself.
  Scalar max_writhe_change = Scalar(0.25);
  /// The fit of the template to the model's openings is refused above this mean distance (m).
  Scalar max_fit_error = Scalar(0.02);
  MeshOptions<Scalar> mesh;     ///< mesh of the fitted template
  ClothSettings<Scalar> cloth;  ///< cloth parameters (time_step is set from the frame rate)
};

/// @brief The cloth of a garment template fitted to a flat Garment model and run beside the
/// tracker (see the file comment for the loop).
///
/// The fit: the template's opening loops, resampled to the model's points (and its skeleton
/// centre when the openings lie on one line, as a flat cap's rim does) are matched to the
/// model's openings (and skeleton centre) by a least-squares affine map on
/// the table plane (the garment's size and aspect), then a rigid one (its pose); each opening's
/// start point and direction are searched. The cloth is built from the template scaled by the
/// affine map's stretch, so it is at rest in the fitted pose. Model point i of an opening with N
/// points corresponds to the cloth's rim at the fraction (i - s) / N of its rest arc length, s the
/// opening's start shift.
template <class Scalar>
class ClothPrior {
 public:
  /// @brief Fits `nominal` to the openings of `model` (lying flat on the table, table frame).
  /// @throws std::invalid_argument when the opening counts differ, the model is not finite,
  /// the settings are out of range, or the fit's mean distance exceeds `max_fit_error`.
  ClothPrior(const GarmentTemplate<Scalar>& nominal, const Garment<Scalar>& model,
             const ClothPriorSettings<Scalar>& settings = {})
      : settings_(settings) {
    check_settings();
    if (Index(nominal.openings.size()) != model.opening_count())
      throw std::invalid_argument("abcm::sim::ClothPrior: the template has " +
                                  std::to_string(nominal.openings.size()) +
                                  " openings, the model " + std::to_string(model.opening_count()));
    if (!model.store().positions().allFinite())
      throw std::invalid_argument("abcm::sim::ClothPrior: the model has non-finite points");
    shifts_.assign(nominal.openings.size(), 0);
    model_centre_ = model.geometry().center.template head<2>();
    template_centre_ = nominal.skeleton_center;
    use_centre_ = openings_on_a_line(model);
    const Eigen::Matrix<Scalar, 2, 2> stretch = fit_stretch(nominal, model);
    GarmentTemplate<Scalar> fitted = nominal;
    for (Index i = 0; i < fitted.outline.cols(); ++i)
      fitted.outline.col(i) = stretch * nominal.outline.col(i);
    fitted.skeleton_center = stretch * nominal.skeleton_center;
    for (auto& b : fitted.branches)
      for (Index i = 0; i < b.points.cols(); ++i)
        b.points.col(i) = stretch * b.points.col(i);
    mesh_ = make_garment_mesh(fitted, settings_.mesh);
    template_centre_ = fitted.skeleton_center;
    compute_fractions();
    const Rigid2 pose = fit_pose(mesh_, model);
    fit_error_ = pose.error;
    if (!(fit_error_ <= settings_.max_fit_error))
      throw std::invalid_argument(
          "abcm::sim::ClothPrior: the template fits the model's openings "
          "only to " +
          std::to_string(1000.0 * double(fit_error_)) +
          " mm (is the garment flat, of this category?)");
    ClothSettings<Scalar> cs = settings_.cloth;
    cs.time_step = Scalar(1) / (settings_.frame_rate * Scalar(settings_.steps_per_frame));
    Points3<Scalar> x(3, mesh_.vertex_count());
    for (Index i = 0; i < mesh_.vertex_count(); ++i) {
      const Vec2<Scalar> q = pose.apply(mesh_.uv.col(i));
      x.col(i) << q.x(), q.y(), mesh_.rest(2, i) + cs.contact_margin;
    }
    cloth_.emplace_back(mesh_, x, cs);
  }

  /// @brief Advances the cloth by one frame with the gripper moving (linearly) to `hand`.
  /// While `grasped`, the cloth's front-panel vertices within `grasp_radius` of the hand (on
  /// the table plane) at the first grasped frame are held; they follow the hand and its
  /// rotation since then. `grasped` false releases them.
  /// @throws std::invalid_argument for a non-finite pose.
  void advance(const RigidMotion<Scalar>& hand, bool grasped) {
    if (!hand.translation.allFinite() || !hand.rotation.allFinite())
      throw std::invalid_argument("abcm::sim::ClothPrior::advance: non-finite hand pose");
    Cloth<Scalar>& c = cloth_.front();
    if (!started_) {
      hand_ = hand.translation;
      started_ = true;
    }
    const int n = settings_.steps_per_frame;
    for (int s = 1; s <= n; ++s) {
      const Vec3<Scalar> h = hand_ + (hand.translation - hand_) * (Scalar(s) / Scalar(n));
      if (grasped && !holding_) {
        std::vector<Index> held;
        for (Index i = 0; i < mesh_.vertex_count(); ++i)
          if (mesh_.is_front[std::size_t(i)] && !mesh_.is_seam[std::size_t(i)] &&
              (c.positions().col(i) - h).template head<2>().norm() < settings_.grasp_radius)
            held.push_back(i);
        if (held.empty()) held.push_back(nearest_front_vertex(h));
        c.grasp(held, h);
        grasp_rotation_ = hand.rotation;
        holding_ = true;
      }
      if (!grasped && holding_) {
        c.release();
        holding_ = false;
      }
      if (holding_) c.set_hand(h, hand.rotation * grasp_rotation_.transpose());
      c.step();
    }
    hand_ = hand.translation;
  }

  /// @brief Predict: while the cloth is held (advance() with `grasped`), every free point of
  /// every opening moves toward the cloth's rim, by `held_pull` in an opening with a held
  /// point, `free_pull` in the others (less when that would change the opening's writhe by
  /// more than `max_writhe_change`). Held points keep their place (their grasp places
  /// them). While nothing holds the cloth, the model is left alone: a garment moved by
  /// something the tracker is not told of (a hand not seen) is not held back by a cloth
  /// lying still.
  void pull(Garment<Scalar>& model) const {
    check_model(model);
    if (!holding_) return;  // nothing holds the cloth: it knows no more than the tracker
    auto& X = model.store().positions();
    for (Index k = 0; k < model.opening_count(); ++k) {
      const auto& bc = model.opening(k).component;
      const Scalar a = opening_held(model, k) ? settings_.held_pull : settings_.free_pull;
      if (!(a > Scalar(0))) continue;
      const Index n = bc.size();
      backup_ = X.middleCols(bc.first, n);
      const Scalar wr = writhe(backup_);
      // the full step, else half of it, a quarter, an eighth: the first that keeps the writhe
      // (a rim pulled through itself would stay entangled: the solve cannot undo that)
      for (Scalar f = Scalar(1); f > Scalar(0.1); f *= Scalar(0.5)) {
        for (Index i = 0; i < n; ++i) {
          if (model.is_held(bc.first + i)) continue;
          const Vec3<Scalar> target =
              rim_at(std::size_t(k), Scalar(template_index(std::size_t(k), i, n)) / Scalar(n));
          X.col(bc.first + i) = backup_.col(i) + f * a * (target - backup_.col(i));
        }
        if (std::abs(writhe(X.middleCols(bc.first, n)) - wr) <= settings_.max_writhe_change) break;
        X.middleCols(bc.first, n) = backup_;  // none kept it: no pull this frame
      }
    }
  }

  /// @brief Correct: every rim vertex of the cloth moves toward the model's opening at its
  /// rest fraction, by `held_correction` in a held opening, `free_correction` in the others
  /// (positions only: the cloth's velocities are kept).
  void correct(const Garment<Scalar>& model) {
    check_model(model);
    Cloth<Scalar>& c = cloth_.front();
    for (Index k = 0; k < model.opening_count(); ++k) {
      const Scalar b =
          opening_held(model, k) ? settings_.held_correction : settings_.free_correction;
      if (!(b > Scalar(0))) continue;
      const auto P = model.opening_points(k);
      const Index n = P.cols();
      const auto& loop = mesh_.opening_loops[std::size_t(k)];
      for (std::size_t j = 0; j < loop.size(); ++j) {
        // the model point at this vertex's fraction (model point i sits at fraction i / n)
        const Scalar u = fractions_[std::size_t(k)][j] * Scalar(n);
        const Index i0 = Index(std::floor(u)) % n;
        const Scalar t = u - std::floor(u);
        const Vec3<Scalar> m = (Scalar(1) - t) * P.col(model_index(std::size_t(k), i0, n)) +
                               t * P.col(model_index(std::size_t(k), i0 + 1, n));
        c.move_toward(loop[j], m, b);
      }
    }
  }

  /// Distance from `p` to the nearest vertex of the cloth (m).
  Scalar distance_to_cloth(const Vec3<Scalar>& p) const {
    return (cloth_.front().positions().colwise() - p).colwise().norm().minCoeff();
  }
  /// True while the cloth is held (advance() with `grasped`).
  bool holding() const { return holding_; }

  /// Mean distance of the fitted template's openings to the model's at construction (m).
  Scalar fit_error() const { return fit_error_; }
  /// The cloth (table frame).
  const Cloth<Scalar>& cloth() const { return cloth_.front(); }
  /// The mesh of the fitted template.
  const GarmentMesh<Scalar>& mesh() const { return mesh_; }
  /// The settings.
  const ClothPriorSettings<Scalar>& settings() const { return settings_; }
  /// @brief The cloth's rim of opening `k` at the rest fraction `f` of its length (from the
  /// template's start point t_a; taken modulo 1).
  Vec3<Scalar> rim_at(std::size_t k, Scalar f) const {
    const auto& loop = mesh_.opening_loops.at(k);
    const auto& fr = fractions_[k];
    const std::size_t n = loop.size();
    const Scalar g = f - std::floor(f);
    std::size_t j = 0;
    while (j + 1 < n && fr[j + 1] <= g)
      ++j;
    const Scalar f1 = j + 1 < n ? fr[j + 1] : Scalar(1);
    const Scalar t = f1 > fr[j] ? (g - fr[j]) / (f1 - fr[j]) : Scalar(0);
    const auto& X = cloth_.front().positions();
    return (Scalar(1) - t) * X.col(loop[j]) + t * X.col(loop[(j + 1) % n]);
  }

 private:
  struct Rigid2 {  // q = R (p - ca) + cb on the table plane
    Eigen::Matrix<Scalar, 2, 2> R = Eigen::Matrix<Scalar, 2, 2>::Identity();
    Vec2<Scalar> ca = Vec2<Scalar>::Zero(), cb = Vec2<Scalar>::Zero();
    Scalar error = std::numeric_limits<Scalar>::infinity();
    Vec2<Scalar> apply(const Vec2<Scalar>& p) const { return R * (p - ca) + cb; }
  };

  void check_settings() const {
    const auto& s = settings_;
    const auto unit = [](Scalar v) { return v >= Scalar(0) && v <= Scalar(1); };
    if (!unit(s.held_pull) || !unit(s.free_pull) || !unit(s.held_correction) ||
        !unit(s.free_correction))
      throw std::invalid_argument("abcm::sim::ClothPriorSettings: pulls and corrections in [0, 1]");
    if (!(s.frame_rate > Scalar(0)) || s.steps_per_frame < 1 || s.steps_per_frame > 100 ||
        !(s.grasp_radius > Scalar(0)) || !(s.max_fit_error > Scalar(0)) ||
        !(s.max_writhe_change > Scalar(0)))
      throw std::invalid_argument(
          "abcm::sim::ClothPriorSettings: need frame_rate > 0, 1 <= steps_per_frame <= 100, "
          "grasp_radius > 0, max_fit_error > 0, max_writhe_change > 0");
  }

  void check_model(const Garment<Scalar>& model) const {
    if (model.opening_count() != Index(mesh_.opening_loops.size()))
      throw std::invalid_argument("abcm::sim::ClothPrior: not the model it was fitted to");
  }

  static bool opening_held(const Garment<Scalar>& model, Index k) {
    const auto& bc = model.opening(k).component;
    for (Index i = 0; i < bc.size(); ++i)
      if (model.is_held(bc.first + i)) return true;
    return false;
  }

  Index nearest_front_vertex(const Vec3<Scalar>& h) const {
    Index best = 0;
    Scalar bd = std::numeric_limits<Scalar>::infinity();
    const auto& X = cloth_.front().positions();
    for (Index i = 0; i < mesh_.vertex_count(); ++i) {
      if (!mesh_.is_front[std::size_t(i)] || mesh_.is_seam[std::size_t(i)]) continue;
      const Scalar d = (X.col(i) - h).template head<2>().squaredNorm();
      if (d < bd) {
        bd = d;
        best = i;
      }
    }
    return best;
  }

  // Rest arc-length fraction of every rim vertex of every opening of mesh_.
  void compute_fractions() {
    fractions_.assign(mesh_.opening_loops.size(), {});
    for (std::size_t k = 0; k < mesh_.opening_loops.size(); ++k) {
      const auto& loop = mesh_.opening_loops[k];
      std::vector<Scalar> c(loop.size() + 1, Scalar(0));
      for (std::size_t i = 0; i < loop.size(); ++i)
        c[i + 1] = c[i] + (mesh_.rest.col(loop[(i + 1) % loop.size()]) - mesh_.rest.col(loop[i]))
                              .template head<2>()
                              .norm();
      for (std::size_t i = 0; i < loop.size(); ++i)
        fractions_[k].push_back(c[loop.size()] > Scalar(0) ? c[i] / c[loop.size()] : Scalar(0));
    }
  }

  // The template loop of opening k (uv of `mesh`) resampled to n points from fraction 0.
  static Points2<Scalar> template_loop(const GarmentMesh<Scalar>& mesh, std::size_t k, Index n) {
    const auto& loop = mesh.opening_loops[k];
    Points3<Scalar> p(3, Index(loop.size()));
    for (std::size_t i = 0; i < loop.size(); ++i)
      p.col(Index(i)) << mesh.uv(0, loop[i]), mesh.uv(1, loop[i]), Scalar(0);
    return resample_closed(p, n).template topRows<2>();
  }

  // True when the model's opening points spread along one line on the table (the smaller
  // principal spread under 10 % of the larger): the openings alone do not fix the map.
  static bool openings_on_a_line(const Garment<Scalar>& model) {
    Vec2<Scalar> mean = Vec2<Scalar>::Zero();
    Index n = 0;
    for (Index k = 0; k < model.opening_count(); ++k) {
      const auto P = model.opening_points(k);
      mean += P.template topRows<2>().rowwise().sum();
      n += P.cols();
    }
    mean /= Scalar(n);
    Eigen::Matrix<Scalar, 2, 2> C = Eigen::Matrix<Scalar, 2, 2>::Zero();
    for (Index k = 0; k < model.opening_count(); ++k) {
      const auto P = model.opening_points(k);
      for (Index i = 0; i < P.cols(); ++i) {
        const Vec2<Scalar> d = P.col(i).template head<2>() - mean;
        C += d * d.transpose();
      }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 2, 2>> es(C);
    return !(es.eigenvalues()[0] > Scalar(0.01) * es.eigenvalues()[1]);
  }

  // The model point of template point i of opening k (n points), and back: shift s < n,
  // model point (i + s) % n; s >= n, the model's points run the other way: (s - n - i) % n.
  Index model_index(std::size_t k, Index i, Index n) const {
    const Index s = shifts_[k];
    return s < n ? (i + s) % n : (((s - n - i) % n) + n) % n;
  }
  Index template_index(std::size_t k, Index m, Index n) const {
    const Index s = shifts_[k];
    return s < n ? (((m - s) % n) + n) % n : (((s - n - m) % n) + n) % n;
  }

  // Correspondences (template uv, model xy) under the current shifts_.
  void correspondences(const GarmentMesh<Scalar>& mesh, const Garment<Scalar>& model,
                       std::vector<Vec2<Scalar>>& a, std::vector<Vec2<Scalar>>& b) const {
    a.clear();
    b.clear();
    for (Index k = 0; k < model.opening_count(); ++k) {
      const auto P = model.opening_points(k);
      const Points2<Scalar> T = template_loop(mesh, std::size_t(k), P.cols());
      for (Index i = 0; i < P.cols(); ++i) {
        a.push_back(T.col(i));
        b.push_back(P.col(model_index(std::size_t(k), i, P.cols())).template head<2>());
      }
    }
    // the skeleton's centre, weighted as kCentreWeight points, when the openings lie on one
    // line (a flat cap's rim): it tells the side on which the garment lies
    if (use_centre_)
      for (int w = 0; w < kCentreWeight; ++w) {
        a.push_back(template_centre_);
        b.push_back(model_centre_);
      }
  }
  static constexpr int kCentreWeight = 8;

  // Least-squares affine map b = M a + t over the correspondences under shifts_; returns
  // the sum of squared residuals.
  Scalar fit_affine(const GarmentMesh<Scalar>& mesh, const Garment<Scalar>& model,
                    Eigen::Matrix<Scalar, 2, 2>& M, Vec2<Scalar>& t) const {
    std::vector<Vec2<Scalar>> a, b;
    correspondences(mesh, model, a, b);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 3> X(Index(a.size()), 3);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 2> Y(Index(a.size()), 2);
    for (std::size_t i = 0; i < a.size(); ++i) {
      X.row(Index(i)) << a[i].x(), a[i].y(), Scalar(1);
      Y.row(Index(i)) = b[i].transpose();
    }
    const Eigen::Matrix<Scalar, 3, 2> sol = X.colPivHouseholderQr().solve(Y);
    M = sol.template topRows<2>().transpose();
    t = sol.row(2).transpose();
    return (X * sol - Y).squaredNorm() + layer_mismatch(mesh, model);
  }

  // Sum of squared differences of the template's panel heights (front above back) and the
  // model's point heights along the openings under shifts_, each opening about its mean: the
  // two layers of a flat opening coincide on the table, and only their heights tell a start
  // on the front layer from one on the back.
  Scalar layer_mismatch(const GarmentMesh<Scalar>& mesh, const Garment<Scalar>& model) const {
    Scalar sum = Scalar(0);
    for (Index k = 0; k < model.opening_count(); ++k) {
      const auto P = model.opening_points(k);
      const Index n = P.cols();
      const auto& loop = mesh.opening_loops[std::size_t(k)];
      Points3<Scalar> rest(3, Index(loop.size()));
      for (std::size_t i = 0; i < loop.size(); ++i)
        rest.col(Index(i)) = mesh.rest.col(loop[i]);
      const VecX<Scalar> zt = resample_closed(rest, n).row(2).transpose();
      VecX<Scalar> d(n);
      for (Index i = 0; i < n; ++i)
        d[i] = zt[i] - P(2, model_index(std::size_t(k), i, n));
      sum += (d.array() - d.mean()).square().sum();
    }
    return sum;
  }

  // The stretch S of the least-squares affine map M = R S (polar decomposition) from the
  // template's openings to the model's. Each opening's start point (shifts_) is searched:
  // the shift whose map fits best and does not mirror, opening by opening, three rounds.
  Eigen::Matrix<Scalar, 2, 2> fit_stretch(const GarmentTemplate<Scalar>& nominal,
                                          const Garment<Scalar>& model) {
    const GarmentMesh<Scalar> mesh = make_garment_mesh(nominal, settings_.mesh);
    Eigen::Matrix<Scalar, 2, 2> M;
    Vec2<Scalar> t;
    for (int round = 0; round < 3; ++round)
      for (Index k = 0; k < model.opening_count(); ++k) {
        const Index n = model.opening(k).component.size();
        Scalar best = std::numeric_limits<Scalar>::infinity();
        int best_shift = shifts_[std::size_t(k)];
        for (Index s = 0; s < 2 * n; ++s) {  // both directions
          shifts_[std::size_t(k)] = int(s);
          const Scalar r = fit_affine(mesh, model, M, t);
          if (M.determinant() > Scalar(0) && r < best) {
            best = r;
            best_shift = int(s);
          }
        }
        shifts_[std::size_t(k)] = best_shift;
      }
    fit_affine(mesh, model, M, t);
    if (!M.allFinite() || !(M.determinant() > Scalar(0)))
      throw std::invalid_argument(
          "abcm::sim::ClothPrior: the template does not fit the model "
          "(mirrored or degenerate openings)");
    Eigen::JacobiSVD<Eigen::Matrix<Scalar, 2, 2>> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix<Scalar, 2, 2> V = svd.matrixV();
    return V * svd.singularValues().asDiagonal() * V.transpose();
  }

  // The rigid pose of `mesh` (uv) on the model's openings (Kabsch on the plane), its mean
  // distance.
  Rigid2 fit_pose(const GarmentMesh<Scalar>& mesh, const Garment<Scalar>& model) {
    std::vector<Vec2<Scalar>> a, b;
    correspondences(mesh, model, a, b);
    Rigid2 r;
    for (std::size_t i = 0; i < a.size(); ++i) {
      r.ca += a[i] / Scalar(a.size());
      r.cb += b[i] / Scalar(b.size());
    }
    Eigen::Matrix<Scalar, 2, 2> H = Eigen::Matrix<Scalar, 2, 2>::Zero();
    for (std::size_t i = 0; i < a.size(); ++i)
      H += (a[i] - r.ca) * (b[i] - r.cb).transpose();
    Eigen::JacobiSVD<Eigen::Matrix<Scalar, 2, 2>> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix<Scalar, 2, 2> V = svd.matrixV();
    r.R = V * svd.matrixU().transpose();
    if (r.R.determinant() < Scalar(0)) {
      V.col(1) *= Scalar(-1);
      r.R = V * svd.matrixU().transpose();
    }
    Scalar sum = Scalar(0);
    for (std::size_t i = 0; i < a.size(); ++i)
      sum += (r.apply(a[i]) - b[i]).norm();
    r.error = a.empty() ? std::numeric_limits<Scalar>::infinity() : sum / Scalar(a.size());
    return r;
  }

  ClothPriorSettings<Scalar> settings_;
  GarmentMesh<Scalar> mesh_;
  std::vector<Cloth<Scalar>> cloth_;  // one; a vector: Cloth has no default constructor
  std::vector<std::vector<Scalar>> fractions_;
  std::vector<int> shifts_;         // start and direction of each opening: model_index()
  mutable Points3<Scalar> backup_;  // pull(): an opening before its pull
  Vec2<Scalar> template_centre_ = Vec2<Scalar>::Zero(), model_centre_ = Vec2<Scalar>::Zero();
  bool use_centre_ = false;
  Vec3<Scalar> hand_ = Vec3<Scalar>::Zero();
  Eigen::Matrix<Scalar, 3, 3> grasp_rotation_ = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Scalar fit_error_ = std::numeric_limits<Scalar>::infinity();
  bool started_ = false, holding_ = false;
};

}  // namespace abcm::sim
