// SPDX-License-Identifier: BSD-3-Clause
/// @file tracker_node.hpp
/// @brief abcm_tracker_node (docs/ros.md): tracks a garment's openings in an organized
/// sensor_msgs/PointCloud2 with abcm::perception::Tracker, initialised from a model file,
/// with grasps from tf, and publishes the openings and skeleton (MarkerArray) and each
/// opening's state (markers.hpp).
///
/// The model, its parameters and the tracker settings are those of `abcm track --clouds DIR
/// --model MODEL` (examples/cli/track_recording.hpp): the same cloud gives the same openings.
#pragma once

#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <abcm/adapters/ros.hpp>
#include <abcm/core/geometry/writhe.hpp>
#include <abcm/perception.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "../cli/track_recording.hpp"
#include "markers.hpp"

namespace abcm::ros_node {

/// The node's parameters (private namespace, `~name`; docs/ros.md "Parameters").
struct NodeParameters {
  std::string model;                   ///< `~model`: model file (read_model_file())
  std::string fixed_frame = "table";   ///< `~fixed_frame`: table frame, z = 0 the table top
  std::string config = "constrained";  ///< `~config`: model configuration (garment_parameters())
  int points = 32;                     ///< `~points`: points per opening
  bool use_mask = false;               ///< `~use_mask`: subscribe `mask`, synchronised by stamp
  /// `~input`: "points" (an organized PointCloud2) or "depth" (a depth Image with the
  /// CameraInfo: 16UC1 / mono16 millimetres, 32FC1 / 64FC1 metres)
  std::string input = "points";
  /// `~skip_frames`: clouds not tracked at the start (the model describes the last of them);
  /// -1: the frames up to a ground-truth model's frame (abcm sim's ground_truth.json), else 0
  int skip_frames = -1;
  std::vector<std::string> grasp_frames;  ///< `~grasp_frames`: tf frame of grasp 0, 1, ...
  double grasp_wait = 0.0;      ///< `~grasp_wait`: s to wait for a grasp frame at a cloud's stamp
  double grasp_radius = 0.015;  ///< `~grasp_radius`: GraspSettings::radius, m
  double grasp_carry = 0.0;     ///< `~grasp_carry`: GraspSettings::carry_length, m
  int lost_frames = 15;         ///< `~lost_frames`: frames without edges before "lost"
  int threads = 2;              ///< `~threads`: edge detection threads
  double tf_timeout = 2.0;      ///< `~tf_timeout`: s to wait for the camera's pose
};

/// @brief Reads the parameters from the private node handle `pnh`.
/// @throws std::invalid_argument for a missing model or values out of range.
inline NodeParameters read_parameters(const ros::NodeHandle& pnh) {
  NodeParameters p;
  // each parameter keeps its default when not set
  const auto get = [&pnh](const char* name, auto& value) { pnh.param(name, value, value); };
  get("model", p.model);
  get("fixed_frame", p.fixed_frame);
  get("config", p.config);
  get("points", p.points);
  get("use_mask", p.use_mask);
  get("input", p.input);
  get("skip_frames", p.skip_frames);
  get("grasp_frames", p.grasp_frames);
  get("grasp_wait", p.grasp_wait);
  get("grasp_radius", p.grasp_radius);
  get("grasp_carry", p.grasp_carry);
  get("lost_frames", p.lost_frames);
  get("threads", p.threads);
  get("tf_timeout", p.tf_timeout);
  if (p.model.empty()) throw std::invalid_argument("~model (a model file) is required");
  if (p.input != "points" && p.input != "depth")
    throw std::invalid_argument("~input must be points or depth, not '" + p.input + "'");
  if (p.points < 3) throw std::invalid_argument("~points must be >= 3");
  if (p.skip_frames < -1) throw std::invalid_argument("~skip_frames must be >= -1");
  if (p.lost_frames < 1 || p.threads < 1)
    throw std::invalid_argument("~lost_frames and ~threads must be >= 1");
  if (!(p.grasp_wait >= 0) || !(p.grasp_radius > 0) || !(p.grasp_carry >= 0) ||
      !(p.tf_timeout >= 0))
    throw std::invalid_argument(
        "~grasp_wait, ~grasp_carry, ~tf_timeout must be >= 0, ~grasp_radius > 0");
  cli::garment_parameters(p.config);  // validates the name
  return p;
}

/// The rotation and translation of a transform: x_parent = R x_child + t.
inline RigidMotion<double> rigid_motion(const geometry_msgs::Transform& t) {
  const Eigen::Quaterniond q(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
  return {q.normalized().toRotationMatrix(),
          Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z)};
}

/// Whether the cloud's x field is FLOAT64 (else it is read as FLOAT32, the drivers' type).
inline bool double_fields(const sensor_msgs::PointCloud2& cloud) {
  for (const auto& f : cloud.fields)
    if (f.name == "x") return f.datatype == sensor_msgs::PointField::FLOAT64;
  return false;
}

/// @brief The tracker node: subscribes `points` (organized PointCloud2, FLOAT32 or FLOAT64
/// x, y, z) or, with `~input` "depth", `depth` (a depth Image), `camera_info` and, with
/// `~use_mask`, `mask` (mono8, non-zero = another object);
/// publishes `~openings` (MarkerArray) and `~state` (PointCloud2, one point per opening).
class TrackerNode {
 public:
  /// @brief Reads the parameters and the model file, subscribes and advertises.
  /// @throws std::invalid_argument, io::IoError for bad parameters or a bad model file.
  TrackerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : p_(read_parameters(pnh)), model_(cli::read_model_file(p_.model)), listener_(tf_) {
    skip_ = p_.skip_frames >= 0 ? p_.skip_frames : model_.truth_frame + 1;
    markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("openings", 2);
    state_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("state", 2);
    info_sub_ = nh.subscribe("camera_info", 2, &TrackerNode::on_camera_info, this);
    const bool depth = p_.input == "depth";
    if (p_.use_mask) {
      mask_filter_.subscribe(nh, "mask", 2);
      if (depth) {
        depth_filter_.subscribe(nh, "depth", 2);
        depth_sync_ = std::make_unique<DepthSync>(depth_filter_, mask_filter_, 10);
        depth_sync_->registerCallback(&TrackerNode::on_frame_mask<sensor_msgs::Image>, this);
      } else {
        cloud_filter_.subscribe(nh, "points", 2);
        cloud_sync_ = std::make_unique<CloudSync>(cloud_filter_, mask_filter_, 10);
        cloud_sync_->registerCallback(&TrackerNode::on_frame_mask<sensor_msgs::PointCloud2>, this);
      }
    } else if (depth) {
      frame_sub_ = nh.subscribe("depth", 2, &TrackerNode::on_frame<sensor_msgs::Image>, this);
    } else {
      frame_sub_ =
          nh.subscribe("points", 2, &TrackerNode::on_frame<sensor_msgs::PointCloud2>, this);
    }
    pnh_ = pnh;
    ROS_INFO("abcm_tracker_node: model %s (%zu openings), fixed frame %s, %s, skipping %d frames",
             p_.model.c_str(), model_.geometry.openings.size(), p_.fixed_frame.c_str(),
             p_.use_mask ? "with mask" : "no mask", skip_);
  }

