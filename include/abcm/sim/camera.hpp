// SPDX-License-Identifier: BSD-3-Clause
/// @file camera.hpp
/// @brief Pinhole camera with Kinect-v1-like intrinsics and a pose above the table.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "../core/config.hpp"

namespace abcm::sim {

/// @brief Pinhole intrinsics: \f$ u = f_x x/z + c_x \f$, \f$ v = f_y y/z + c_y \f$ (pixel
/// centres at integer coordinates), image `width` x `height`.
template <class Scalar>
struct Intrinsics {
  Scalar fx = Scalar(525);    ///< focal length in pixels, x
  Scalar fy = Scalar(525);    ///< focal length in pixels, y
  Scalar cx = Scalar(319.5);  ///< principal point, x
  Scalar cy = Scalar(239.5);  ///< principal point, y
  int width = 640;            ///< image width in pixels
  int height = 480;           ///< image height in pixels

  /// @brief Kinect v1 colour camera at 640 x 480 (fx = fy = 525, principal point at the
  /// image centre), the values commonly used for the registered depth of that sensor.
  static Intrinsics kinect_v1() { return Intrinsics{}; }
};

/// @brief A pinhole camera: intrinsics and the pose of the camera in the table frame.
///
/// Camera frame: x right, y down, z along the optical axis. Table frame: the table top is the
/// plane z = 0, z pointing up. `rotation` and `translation` map camera to table coordinates,
/// \f$ p_{table} = R\, p_{camera} + t \f$.
template <class Scalar>
struct Camera {
  Intrinsics<Scalar> intrinsics;  ///< pinhole model
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< R
  Vec3<Scalar> translation = Vec3<Scalar>::Zero();  ///< t: camera centre in the table frame

  /// @brief Camera at `eye` (table frame) looking at `target`, image "up" towards `up`.
  /// @throws std::invalid_argument when eye == target or the view is parallel to `up`.
  static Camera look_at(const Vec3<Scalar>& eye, const Vec3<Scalar>& target, const Vec3<Scalar>& up,
                        const Intrinsics<Scalar>& k = {}) {
    const Vec3<Scalar> f = target - eye;
    if (!(f.squaredNorm() > abcm::detail::tiny_squared_norm<Scalar>()))
      throw std::invalid_argument("abcm::sim::Camera::look_at: eye equals target");
    const Vec3<Scalar> z = f.normalized();
    Vec3<Scalar> x = (-up).cross(z);  // image right = down x forward (y down, z forward)
    if (!(x.squaredNorm() > Scalar(1e-12)))
      throw std::invalid_argument("abcm::sim::Camera::look_at: view direction parallel to up");
    x.normalize();
    const Vec3<Scalar> y = z.cross(x);
    Camera c;
    c.intrinsics = k;
    c.rotation.col(0) = x;
    c.rotation.col(1) = y;
    c.rotation.col(2) = z;
    c.translation = eye;
    return c;
  }

  /// @brief A Kinect looking down at the table obliquely, as a robot's head or a sensor on a
  /// stand does: 0.71 m above the table and 0.69 m in front of its centre, looking at the
  /// centre (44 degrees from vertical, 0.99 m away). This is the view of the real recording
  /// `../shared/data/kinect/grabber_frame_0.pcd` (table plane 0.71 m from the sensor, its
  /// normal 44 degrees from the optical axis). A garment hanging from a grasp shows its
  /// openings from the side, where the near-overhead view sees only its top.
  static Camera kinect_oblique() {
    return look_at(Vec3<Scalar>(Scalar(0), Scalar(-0.69), Scalar(0.71)), Vec3<Scalar>::Zero(),
                   Vec3<Scalar>(Scalar(0), Scalar(1), Scalar(0)), Intrinsics<Scalar>::kinect_v1());
  }

  /// @brief The default simulated Kinect: 0.9 m above the table, 0.33 m in front of the
  /// table centre, looking at the centre (about 20 degrees from vertical).
  static Camera kinect_above_table() {
    return look_at(Vec3<Scalar>(Scalar(0), Scalar(-0.33), Scalar(0.9)), Vec3<Scalar>::Zero(),
                   Vec3<Scalar>(Scalar(0), Scalar(1), Scalar(0)), Intrinsics<Scalar>::kinect_v1());
  }

  /// Table-frame point to camera frame.
  Vec3<Scalar> to_camera(const Vec3<Scalar>& p_table) const {
    return rotation.transpose() * (p_table - translation);
  }
  /// Camera-frame point to table frame.
  Vec3<Scalar> to_table(const Vec3<Scalar>& p_camera) const {
    return rotation * p_camera + translation;
  }
  /// All columns of a 3 x N table-frame matrix to the camera frame.
  template <class Derived>
  Points3<Scalar> points_to_camera(const Eigen::MatrixBase<Derived>& p_table) const {
    return rotation.transpose() * (p_table.template cast<Scalar>().colwise() - translation);
  }
  /// @brief Projects a camera-frame point to pixel coordinates (u, v).
  /// Points with z <= 0 (behind the camera) give NaN pixels: callers check `z > 0` first.
  Eigen::Matrix<Scalar, 2, 1> project(const Vec3<Scalar>& p_camera) const {
    if (!(p_camera.z() > Scalar(0)))
      return Eigen::Matrix<Scalar, 2, 1>::Constant(std::numeric_limits<Scalar>::quiet_NaN());
    return {intrinsics.fx * p_camera.x() / p_camera.z() + intrinsics.cx,
            intrinsics.fy * p_camera.y() / p_camera.z() + intrinsics.cy};
  }
  /// Projects all columns of a 3 x N camera-frame matrix to a 2 x N matrix of pixels.
  template <class Derived>
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> project_all(
      const Eigen::MatrixBase<Derived>& p_camera) const {
    Eigen::Matrix<Scalar, 2, Eigen::Dynamic> uv(2, p_camera.cols());
    for (Index i = 0; i < p_camera.cols(); ++i)
      uv.col(i) = project(p_camera.col(i).template cast<Scalar>());
    return uv;
  }
  /// Back-projects pixel (u, v) at depth z (camera z, metres) to the camera frame.
  Vec3<Scalar> unproject(Scalar u, Scalar v, Scalar z) const {
    return {(u - intrinsics.cx) * z / intrinsics.fx, (v - intrinsics.cy) * z / intrinsics.fy, z};
  }
  /// Unit view ray direction (camera frame) through pixel (u, v).
  Vec3<Scalar> ray(Scalar u, Scalar v) const { return unproject(u, v, Scalar(1)).normalized(); }
  /// The table plane z = 0 in the camera frame as (n, d) with \f$ n^T p + d = 0 \f$, n towards
  /// the camera.
  Eigen::Matrix<Scalar, 4, 1> table_plane_in_camera() const {
    const Vec3<Scalar> n = rotation.transpose() * Vec3<Scalar>::UnitZ();
    const Vec3<Scalar> p = to_camera(Vec3<Scalar>(Vec3<Scalar>::Zero()));
    Eigen::Matrix<Scalar, 4, 1> plane;
    plane(0) = n.x();
    plane(1) = n.y();
    plane(2) = n.z();
    plane(3) = -n.dot(p);
    return plane;
  }
};

}  // namespace abcm::sim
