// SPDX-License-Identifier: BSD-3-Clause
/// @file hand.hpp
/// @brief A hand trajectory (keyframes) and the hand/arm occluder mesh.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <vector>

#include "../core/config.hpp"

namespace abcm::sim {

/// @brief One keyframe of a hand trajectory: time, position (table frame) and yaw about z.
template <class Scalar>
struct HandKeyframe {
  Scalar time = Scalar(0);                       ///< seconds
  Vec3<Scalar> position = Vec3<Scalar>::Zero();  ///< grasp point, table frame, metres
  Scalar yaw = Scalar(0);                        ///< rotation about the table normal, radians
};

/// @brief Piecewise smooth (smoothstep-eased) interpolation between keyframes; constant
/// before the first and after the last one.
template <class Scalar>
struct HandTrajectory {
  std::vector<HandKeyframe<Scalar>> keys;  ///< keyframes in increasing time

  /// The keyframe at time `t` (interpolated).
  HandKeyframe<Scalar> at(Scalar t) const {
    if (keys.empty()) return {};
    if (t <= keys.front().time) return keys.front();
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      const auto& a = keys[i];
      const auto& b = keys[i + 1];
      if (t <= b.time) {
        const Scalar span = b.time - a.time;
        Scalar s = span > Scalar(0) ? (t - a.time) / span : Scalar(1);
        s = s * s * (Scalar(3) - Scalar(2) * s);
        return {t, a.position + s * (b.position - a.position), a.yaw + s * (b.yaw - a.yaw)};
      }
    }
    return keys.back();
  }
};

/// @brief Triangle mesh of a hand (a flattened ball) and forearm (a cylinder) for rendering.
template <class Scalar>
struct ArmMesh {
  Points3<Scalar> vertices;                     ///< 3 x V, table frame
  std::vector<std::array<Index, 3>> triangles;  ///< index triples
};

/// @brief Builds the arm occluder: a hand ball of radius `hand_radius` centred
/// `hand_radius` above `grasp` and a forearm of radius `arm_radius` towards `shoulder`.
template <class Scalar>
ArmMesh<Scalar> make_arm_mesh(const Vec3<Scalar>& grasp, const Vec3<Scalar>& shoulder,
                              Scalar hand_radius = Scalar(0.045),
                              Scalar arm_radius = Scalar(0.035)) {
  ArmMesh<Scalar> m;
  const int around = 12, rings = 7, along = 8;
  const Vec3<Scalar> c = grasp + Vec3<Scalar>(Scalar(0), Scalar(0), hand_radius);
  std::vector<Vec3<Scalar>> v;
  // hand: UV sphere, slightly flattened vertically
  v.push_back(c + Vec3<Scalar>(Scalar(0), Scalar(0), Scalar(0.8) * hand_radius));
  for (int r = 1; r < rings; ++r) {
    const Scalar th = Scalar(EIGEN_PI) * Scalar(r) / Scalar(rings);
    for (int a = 0; a < around; ++a) {
      const Scalar ph = Scalar(2 * EIGEN_PI) * Scalar(a) / Scalar(around);
      v.push_back(c + hand_radius * Vec3<Scalar>(std::sin(th) * std::cos(ph) * Scalar(1.2),
                                                 std::sin(th) * std::sin(ph),
                                                 Scalar(0.8) * std::cos(th)));
    }
  }
  v.push_back(c - Vec3<Scalar>(Scalar(0), Scalar(0), Scalar(0.8) * hand_radius));
  auto ring_idx = [&](int r, int a) { return Index(1 + (r - 1) * around + (a % around)); };
  for (int a = 0; a < around; ++a)
    m.triangles.push_back({0, ring_idx(1, a), ring_idx(1, a + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int a = 0; a < around; ++a) {
      m.triangles.push_back({ring_idx(r, a), ring_idx(r + 1, a), ring_idx(r + 1, a + 1)});
      m.triangles.push_back({ring_idx(r, a), ring_idx(r + 1, a + 1), ring_idx(r, a + 1)});
    }
  const Index bottom = Index(v.size() - 1);
  for (int a = 0; a < around; ++a)
    m.triangles.push_back({bottom, ring_idx(rings - 1, a + 1), ring_idx(rings - 1, a)});
  // forearm: cylinder from the hand centre to the shoulder, subdivided along its length
  const Vec3<Scalar> axis = shoulder - c;
  const Vec3<Scalar> dir = axis.normalized();
  Vec3<Scalar> e1 = dir.cross(Vec3<Scalar>::UnitZ());
  if (e1.squaredNorm() < Scalar(1e-8)) e1 = Vec3<Scalar>::UnitX();
  e1.normalize();
  const Vec3<Scalar> e2 = dir.cross(e1);
  const Index base = Index(v.size());
  for (int s = 0; s <= along; ++s)
    for (int a = 0; a < around; ++a) {
      const Scalar ph = Scalar(2 * EIGEN_PI) * Scalar(a) / Scalar(around);
      v.push_back(c + axis * (Scalar(s) / Scalar(along)) +
                  arm_radius * (std::cos(ph) * e1 + std::sin(ph) * e2));
    }
  for (int s = 0; s < along; ++s)
    for (int a = 0; a < around; ++a) {
      const Index i0 = base + s * around + a, i1 = base + s * around + (a + 1) % around;
      const Index j0 = i0 + around, j1 = i1 + around;
      m.triangles.push_back({i0, i1, j1});
      m.triangles.push_back({i0, j1, j0});
    }
  m.vertices.resize(3, Index(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    m.vertices.col(Index(i)) = v[i];
  return m;
}

}  // namespace abcm::sim
