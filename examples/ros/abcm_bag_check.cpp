// SPDX-License-Identifier: BSD-3-Clause
/// @file abcm_bag_check.cpp
/// @brief abcm_bag_check: plays a bag of `abcm sim --rosbag` to a running abcm_tracker_node
/// and checks what it publishes against the bag's ground truth (docs/ros.md "Loopback test").
///
/// Lockstep (default): each frame's tf, CameraInfo and mask, then its depth image and cloud; the
/// next frame once the node's openings of this stamp arrived, so the node tracks every frame as
/// `abcm track` does, and frames / wall time is the node's rate (transport included). `--rate HZ`
/// plays at a fixed rate instead and counts the frames the node kept up with.
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>
#include <CLI/CLI.hpp>

#include <abcm/io/json.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "../cli/args.hpp"
#include "../cli/sim_rosbag.hpp"
#include "bag_check.hpp"

namespace {

using Clock = std::chrono::steady_clock;

/// The stamp of a node output: its markers' (all alike) or its header's.
ros::Time stamp_of(const visualization_msgs::MarkerArray& m) {
  return m.markers.empty() ? ros::Time() : m.markers.front().header.stamp;
}
ros::Time stamp_of(const sensor_msgs::PointCloud2& m) {
  return m.header.stamp;
}

/// A node's output messages of type M as they arrive, by stamp.
template <class M>
class Collector {
 public:
  using Ptr = boost::shared_ptr<const M>;
  void on_message(const Ptr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    received_[stamp_of(*m)] = {m, Clock::now()};
    changed_.notify_all();
  }
  /// Waits up to `timeout` for the message of `stamp`; null when it did not come.
  Ptr wait(const ros::Time& stamp, double timeout, Clock::time_point* when) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::duration<double>(timeout),
                      [&] { return received_.count(stamp) > 0 || !ros::ok(); });
    const auto it = received_.find(stamp);
    if (it == received_.end()) return nullptr;
    if (when) *when = it->second.second;
    return it->second.first;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<ros::Time, std::pair<Ptr, Clock::time_point>> received_;
};

/// The messages of one frame (one stamp) of the bag.
struct BagFrame {
  ros::Time stamp;
  sensor_msgs::PointCloud2ConstPtr cloud;
  sensor_msgs::CameraInfoConstPtr info;
  sensor_msgs::ImageConstPtr mask, depth;
  visualization_msgs::MarkerArrayConstPtr truth;
  tf2_msgs::TFMessageConstPtr tf, tf_static;
};