  /// Clouds tracked so far.
  long tracked() const { return tracked_; }

 private:
  using CloudSync = message_filters::TimeSynchronizer<sensor_msgs::PointCloud2, sensor_msgs::Image>;
  using DepthSync = message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::Image>;

  void on_camera_info(const sensor_msgs::CameraInfoConstPtr& info) {
    if (!info_) info_ = *info;
  }
  template <class Msg>
  void on_frame(const boost::shared_ptr<const Msg>& frame) {
    track(*frame, nullptr);
  }
  template <class Msg>
  void on_frame_mask(const boost::shared_ptr<const Msg>& frame,
                     const sensor_msgs::ImageConstPtr& mask) {
    track(*frame, mask.get());
  }

  // One tracking step with a cloud (FLOAT64 or FLOAT32 fields) or a depth image (by encoding).
  const perception::FrameDiagnostics<double>& track_frame(const sensor_msgs::PointCloud2& cloud,
                                                          const std::uint8_t* foreign) {
    if (double_fields(cloud))
      return tracker_->track(*garment_, adapters::organized_cloud<double>(cloud), foreign);
    return tracker_->track(*garment_, adapters::organized_cloud<float>(cloud), foreign);
  }
  const perception::FrameDiagnostics<double>& track_frame(const sensor_msgs::Image& depth,
                                                          const std::uint8_t* foreign) {
    if (depth.encoding == "32FC1")
      return tracker_->track(*garment_, adapters::depth_cloud<double, float>(depth, *info_),
                             foreign);
    if (depth.encoding == "64FC1")
      return tracker_->track(*garment_, adapters::depth_cloud<double, double>(depth, *info_),
                             foreign);
    return tracker_->track(*garment_, adapters::depth_cloud<double, std::uint16_t>(depth, *info_),
                           foreign);  // 16UC1, mono16; any other encoding is refused there
  }

