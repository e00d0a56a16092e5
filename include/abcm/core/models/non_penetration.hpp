// SPDX-License-Identifier: BSD-3-Clause
/// @file non_penetration.hpp
/// @brief Continuous non-penetration of boundary components: no step (of vision, of a
/// solver sweep, of anything that moves the points) may carry one segment of a chain through
/// another, so a chain never passes through itself and its writhe never jumps by 2.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "../geometry/particle_store.hpp"
#include "../geometry/segment.hpp"
#include "../geometry/writhe.hpp"
#include "../solver/solver.hpp"
#include "boundary_component.hpp"

namespace abcm {

/// @brief Settings of NonPenetration.
template <class Scalar>
struct NonPenetrationSettings {
  /// Also keep segments of different chains from passing through each other (off: only the
  /// non-adjacent segments of each chain, what keeps its writhe continuous).
  bool between_chains = false;
  /// A step that would make two segments meet at time \f$ \tau \f$ of it is shortened to
  /// \f$ (1 - \f$ backoff \f$) \tau \f$ for their points, in (0, 1).
  Scalar backoff = Scalar(0.1);
  /// Rounds of shortening; crossings still found after them revert the involved points to
  /// where they were before the step (which always resolves: a motionless pair cannot cross).
  int limiting_rounds = 4;
  /// The way out for a chain that is already entangled (at initialisation, after a
  /// re-initialisation, or an earlier passage by pinned points): while \f$ |Wr| > \f$
  /// untangle_writhe before the step, a step that passes the chain through itself is allowed
  /// when it lowers \f$ |Wr| \f$ (a passage changes Wr by \f$ \pm 2 \f$: above 1, one toward
  /// 0 undoes a wrong one). 0 = never allowed.
  Scalar untangle_writhe = Scalar(1);
  /// Two segments meet when coplanar closer than this times the longer one
  /// (segments_cross_during_motion()).
  double tolerance = 1e-6;
};

/// @brief What NonPenetration did (one resolve(), or summed over one solve()).
struct NonPenetrationReport {
  int crossings = 0;       ///< segment pairs whose step would have crossed (first round)
  int limited_points = 0;  ///< points whose step was shortened or reverted
  int untangled = 0;       ///< chains allowed to pass through themselves to lower |Wr|
  int unresolved = 0;      ///< crossings that could not be prevented (every point pinned)
  /// Adds `o` to this.
  NonPenetrationReport& operator+=(const NonPenetrationReport& o) {
    crossings += o.crossings;
    limited_points += o.limited_points;
    untangled += o.untangled;
    unresolved += o.unresolved;
    return *this;
  }
};

/// @brief Continuous non-penetration for the closed chains (boundary components) of a
/// particle store.
///
/// resolve(before, x, w) looks at the motion of every segment from `before` to `x` as a
/// linear motion and finds every pair of segments that share no point and pass through each
/// other on the way (segments_cross_during_motion(), with a sort-and-sweep broad phase over
/// the segments' swept bounding boxes, so that only nearby pairs are tested). For each such
/// pair the steps of its four points are shortened to just before the contact, and the test
/// runs again, since a shortened step is a new motion; after `limiting_rounds` rounds the
/// points of the pairs still crossing go back to `before`. Pinned points (w = 0) keep their
/// motion. So when `before` has no strand passage, neither has the result.
///
/// solve(solver, store) applies it to everything that moves the points: to the motion since
/// the previous call (a vision step, a prediction, a user's edit), and to every Gauss-Seidel
/// sweep of the solve (Solver::solve() with an after-sweep step). Call reset() when the
/// state is replaced (re-initialisation). No allocation after the first call of a given size.
template <class Scalar>
class NonPenetration {
 public:
  NonPenetrationSettings<Scalar> settings;  ///< the settings

  NonPenetration() = default;
  /// Guards the chains `chains` (views into one store).
  explicit NonPenetration(const std::vector<BoundaryComponent>& chains,
                          const NonPenetrationSettings<Scalar>& s = {})
      : settings(s) {
    set_chains(chains);
  }