bool wait_until(double timeout, const std::function<bool()>& ok) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout);
  while (!ok()) {
    if (Clock::now() > end || !ros::ok()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

/// The options of abcm_bag_check.
struct BagCheckOptions {
  std::string bag_path, node = "/abcm_tracker", reference_path, out;
  int skip = 1;
  bool mask = false;
  double rate = 0, tolerance = 0.1, timeout = 20;
};

/// Declares the options on `app`.
void declare_options(CLI::App& app, BagCheckOptions& o) {
  abcm::cli::Options p(app);
  p.value("--bag", o.bag_path, "a bag of abcm sim --rosbag (topics of docs/ros.md; required)");
  p.value("--node", o.node, "the node whose ~openings are checked");
  p.value("--skip", o.skip,
          "the first N frames are not tracked by the node (1: the model is the bag's frame 0, "
          "as abcm sim's ground_truth.json)");
  p.flag("--mask", o.mask, true, "wait for the node's subscription to the mask too");
  p.value("--rate", o.rate, "play at HZ instead of lockstep (0: lockstep)");
  p.value("--reference", o.reference_path,
          "abcm track --out metrics.json of the same scenario and frames: the mean boundary "
          "error must agree within --tolerance-mm");
  p.value("--tolerance-mm", o.tolerance, "tolerance of the comparison with --reference (mm)");
  p.value("--timeout", o.timeout, "for the master, the node and each frame's openings (s)");
  p.value("--out", o.out, "per-frame errors and the summary as JSON");
}

int run(const BagCheckOptions& o) {
  const std::string &bag_path = o.bag_path, &node = o.node, &reference_path = o.reference_path;
  const std::string& out = o.out;
  const int skip = o.skip;
  const bool mask = o.mask;
  const double rate = o.rate, tolerance = o.tolerance, timeout = o.timeout;
  abcm::cli::require(!bag_path.empty(), "--bag is required");
  abcm::cli::require(skip >= 0 && rate >= 0 && tolerance >= 0 && timeout > 0,
                     "--skip, --rate, --tolerance-mm >= 0, --timeout > 0");
  std::optional<abcm::io::Json> reference;
  if (!reference_path.empty()) reference = abcm::io::read_json(reference_path);

  if (!wait_until(timeout, [] { return ros::master::check(); })) {
    std::fprintf(stderr, "abcm_bag_check: no ROS master at %s\n", ros::master::getURI().c_str());
    return 1;
  }
  const abcm::cli::BagNames names;
  ros::NodeHandle nh;
  ros::Publisher points = nh.advertise<sensor_msgs::PointCloud2>(names.points, 2);
  ros::Publisher info = nh.advertise<sensor_msgs::CameraInfo>(names.camera_info, 2, true);
  ros::Publisher mask_pub = nh.advertise<sensor_msgs::Image>(names.mask, 2);
  ros::Publisher depth_pub = nh.advertise<sensor_msgs::Image>(names.depth, 2);
  ros::Publisher tf = nh.advertise<tf2_msgs::TFMessage>("/tf", 10);
  ros::Publisher tf_static = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  Collector<visualization_msgs::MarkerArray> collector;
  Collector<sensor_msgs::PointCloud2> states;
  ros::Subscriber sub = nh.subscribe(
      node + "/openings", 10, &Collector<visualization_msgs::MarkerArray>::on_message, &collector);
  ros::Subscriber state_sub =
      nh.subscribe(node + "/state", 10, &Collector<sensor_msgs::PointCloud2>::on_message, &states);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  if (!wait_until(timeout, [&] {
        return (points.getNumSubscribers() > 0 || depth_pub.getNumSubscribers() > 0) &&
               sub.getNumPublishers() > 0 && state_sub.getNumPublishers() > 0 &&
               (!mask || mask_pub.getNumSubscribers() > 0);
      })) {
    std::fprintf(stderr, "abcm_bag_check: the node %s did not connect within %.0f s\n",
                 node.c_str(), timeout);
    return 1;
  }

  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  // the tracked frames played: bag index, stamp, truth, when the cloud was sent
  struct Played {
    int index;
    ros::Time stamp;
    visualization_msgs::MarkerArrayConstPtr truth;
    Clock::time_point sent;
  };
  std::vector<Played> played;
  int index = 0;
  bool stalled = false;
  auto play = [&](const BagFrame& f) {
    if (stalled) return;
    if (!f.cloud || !f.info || !f.truth)
      throw std::invalid_argument("bag frame " + std::to_string(index) +
                                  " lacks the cloud, camera info or truth");
    if (f.tf_static) tf_static.publish(*f.tf_static);
    if (f.tf) tf.publish(*f.tf);
    info.publish(*f.info);
    if (f.mask) mask_pub.publish(*f.mask);
    if (index == 0)  // latched tf_static and camera info reach the node before the first cloud
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const auto sent = Clock::now();
    if (f.depth) depth_pub.publish(*f.depth);  // for a node with ~input depth
    points.publish(*f.cloud);
    if (index < skip) {  // not tracked: give the node time to take it off its queue
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    } else {
      played.push_back({index, f.stamp, f.truth, sent});
      if (rate > 0)
        std::this_thread::sleep_until(
            played.front().sent + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(double(played.size()) / rate)));
      else if (!collector.wait(f.stamp, timeout, nullptr))
        stalled = true;  // the node did not answer: stop playing
    }
    ++index;
  };
  BagFrame frame;
  for (const rosbag::MessageInstance& m : view) {
    if (frame.cloud && m.getTime() != frame.stamp) {
      play(frame);
      frame = BagFrame();
    }
    frame.stamp = m.getTime();
    const std::string& topic = m.getTopic();
    if (topic == names.points)
      frame.cloud = m.instantiate<sensor_msgs::PointCloud2>();
    else if (topic == names.camera_info)
      frame.info = m.instantiate<sensor_msgs::CameraInfo>();
    else if (topic == names.depth)
      frame.depth = m.instantiate<sensor_msgs::Image>();
    else if (topic == names.mask)
      frame.mask = m.instantiate<sensor_msgs::Image>();
    else if (topic == names.truth)
      frame.truth = m.instantiate<visualization_msgs::MarkerArray>();
    else if (topic == "/tf")
      frame.tf = m.instantiate<tf2_msgs::TFMessage>();
    else if (topic == "/tf_static")
      frame.tf_static = m.instantiate<tf2_msgs::TFMessage>();
  }
  if (frame.cloud) play(frame);

  // what the node published for each played frame
  std::vector<abcm::ros_node::CheckedFrame> checked;
  int missing = 0;
  Clock::time_point last{};
  for (std::size_t i = 0; i < played.size(); ++i) {
    Clock::time_point got;
    const auto m = collector.wait(played[i].stamp, i + 1 == played.size() ? 2.0 : 0.0, &got);
    if (!m) {
      ++missing;
      continue;
    }
    auto c = abcm::ros_node::check_frame(*m, *played[i].truth, played[i].index);
    const auto st = states.wait(played[i].stamp, 1.0, nullptr);
    if (!st)
      throw std::invalid_argument("no state message for frame " + std::to_string(played[i].index));
    c.state_diff = abcm::ros_node::check_state(*st, *m);
    c.latency_ms = std::chrono::duration<double, std::milli>(got - played[i].sent).count();
    checked.push_back(c);
    last = std::max(last, got);
  }
  spinner.stop();
  if (played.empty()) throw std::invalid_argument("the bag has no frame after the skipped ones");
  const auto summary = abcm::ros_node::summarise_check(checked, reference ? &*reference : nullptr);
  // lockstep: wall time from the first tracked cloud sent to the last openings received (the
  // checker's reading of the bag between frames included); the latency (cloud sent ->
  // openings received: transport, tracking, publishing) bounds what the node could do alone
  const double seconds =
      checked.empty() ? 0 : std::chrono::duration<double>(last - played.front().sent).count();
  const double play_seconds =
      std::chrono::duration<double>(played.back().sent - played.front().sent).count();
  double latency = 0;
  for (const auto& c : checked)
    latency += c.latency_ms / double(checked.size());
  std::printf(
      "abcm_bag_check: %s, %zu frames played (%s), %zu tracked openings received, %d "
      "missing%s\n",
      bag_path.c_str(), played.size(), rate > 0 ? "fixed rate" : "lockstep", checked.size(),
      missing, stalled ? " (the node stopped answering)" : "");
  if (rate > 0)
    std::printf("played at %.1f frames/s (asked %.1f); ", (played.size() - 1) / play_seconds, rate);
  std::printf(
      "node: %.1f frames/s (%zu frames in %.3f s), latency %.2f ms mean (1000 / latency = "
      "%.1f frames/s)\n",
      seconds > 0 ? double(checked.size()) / seconds : 0.0, checked.size(), seconds, latency,
      latency > 0 ? 1000 / latency : 0.0);
  std::printf("boundary error %.3f mm mean, S error %.4f", summary.error_mean,
              summary.s_error_mean);
  bool ok = !stalled && (missing == 0 || rate > 0) && summary.state_diff < 1e-4;
  if (reference) {
    const double diff = std::abs(summary.error_mean - summary.reference_mean);
    std::printf(
        "; abcm track %.3f mm mean: difference %.4f mm (tolerance %.3f), largest "
        "opening-frame difference %.3f mm",
        summary.reference_mean, diff, tolerance, summary.max_frame_diff);
    // at a fixed rate the node may drop frames: other frames than abcm track's, not compared
    if (rate == 0) ok = ok && diff <= tolerance;
  }
  std::printf("\nstate: largest difference to the opening markers %.2g (S, writhe, centre in m)\n",
              summary.state_diff);
  if (!out.empty()) {
    using abcm::io::Json;
    Json frames = Json::array();
    for (const auto& c : checked) {
      Json ops = Json::array();
      for (std::size_t k = 0; k < c.names.size(); ++k)
        ops.push_back(Json::object({{"name", c.names[k]},
                                    {"boundary_error_mm", c.error_mm[k]},
                                    {"s", c.s[k]},
                                    {"s_true", c.s_true[k]}}));
      frames.push_back(
          Json::object({{"frame", c.frame}, {"latency_ms", c.latency_ms}, {"openings", ops}}));
    }
    Json sum = Json::object({{"frames_played", int(played.size())},
                             {"frames_received", int(checked.size())},
                             {"frames_per_second", seconds > 0 ? checked.size() / seconds : 0.0},
                             {"latency_ms_mean", latency},
                             {"boundary_error_mm_mean", summary.error_mean},
                             {"s_error_mean", summary.s_error_mean}});
    if (reference) sum.set("reference_boundary_error_mm_mean", summary.reference_mean);
    abcm::io::write_json(out,
                         Json::object({{"bag", bag_path}, {"frames", frames}, {"summary", sum}}));
  }
  if (!ok) std::fprintf(stderr, "abcm_bag_check: FAILED\n");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "abcm_bag_check", ros::init_options::AnonymousName);
  CLI::App app(
      "Plays an abcm sim --rosbag bag through a running abcm_tracker_node and checks "
      "its openings against the bag's ground truth.",
      "abcm_bag_check");
  app.get_formatter()->label("Usage", "usage");
  BagCheckOptions options;
  declare_options(app, options);
  try {
    app.parse(argc, argv);
    return run(options);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "abcm_bag_check: %s\n%s", e.what(), app.help().c_str());
    return 2;
  } catch (const abcm::cli::UsageError& e) {
    std::fprintf(stderr, "abcm_bag_check: %s\n%s", e.what(), app.help().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abcm_bag_check: %s\n", e.what());
    return 1;
  }
}