  // The first cloud with a camera info: the camera's pose from tf, the model in the fixed
  // frame, the tracker (track_recording.hpp's settings for a camera of known pose).
  template <class Msg>
  bool start(const Msg& cloud) {
    if (!info_) {
      ROS_WARN_THROTTLE(2, "abcm_tracker_node: no camera_info yet, cloud dropped");
      return false;
    }
    geometry_msgs::TransformStamped T;
    try {
      T = tf_.lookupTransform(p_.fixed_frame, cloud.header.frame_id, ros::Time(0),
                              ros::Duration(p_.tf_timeout));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(2, "abcm_tracker_node: no pose of %s in %s yet (%s), cloud dropped",
                        cloud.header.frame_id.c_str(), p_.fixed_frame.c_str(), e.what());
      return false;
    }
    const RigidMotion<double> pose = rigid_motion(T.transform);
    sim::Camera<double> cam;
    const auto K = adapters::intrinsics<double>(*info_);
    cam.intrinsics = {K.fx, K.fy, K.cx, K.cy, int(cloud.width), int(cloud.height)};
    cam.rotation = pose.rotation;
    cam.translation = pose.translation;
    const GarmentGeometry<double> geometry =
        model_.table_frame ? model_.geometry
                           : cli::transformed(model_.geometry, cam.rotation, cam.translation);
    garment_.emplace(
        cli::garment_from_geometry(geometry, cli::garment_parameters(p_.config), p_.points));
    auto settings = cli::tracker_settings(cam);
    settings.edges.threads = p_.threads;
    tracker_.emplace(settings);
    // the fixed frame is the table's (z up): a gripper takes the cloth from above and
    // pinches the layer facing it, as in abcm track --grasp known
    grasp_settings_ = cli::grasp_from_above();
    grasp_settings_.radius = p_.grasp_radius;
    grasp_settings_.carry_length = p_.grasp_carry;
    std::vector<std::string> names;
    for (const auto& o : garment_->openings())
      names.push_back(o.name);
    pnh_.setParam("opening_names", names);
    init_garment_markers(markers_, names, p_.fixed_frame, 1.0f, 0.45f, 0.0f);
    init_state(state_, names.size(), p_.fixed_frame);
    ROS_INFO("abcm_tracker_node: camera %s at (%.3f, %.3f, %.3f) in %s, %u x %u; tracking",
             cloud.header.frame_id.c_str(), cam.translation.x(), cam.translation.y(),
             cam.translation.z(), p_.fixed_frame.c_str(), cloud.width, cloud.height);
    return true;
  }