  /// Replaces the guarded chains (and forgets the reference state).
  void set_chains(const std::vector<BoundaryComponent>& chains) {
    chains_ = chains;
    segments_.clear();
    for (std::size_t c = 0; c < chains_.size(); ++c) {
      const BoundaryComponent& bc = chains_[c];
      if (bc.count < 2) continue;
      for (Index k = 0; k < bc.count; ++k)
        segments_.push_back({bc.particle(k), bc.particle(k + 1), int(c)});
    }
    boxes_.resize(segments_.size());
    order_.resize(segments_.size());
    chain_state_.assign(chains_.size(), 0);
    previous_.resize(3, 0);
  }
  /// The guarded chains.
  const std::vector<BoundaryComponent>& chains() const { return chains_; }

  /// Makes `x` the reference state of the next solve() (call after a re-initialisation).
  void reset(const Points3<Scalar>& x) { previous_ = x; }

  /// @brief Limits the motion from `before` to `x` (both 3 x M) so that no two guarded
  /// segments pass through each other on the way; `w` (M inverse masses) marks pinned points.
  NonPenetrationReport resolve(const Points3<Scalar>& before, Points3<Scalar>& x,
                               const VecX<Scalar>& w) {
    ABCM_ASSERT(before.cols() == x.cols() && w.size() == x.cols(),
                "abcm::NonPenetration::resolve: before, x and w must have one entry per particle");
    NonPenetrationReport report;
    if (segments_.empty()) return report;
    target_ = x;  // the unlimited motion
    alpha_.setOnes(x.cols());
    std::fill(chain_state_.begin(), chain_state_.end(), 0);
    for (int round = 0;; ++round) {
      find_crossings(before, x);
      if (round == 0) report.crossings = int(crossings_.size());
      if (crossings_.empty()) break;
      const bool revert = round >= settings.limiting_rounds;
      bool changed = false;
      for (const Crossing& cr : crossings_) {
        bool any = false;
        for (Index p : {cr.a->i, cr.a->j, cr.b->i, cr.b->j}) {
          if (!(w[p] > Scalar(0))) continue;
          const Scalar next =
              revert ? Scalar(0) : alpha_[p] * Scalar(cr.time) * (Scalar(1) - settings.backoff);
          if (next < alpha_[p]) {
            if (alpha_[p] == Scalar(1)) ++report.limited_points;
            alpha_[p] = next;
            changed = any = true;
          }
        }
        if (!any && revert) ++report.unresolved;
      }
      if (!changed) break;
      for (const Segment& s : segments_)
        for (Index p : {s.i, s.j})
          x.col(p) = before.col(p) + alpha_[p] * (target_.col(p) - before.col(p));
    }
    for (int st : chain_state_)
      report.untangled += st == 1 ? 1 : 0;
    return report;
  }

  /// @brief resolve() for the motion since the previous call (or reset()), then
  /// `solver.solve()` with resolve() after every sweep; the result is the next reference.
  /// last_report() tells what was limited.
  template <class SolverT>
  SolverStatistics<Scalar> solve(SolverT& solver, ParticleStore<Scalar>& store,
                                 const SolverSettings<Scalar>& solver_settings = {}) {
    Points3<Scalar>& x = store.positions();
    const VecX<Scalar>& w = store.inverse_masses();
    if (previous_.cols() != x.cols()) previous_ = x;  // no reference: nothing moved
    report_ = resolve(previous_, x, w);
    previous_ = x;  // start of the first sweep
    const SolverStatistics<Scalar> stats =
        solver.solve(x, w, solver_settings, [&](Points3<Scalar>& y) {
          report_ += resolve(previous_, y, w);
          previous_ = y;
        });
    return stats;
  }
  /// What the last solve() limited (summed over its steps).
  const NonPenetrationReport& last_report() const { return report_; }

