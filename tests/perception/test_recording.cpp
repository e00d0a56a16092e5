// SPDX-License-Identifier: BSD-3-Clause
// Recorded data, same result: an `abcm sim` recording tracked with `abcm track --clouds`
// (camera.json, hand masks, model from the ground truth) reproduces the simulated run; both
// commands simulate the same world; the table plane estimated from a simulated frame and from
// the real Kinect recording.
#include <abcm/io/pcd.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "../../examples/cli/sim_recording.hpp"
#include "../../examples/cli/track_recording.hpp"

namespace fs = std::filesystem;
namespace cli = abcm::cli;

namespace {
// A fresh temporary folder for one test.
std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("abcm_test_recording_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

double angle_deg(const abcm::Vec3<double>& a, const abcm::Vec3<double>& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / EIGEN_PI;
}
}  // namespace

TEST_CASE("table plane: RANSAC on a simulated frame finds the true table", "[perception][plane]") {
  for (const char* camera : {"overhead", "oblique"}) {
    cli::TrackOptions opt;
    opt.scenario = "dress";
    opt.camera = camera;
    abcm::sim::Scenario<double> s(opt.category, opt.scenario, 2, cli::scenario_options(opt));
    const auto f = s.render();
    const auto fit = abcm::robust_plane_fit(f.cloud.xyz);
    REQUIRE(fit.found);
    const Eigen::Vector4d truth = s.camera().table_plane_in_camera();
    INFO(camera << ": normal " << fit.plane.normal.transpose() << ", inliers " << fit.inliers
                << " of " << fit.points);
    CHECK(angle_deg(fit.plane.normal, truth.head<3>()) < 0.5);
    CHECK(fit.plane.normal.dot(truth.head<3>()) > 0);  // towards the camera, as the truth's
    CHECK(std::abs(truth.head<3>().dot(fit.plane.point) + truth(3)) < 0.003);
    CHECK(fit.inliers > fit.points / 2);
  }
}

TEST_CASE("table plane: RANSAC on the real Kinect recording", "[perception][plane][data]") {
  std::string dir = ABCM_TEST_DATA_DIR;
  if (const char* env = std::getenv("ABCM_DATA_DIR")) dir = env;
  const std::string path = dir + "/kinect/grabber_frame_0.pcd";
  if (!fs::exists(path)) {
    WARN("real data not found, skipped: " << path << " (set ABCM_DATA_DIR)");
    return;
  }
  const auto cloud = abcm::io::read_pcd<double>(path);
  const auto fit = abcm::robust_plane_fit(cloud.xyz);
  REQUIRE(fit.found);
  // the documented view (sim::Camera::kinect_oblique): table 0.71 m from the sensor, its
  // normal 44 degrees from the optical axis
  const double distance = std::abs(fit.plane.normal.dot(fit.plane.point));
  const double tilt = angle_deg(fit.plane.normal, abcm::Vec3<double>::UnitZ());
  INFO("distance " << distance << " m, tilt " << tilt << " deg, inliers " << fit.inliers << " of "
                   << fit.points << ", rms " << fit.plane.rms_distance);
  CHECK(distance == Approx(0.71).margin(0.03));
  CHECK(tilt == Approx(44).margin(3));
  CHECK(fit.inliers > fit.points / 3);
  CHECK(fit.plane.rms_distance < 0.006);
}

TEST_CASE("recorded data, same result: abcm sim + track --clouds reproduce abcm track",
          "[perception][recording]") {
  cli::TrackOptions opt;
  opt.scenario = "dress";
  opt.seed = 5;
  opt.frames = 24;
  opt.show_hand = true;  // the recording has the hand in it, and its mask
  const std::string dir = temp_dir("dress");
  cli::write_sim_recording(opt, opt.frames + 1, dir);
  REQUIRE(fs::exists(dir + "/frame_0003/mask.png"));

  std::vector<cli::FrameMetrics> simulated;
  std::vector<abcm::sim::FrameTruth<double>> truths;
  const auto sum =
      cli::run_tracking(opt, simulated,
                        [&](const cli::FrameMetrics&, const abcm::Garment<double>&,
                            const abcm::sim::FrameTruth<double>& t) { truths.push_back(t); });

  // the same world: the recording's ground truth is the simulated run's, frame by frame
  const auto recorded_truth = abcm::sim::read_ground_truth<double>(dir + "/ground_truth.json");
  REQUIRE(recorded_truth.frames.size() == std::size_t(opt.frames + 1));
  for (const auto& t : truths) {
    const auto* r = recorded_truth.find(t.frame);
    REQUIRE(r != nullptr);
    for (std::size_t k = 0; k < t.openings.size(); ++k) {
      CHECK(r->openings[k].loop_table == t.openings[k].loop_table);
      CHECK(r->openings[k].opening_size == t.openings[k].opening_size);
    }
  }

  cli::RecordingOptions ro;
  ro.clouds = dir;
  ro.model = dir + "/ground_truth.json";
  ro.truth = dir;
  const auto rec = cli::run_recording(ro);
  REQUIRE(rec.evaluated);
  REQUIRE(rec.camera_from_file);
  REQUIRE(rec.metrics.size() == simulated.size());
  double worst = 0;
  for (std::size_t f = 0; f < simulated.size(); ++f) {
    CHECK(rec.metrics[f].frame == simulated[f].frame);
    for (std::size_t k = 0; k < simulated[f].openings.size(); ++k) {
      CHECK(rec.metrics[f].openings[k].s_true == Approx(simulated[f].openings[k].s_true));
      worst = std::max(
          worst, std::abs(rec.metrics[f].openings[k].error_mm - simulated[f].openings[k].error_mm));
    }
  }
  INFO("simulated " << sum.error_mean << " mm, recorded " << rec.summary.error_mean
                    << " mm, largest per-frame difference " << worst << " mm");
  // float PCD coordinates instead of doubles: the runs agree to well under a millimetre
  CHECK(worst < 0.5);
  CHECK(std::abs(rec.summary.error_mean - sum.error_mean) < 0.05 * sum.error_mean);
  CHECK(rec.summary.lost_openings == sum.lost_openings);
  CHECK(rec.output.at("frames").size() == std::size_t(opt.frames));
  // the exported loops are the evaluated ones
  const auto& f0 = rec.output.at("frames").at(0);
  CHECK(f0.at("frame").as_int() == 1);
  const Eigen::MatrixXd P =
      abcm::io::json_to_matrix<double>(f0.at("openings").at(0).at("points"), 3, -1);
  const auto* t1 = recorded_truth.find(1);
  CHECK(1000 * abcm::perception::boundary_error(P, t1->openings[0].loop_table) ==
        Approx(rec.metrics[0].openings[0].error_mm));

  // without camera.json (a folder of PCD files): the table plane is estimated, the model is
  // given in the camera frame (model.json) and the metrics come from the camera-frame truth
  const std::string flat = temp_dir("flat");
  for (int f = 0; f <= 8; ++f) {
    char name[64];
    std::snprintf(name, sizeof(name), "/frame_%04d", f);
    fs::copy_file(dir + name + "/cloud.pcd", flat + "/cloud" + std::string(name + 7) + ".pcd");
    fs::copy_file(dir + name + "/mask.png", flat + "/cloud" + std::string(name + 7) + "_mask.png");
  }
  const auto& t0 = recorded_truth.frames.front();
  const auto cam = abcm::sim::read_camera_json<double>(dir + "/camera.json");
  abcm::io::Json model = abcm::io::Json::object({{"category", "pants"}});
  abcm::io::Json openings = abcm::io::Json::array(), branches = abcm::io::Json::array();
  for (std::size_t k = 0; k < t0.openings.size(); ++k) {
    if (t0.openings[k].entry) model.set("entry", int(k));
    openings.push_back(
        abcm::io::Json::object({{"name", t0.openings[k].name},
                                {"points", abcm::io::matrix_to_json(t0.openings[k].loop_camera)}}));
    branches.push_back(abcm::io::matrix_to_json(cam.points_to_camera(t0.skeleton.branches[k])));
  }
  model.set("center", abcm::io::matrix_to_json(cam.to_camera(t0.skeleton.center)));
  model.set("openings", openings);
  model.set("branches", branches);
  abcm::io::write_json(flat + "/model.json", model);
  cli::RecordingOptions fo;
  fo.clouds = flat;
  fo.model = flat + "/model.json";
  fo.truth = dir;
  const auto est = cli::run_recording(fo);
  REQUIRE_FALSE(est.camera_from_file);
  REQUIRE(est.metrics.size() == 9);  // frames 0..8: a model file that is not the truth
  CHECK(angle_deg(est.table.normal, cam.table_plane_in_camera().head<3>()) < 0.5);
  // frame 0 is tracked too here, and the table plane is an estimate: from frame 1 on the
  // errors stay within 3 mm of the simulated run's (measured: 0.4 mm more at most)
  for (std::size_t f = 1; f < est.metrics.size(); ++f) {
    // the old --clouds found 0 edge pixels: no table, no near-table edges
    CHECK(est.output.at("frames").at(f).at("edge_pixels").as_number() > 300);
    for (std::size_t k = 0; k < est.metrics[f].openings.size(); ++k) {
      INFO("frame " << f << " opening " << k);
      CHECK(est.metrics[f].openings[k].error_mm < simulated[f - 1].openings[k].error_mm + 3.0);
    }
  }

  // bad input: a mask of the wrong size, a model that is not one
  abcm::io::write_png(flat + "/cloud0003_mask.png", abcm::io::Image8(10, 10, 1, 0));
  CHECK_THROWS_WITH(cli::run_recording(fo), Catch::Contains("cloud0003_mask.png"));
  abcm::io::write_json(flat + "/bad.json", abcm::io::Json::object({{"category", "pants"}}));
  fo.model = flat + "/bad.json";
  CHECK_THROWS_WITH(cli::run_recording(fo),
                    Catch::Contains("bad.json") && Catch::Contains("openings"));
  fs::remove_all(dir);
  fs::remove_all(flat);
}