  // Grasp g follows tf frame grasp_frames[g] while tf has it at the cloud's stamp.
  void follow_grasps(const ros::Time& stamp) {
    for (std::size_t g = 0; g < p_.grasp_frames.size(); ++g) {
      const int id = int(g);
      std::optional<RigidMotion<double>> pose;
      try {
        if (tf_.canTransform(p_.fixed_frame, p_.grasp_frames[g], stamp,
                             ros::Duration(p_.grasp_wait)))
          pose = rigid_motion(
              tf_.lookupTransform(p_.fixed_frame, p_.grasp_frames[g], stamp).transform);
      } catch (const tf2::TransformException&) {
      }
      if (!pose) {
        if (garment_->holds(id)) garment_->release(id);
        continue;
      }
      if (!garment_->holds(id)) garment_->grasp_near(id, pose->translation, *pose, grasp_settings_);
      if (garment_->holds(id)) garment_->set_grasp_pose(id, *pose);
    }
  }

  template <class Msg>
  void track(const Msg& cloud, const sensor_msgs::Image* mask) {
    try {
      if (!tracker_ && !start(cloud)) return;
      if (received_++ < skip_) return;
      const std::uint8_t* foreign = nullptr;
      if (mask) {
        if (mask->encoding != "mono8" || mask->width != cloud.width ||
            mask->height != cloud.height || mask->step != mask->width ||
            mask->data.size() < std::size_t(mask->step) * mask->height)
          throw std::invalid_argument("mask: mono8 of the cloud's size without row padding");
        foreign = mask->data.data();
      }
      follow_grasps(cloud.header.stamp);
      const auto& d = track_frame(cloud, foreign);
      publish(cloud.header.stamp, d);
      ++tracked_;
      ROS_DEBUG("abcm_tracker_node: frame %ld, %.2f ms", tracked_, d.ms_total);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(2, "abcm_tracker_node: frame dropped: %s", e.what());
    }
  }

  void publish(const ros::Time& stamp, const perception::FrameDiagnostics<double>& d) {
    const Index n = garment_->opening_count();
    for (Index k = 0; k < n; ++k) {
      const auto P = garment_->opening_points(k);
      set_loop(markers_.markers[std::size_t(k)], P);
      const auto& od = d.openings[std::size_t(k)];
      OpeningState s;
      s.centre = garment_->opening_center(k);
      s.s = relative_opening_size(P);
      s.writhe = writhe(P);
      s.occluded = od.occluded;
      s.lost = od.frames_without_edges >= p_.lost_frames;
      s.edge_points = od.edge_points;
      set_state(state_, std::size_t(k), s);
    }
    const Skeleton& sk = garment_->skeleton();
    const auto& x = garment_->store().positions();
    set_skeleton(
        markers_.markers[std::size_t(n)], sk.branch_count(),
        [&](Index b) { return sk.path_size(b); },
        [&](Index b, Index k) { return x.col(sk.path_particle(b, k)); });
    for (auto& m : markers_.markers)
      m.header.stamp = stamp;
    state_.header.stamp = stamp;
    markers_pub_.publish(markers_);
    state_pub_.publish(state_);
  }

  NodeParameters p_;
  cli::ModelFile model_;
  int skip_ = 0;
  long received_ = 0, tracked_ = 0;
  ros::NodeHandle pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Subscriber info_sub_, frame_sub_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> cloud_filter_;
  message_filters::Subscriber<sensor_msgs::Image> depth_filter_, mask_filter_;
  std::unique_ptr<CloudSync> cloud_sync_;
  std::unique_ptr<DepthSync> depth_sync_;
  ros::Publisher markers_pub_, state_pub_;
  std::optional<sensor_msgs::CameraInfo> info_;
  std::optional<Garment<double>> garment_;
  std::optional<perception::Tracker<double>> tracker_;
  GraspSettings<double> grasp_settings_;
  visualization_msgs::MarkerArray markers_;
  sensor_msgs::PointCloud2 state_;
};

}  // namespace abcm::ros_node