 private:
  struct Segment {
    Index i, j;  // store indices of the end points
    int chain;   // index into chains_
  };
  struct Box {
    Scalar lo[3], hi[3];
  };
  struct Crossing {
    const Segment* a;
    const Segment* b;
    double time;
  };

  // Every pair of guarded segments crossing on the way from `before` to `x`, into crossings_.
  void find_crossings(const Points3<Scalar>& before, const Points3<Scalar>& x) {
    crossings_.clear();
    const std::size_t n = segments_.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Segment& s = segments_[k];
      Box& b = boxes_[k];
      for (int a = 0; a < 3; ++a) {
        const Scalar v[4] = {before(a, s.i), before(a, s.j), x(a, s.i), x(a, s.j)};
        b.lo[a] = std::min(std::min(v[0], v[1]), std::min(v[2], v[3]));
        b.hi[a] = std::max(std::max(v[0], v[1]), std::max(v[2], v[3]));
      }
      order_[k] = k;
    }
    std::sort(order_.begin(), order_.end(),
              [&](std::size_t l, std::size_t r) { return boxes_[l].lo[0] < boxes_[r].lo[0]; });
    for (std::size_t u = 0; u < n; ++u) {
      const Box& bu = boxes_[order_[u]];
      const Segment& su = segments_[order_[u]];
      for (std::size_t v = u + 1; v < n; ++v) {
        const Box& bv = boxes_[order_[v]];
        if (bv.lo[0] > bu.hi[0]) break;
        if (bv.lo[1] > bu.hi[1] || bu.lo[1] > bv.hi[1] || bv.lo[2] > bu.hi[2] ||
            bu.lo[2] > bv.hi[2])
          continue;
        const Segment& sv = segments_[order_[v]];
        if (su.i == sv.i || su.i == sv.j || su.j == sv.i || su.j == sv.j) continue;  // adjacent
        if (su.chain != sv.chain && !settings.between_chains) continue;
        if (static_point(before, x, su.i) && static_point(before, x, su.j) &&
            static_point(before, x, sv.i) && static_point(before, x, sv.j))
          continue;
        const SegmentCrossing c = segments_cross_during_motion<Scalar>(
            before.col(su.i), before.col(su.j), before.col(sv.i), before.col(sv.j), x.col(su.i),
            x.col(su.j), x.col(sv.i), x.col(sv.j), settings.tolerance);
        if (!c.crosses) continue;
        if (su.chain == sv.chain && may_untangle(su.chain, before)) continue;
        crossings_.push_back({&su, &sv, c.time});
      }
    }
  }

  static bool static_point(const Points3<Scalar>& before, const Points3<Scalar>& x, Index p) {
    return before(0, p) == x(0, p) && before(1, p) == x(1, p) && before(2, p) == x(2, p);
  }

  // The way out (see NonPenetrationSettings::untangle_writhe), decided once per resolve() on
  // the unlimited motion: 1 = chain c may pass through itself, 2 = it may not.
  bool may_untangle(int c, const Points3<Scalar>& before) {
    int& st = chain_state_[std::size_t(c)];
    if (st == 0) {
      st = 2;
      if (settings.untangle_writhe > Scalar(0)) {
        using std::abs;
        const BoundaryComponent& bc = chains_[std::size_t(c)];
        const Scalar wb = abs(writhe(before.middleCols(bc.first, bc.count)));
        if (wb > settings.untangle_writhe &&
            abs(writhe(target_.middleCols(bc.first, bc.count))) < wb)
          st = 1;
      }
    }
    return st == 1;
  }

  std::vector<BoundaryComponent> chains_;
  std::vector<Segment> segments_;
  std::vector<Box> boxes_;
  std::vector<std::size_t> order_;
  std::vector<Crossing> crossings_;
  std::vector<int> chain_state_;
  VecX<Scalar> alpha_;
  Points3<Scalar> target_, previous_;
  NonPenetrationReport report_;
};

}  // namespace abcm
