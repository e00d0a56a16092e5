// SPDX-License-Identifier: BSD-3-Clause
// A tracker that survives its sensor (issue 15, item 3): faults injected into simulated
// scenes (child pants lying still, or the first second of the dressing lift; initialised
// from the truth of frame 0 as `abcm track` does). For each fault: no exception, no
// non-finite model point, the fault reported in FrameDiagnostics::faults, and the boundary
// error back within 1 mm of the fault-free run's at most 5 frames after the data are good
// again (docs/reliability.md, "The tracker under sensor faults").
#include <abcm/perception.hpp>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>

#include "../../examples/cli/track_session.hpp"
#include "allocation_counter.hpp"
#include "synthetic.hpp"

namespace ap = abcm::perception;
namespace cli = abcm::cli;
namespace sim = abcm::sim;

namespace {

using Cloud = ap::OrganizedCloud<double>;
using Xyz = Eigen::Matrix<double, 3, Eigen::Dynamic>;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The simulated Kinect, bumped: turned 4 degrees about its x axis and moved 3 cm.
sim::Camera<double> bumped_camera() {
  auto c = sim::Camera<double>::kinect_above_table();
  c.rotation = c.rotation *
               Eigen::AngleAxisd(4 * EIGEN_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  c.translation += Eigen::Vector3d(0.03, 0.0, -0.03);
  return c;
}

// Pre-rendered frames 0..n-1 of a scenario (pants, seed 3, no hand): view 0, and the
// bumped camera's view of the same world when `bumped`.
struct Clip {
  std::vector<sim::Frame<double>> frames, bumped;
  sim::Camera<double> camera;
  // frame f of a run: the clip's frame f, or for a still scene its frames 1..n-1 in a loop
  const sim::Frame<double>& at(int f, bool loop) const {
    return frames[std::size_t(loop ? 1 + (f - 1) % int(frames.size() - 1) : f)];
  }
};

Clip render_clip(const std::string& scenario, int n, bool bumped) {
  cli::TrackOptions opt;
  opt.scenario = scenario;
  opt.seed = 3;
  opt.show_hand = false;
  auto so = cli::scenario_options(opt);
  if (bumped) so.extra_cameras.push_back(bumped_camera());
  sim::Scenario<double> s(opt.category, opt.scenario, opt.seed, so);
  Clip clip;
  clip.camera = s.camera();
  for (int f = 0; f < n; ++f) {
    if (f > 0) s.advance();
    clip.frames.push_back(s.render(0));
    if (bumped) clip.bumped.push_back(s.render(1));
  }
  return clip;
}
const Clip& flat_clip() {
  static const Clip c = render_clip("flat", 12, true);
  return c;
}
const Clip& dress_clip() {
  static const Clip c = render_clip("dress", 32, false);
  return c;
}

Cloud view(const Xyz& xyz, int w, int h) {
  return Cloud::from_packed(xyz, w, h);
}
Cloud view(const sim::Frame<double>& f) {
  return Cloud::from_packed(f.cloud.xyz, f.cloud.width, f.cloud.height);
}

// The cloud of `f` with the pixels `hide(u, v, p)` selects showing the table behind them (as
// if what was there had left the view).
Xyz with_table(const sim::Frame<double>& f, const sim::Camera<double>& cam,
               const std::function<bool(int, int, const Eigen::Vector3d&)>& hide) {
  Xyz xyz = f.cloud.xyz;
  const Eigen::Vector4d plane = cam.table_plane_in_camera();
  const auto& k = cam.intrinsics;
  for (int v = 0; v < int(f.cloud.height); ++v)
    for (int u = 0; u < int(f.cloud.width); ++u) {
      const Eigen::Index i = Eigen::Index(v) * f.cloud.width + u;
      if (!hide(u, v, xyz.col(i))) continue;
      const Eigen::Vector3d d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      xyz.col(i) = -plane(3) / plane.head<3>().dot(d) * d;
    }
  return xyz;
}

// The tracker and the model of one run (as `abcm track` sets them up).
struct Run {
  abcm::Garment<double> garment;
  ap::Tracker<double> tracker;
  Run(const Clip& clip, const ap::TrackerSettings<double>& s)
      : garment(cli::garment_from_truth(clip.frames[0].truth,
                                        cli::garment_parameters("constrained"), 32)),
        tracker(s) {}
  explicit Run(const Clip& clip) : Run(clip, cli::tracker_settings(clip.camera)) {}
  // mean boundary error over the openings (mm)
  double error(const sim::FrameTruth<double>& t) const {
    double e = 0;
    for (std::size_t k = 0; k < t.openings.size(); ++k)
      e += 1000 *
           ap::boundary_error(garment.opening_points(abcm::Index(k)), t.openings[k].loop_table);
    return e / double(t.openings.size());
  }
  double error(std::size_t k, const sim::FrameTruth<double>& t) const {
    return 1000 *
           ap::boundary_error(garment.opening_points(abcm::Index(k)), t.openings[k].loop_table);
  }
};

// What a faulty run saw and did, per frame (index = frame; frames not given keep defaults).
struct FaultRun {
  std::vector<double> error, baseline;
  std::vector<ap::FrameDiagnostics<double>> diag;
  int recovery = -1;  // frames after the fault until within 1 mm of the baseline (-1: never)
  double worst_during = 0;
};

// Injects a fault into frames [a, b) of a run of frames 1..n: `inject(f, run)` tracks frame f
// its own way and returns false when it gives the tracker no frame at all (a dropped frame);
// every other frame is the clip's. Every frame's number is given (set_frame_number). A
// fault-free run of the same frames is the baseline.
FaultRun run_fault(const Clip& clip, bool loop, int n, int a, int b,
                   const std::function<bool(int, Run&)>& inject,
                   const ap::TrackerSettings<double>* settings = nullptr) {
  const ap::TrackerSettings<double> s = settings ? *settings : cli::tracker_settings(clip.camera);
  Run run(clip, s), base(clip, cli::tracker_settings(clip.camera));
  FaultRun out;
  out.error.assign(std::size_t(n + 1), 0.0);
  out.baseline.assign(std::size_t(n + 1), 0.0);
  out.diag.resize(std::size_t(n + 1));
  for (int f = 1; f <= n; ++f) {
    const auto& frame = clip.at(f, loop);
    base.tracker.track(base.garment, view(frame));
    out.baseline[std::size_t(f)] = base.error(frame.truth);
    bool given = true;
    if (f >= a && f < b) {
      run.tracker.set_frame_number(f);
      given = inject(f, run);
    } else {
      run.tracker.set_frame_number(f);
      run.tracker.track(run.garment, view(frame));
    }
    REQUIRE(run.garment.store().positions().allFinite());
    out.error[std::size_t(f)] = run.error(frame.truth);
    if (given) out.diag[std::size_t(f)] = run.tracker.diagnostics();
    if (f >= a && f < b) out.worst_during = std::max(out.worst_during, out.error[std::size_t(f)]);
    if (f >= b && out.recovery < 0 &&
        out.error[std::size_t(f)] <= out.baseline[std::size_t(f)] + 1.0)
      out.recovery = f - b;
  }
  return out;
}

// run_fault() on the still scene with frames [a, b) replaced by the w x h cloud make(f).
FaultRun run_cloud_fault(const Clip& clip, int n, int a, int b, const std::function<Xyz(int)>& make,
                         int w, int h) {
  return run_fault(clip, true, n, a, b, [&](int f, Run& run) {
    const Xyz xyz = make(f);
    run.tracker.track(run.garment, view(xyz, w, h));
    return true;
  });
}

// Every frame in [a, b) of `r` reports (at least) the bits `faults` and used `cameras` cameras.
void check_reported(const FaultRun& r, int a, int b, std::uint32_t faults, int cameras) {
  for (int f = a; f < b; ++f) {
    const auto& d = r.diag[std::size_t(f)];
    INFO("frame " << f << ": faults " << d.faults << ", cameras used " << d.cameras_used);
    CHECK((d.faults & faults) == faults);
    CHECK(d.cameras_used == cameras);
  }
}

// The recovery check shared by the tests (ABCM_FAULT_REPORT=1 prints a line per fault).
void check_recovered(const FaultRun& r, int a, int b, const char* fault) {
  std::string trace;  // frame: error / fault-free error, from before the fault to 5 after it
  for (int f = a - 1; f <= std::min(b + 5, int(r.error.size()) - 1); ++f)
    trace += " " + std::to_string(f) + ": " + std::to_string(r.error[std::size_t(f)]).substr(0, 5) +
             "/" + std::to_string(r.baseline[std::size_t(f)]).substr(0, 5);
  INFO("frame: error / fault-free error (mm):" << trace);
  INFO("error before the fault " << r.error[std::size_t(a - 1)] << " mm (baseline "
                                 << r.baseline[std::size_t(a - 1)] << "), worst during "
                                 << r.worst_during << " mm, at the end of the fault "
                                 << r.error[std::size_t(b - 1)] << " mm, 5 frames later "
                                 << r.error[std::size_t(b + 4)] << " mm (baseline "
                                 << r.baseline[std::size_t(b + 4)] << "); recovery " << r.recovery
                                 << " frames");
  if (std::getenv("ABCM_FAULT_REPORT"))
    std::printf("| %s | %d-%d | %.2f | %.2f | %.2f | %.2f (%.2f) | %d |\n", fault, a, b - 1,
                r.error[std::size_t(a - 1)], r.worst_during, r.error[std::size_t(b - 1)],
                r.error[std::size_t(b + 4)], r.baseline[std::size_t(b + 4)], r.recovery);
  CHECK(r.recovery >= 0);
  CHECK(r.recovery <= 5);
}

}  // namespace

TEST_CASE("tracker faults: frames full of NaN and empty frames are no data, survived",
          "[perception][faults]") {
  const Clip& clip = flat_clip();
  const int w = int(clip.frames[0].cloud.width), h = int(clip.frames[0].cloud.height);
  const Xyz nan_xyz = Xyz::Constant(3, Eigen::Index(w) * h, kNaN), empty(3, 0);
  SECTION("all NaN") {
    const auto r = run_cloud_fault(
        clip, 16, 4, 9, [&](int) { return nan_xyz; }, w, h);
    check_reported(r, 4, 9, ap::kNoData | ap::kNoEdges, 0);
    for (int f = 4; f < 9; ++f)
      CHECK(r.diag[std::size_t(f)].openings[0].frames_without_edges == f - 3);
    CHECK(r.diag[9].faults == ap::kFaultNone);
    check_recovered(r, 4, 9, "all NaN");
  }
  SECTION("0 x 0") {
    const auto r = run_cloud_fault(
        clip, 16, 4, 9, [&](int) { return empty; }, 0, 0);
    check_reported(r, 4, 9, ap::kNoData, 0);
    check_recovered(r, 4, 9, "0 x 0");
  }
  SECTION("90 % NaN, scattered") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    const auto r = run_cloud_fault(
        clip, 16, 4, 9,
        [&](int f) {
          Xyz xyz = clip.at(f, true).cloud.xyz;
          for (Eigen::Index i = 0; i < xyz.cols(); ++i)
            if (u(rng) < 0.9) xyz.col(i).setConstant(kNaN);
          return xyz;
        },
        w, h);
    check_reported(r, 4, 9, ap::kSparseData, 0);
    check_recovered(r, 4, 9, "90 % NaN, scattered");
  }
  SECTION("every depth 1e30 m") {
    const auto r = run_cloud_fault(
        clip, 16, 4, 9, [&](int f) { return Xyz(1e30 * clip.at(f, true).cloud.xyz); }, w, h);
    check_reported(r, 4, 9, ap::kNoData | ap::kInvalidPoints, 0);
    check_recovered(r, 4, 9, "every depth 1e30 m");
  }
  SECTION("1 % infinite coordinates") {
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(0, 1);
    const auto r = run_cloud_fault(
        clip, 16, 4, 9,
        [&](int f) {
          Xyz xyz = clip.at(f, true).cloud.xyz;
          for (Eigen::Index i = 0; i < xyz.cols(); ++i)
            if (u(rng) < 0.01) xyz(i % 3, i) = (i % 2 ? 1 : -1) * HUGE_VAL;
          return xyz;
        },
        w, h);
    check_reported(r, 4, 9, ap::kInvalidPoints, 1);
    check_recovered(r, 4, 9, "1 % infinite coordinates");
  }
}

TEST_CASE("tracker faults: dropped, repeated and frozen frames of a moving garment",
          "[perception][faults]") {
  const Clip& clip = dress_clip();
  SECTION("4 frames dropped") {
    const auto r = run_fault(clip, false, 26, 12, 16, [](int, Run&) { return false; });
    CHECK(r.diag[16].has(ap::kFramesDropped));
    CHECK(r.diag[16].frames_dropped == 4);
    CHECK(r.diag[17].frames_dropped == 0);
    check_recovered(r, 12, 16, "4 frames dropped");
  }
  SECTION("a repeated frame") {
    const auto r = run_fault(clip, false, 20, 12, 13, [&](int f, Run& run) {
      run.tracker.track(run.garment, view(clip.frames[std::size_t(f - 1)]));
      return true;
    });
    CHECK(r.diag[12].has(ap::kFrozenInput));
    CHECK(r.diag[12].frozen_frames == 1);
    CHECK_FALSE(r.diag[11].has(ap::kFrozenInput));
    CHECK_FALSE(r.diag[13].has(ap::kFrozenInput));
    check_recovered(r, 12, 13, "a repeated frame");
  }
  SECTION("the sensor frozen for 6 frames") {
    const auto r = run_fault(clip, false, 26, 12, 18, [&](int, Run& run) {
      run.tracker.track(run.garment, view(clip.frames[11]));
      return true;
    });
    for (int f = 12; f < 18; ++f) {
      CHECK(r.diag[std::size_t(f)].has(ap::kFrozenInput));
      CHECK(r.diag[std::size_t(f)].frozen_frames == f - 11);
    }
    CHECK(r.diag[18].frozen_frames == 0);
    check_recovered(r, 12, 18, "the sensor frozen for 6 frames");
  }
}

TEST_CASE("tracker faults: a jump in the camera pose, a wrong intrinsic, a cloud of another size",
          "[perception][faults]") {
  const Clip& clip = flat_clip();
  SECTION("camera bumped for 4 frames") {
    const auto r = run_fault(clip, true, 16, 4, 8, [&](int f, Run& run) {
      const auto& b = clip.bumped[std::size_t(1 + (f - 1) % int(clip.frames.size() - 1))];
      run.tracker.track(run.garment, view(b));
      return true;
    });
    check_reported(r, 4, 8, ap::kCameraMoved, 0);
    CHECK(r.diag[8].faults == ap::kFaultNone);
    check_recovered(r, 4, 8, "camera bumped for 4 frames");
  }
  SECTION("focal length 10 % and principal point 12 px off, all along") {
    auto s = cli::tracker_settings(clip.camera);
    s.intrinsics.fx *= 1.1;
    s.intrinsics.cx += 12;
    const auto r = run_fault(clip, true, 12, 1, 1, {}, &s);
    double worst = 0;
    check_reported(r, 1, 13, ap::kIntrinsicsMismatch, 1);
    for (int f = 1; f <= 12; ++f) {
      worst = std::max(worst, r.error[std::size_t(f)] - r.baseline[std::size_t(f)]);
    }
    INFO("largest excess error over the right intrinsics " << worst << " mm");
    if (std::getenv("ABCM_FAULT_REPORT"))
      std::printf(
          "| wrong intrinsics, all along | 1-12 | largest excess over the fault-free run "
          "%.2f mm |\n",
          worst);
    CHECK(worst < 1.0);
  }
  SECTION("half-resolution clouds for 5 frames") {
    const int w = int(clip.frames[0].cloud.width) / 2, h = int(clip.frames[0].cloud.height) / 2;
    const auto r = run_cloud_fault(
        clip, 16, 4, 9,
        [&](int f) {
          const auto& c = clip.at(f, true).cloud;
          Xyz xyz(3, Eigen::Index(w) * h);
          for (int v = 0; v < h; ++v)
            for (int u = 0; u < w; ++u)
              xyz.col(Eigen::Index(v) * w + u) = c.xyz.col(Eigen::Index(2 * v) * c.width + 2 * u);
          return xyz;
        },
        w, h);
    // another resolution than the camera's: not used (not tracked at that resolution)
    check_reported(r, 4, 9, ap::kIntrinsicsMismatch, 0);
    check_recovered(r, 4, 9, "half-resolution clouds for 5 frames");
  }
}

TEST_CASE("tracker faults: the garment leaves the view, an opening without edges for 100 frames",
          "[perception][faults]") {
  const Clip& clip = flat_clip();
  const int w = int(clip.frames[0].cloud.width), h = int(clip.frames[0].cloud.height);
  SECTION("the garment out of view for 6 frames") {
    const auto r = run_cloud_fault(
        clip, 16, 4, 10,
        [&](int f) {
          const auto& frame = clip.at(f, true);
          return with_table(frame, clip.camera, [&](int u, int v, const Eigen::Vector3d&) {
            return frame.label(u, v) == sim::kLabelGarment;
          });
        },
        w, h);
    for (int f = 4; f < 10; ++f) {
      CHECK(r.diag[std::size_t(f)].has(ap::kNoEdges));
      CHECK(r.diag[std::size_t(f)].openings[1].frames_without_edges == f - 3);
    }
    check_recovered(r, 4, 10, "the garment out of view for 6 frames");
  }
  SECTION("the waist without edges for 100 frames") {
    // the pixels within 4 cm of the true waist show the table: no edge within range of it
    std::vector<Xyz> hidden;
    for (std::size_t i = 1; i < clip.frames.size(); ++i) {
      const auto& frame = clip.frames[i];
      const auto& loop = frame.truth.openings[0].loop_camera;
      hidden.push_back(with_table(frame, clip.camera, [&](int, int, const Eigen::Vector3d& p) {
        if (!p.allFinite()) return false;
        return ((loop.colwise() - p).colwise().norm().minCoeff() < 0.04);
      }));
    }
    const auto r = run_cloud_fault(
        clip, 110, 3, 103, [&](int f) { return hidden[std::size_t((f - 1) % int(hidden.size()))]; },
        w, h);
    for (int f = 3; f < 103; ++f) {
      const auto& d = r.diag[std::size_t(f)];
      REQUIRE(d.openings[0].frames_without_edges == f - 2);
      CHECK(d.openings[1].frames_without_edges == 0);
      CHECK_FALSE(d.has(ap::kNoEdges));
    }
    CHECK(r.diag[102].openings[0].frames_without_edges == 100);
    // the model did not drift in those 100 frames
    CHECK(r.error[102] < r.baseline[102] + 2.0);
    check_recovered(r, 3, 103, "the waist without edges for 100 frames");
  }
}

TEST_CASE("tracker faults: a foreign mask of the wrong size is ignored", "[perception][faults]") {
  const Clip& clip = flat_clip();
  const std::vector<std::uint8_t> small(320 * 240, 1);  // would freeze every opening
  const auto r = run_fault(clip, true, 12, 4, 8, [&](int f, Run& run) {
    run.tracker.track(run.garment, view(clip.at(f, true)), small.data(), 320, 240);
    return true;
  });
  check_reported(r, 4, 8, ap::kMaskIgnored, 1);
  for (int f = 4; f < 8; ++f)
    CHECK(r.diag[std::size_t(f)].occluded_openings == 0);
  // ignored means tracked as without a mask: the run is the fault-free one, bit for bit
  for (int f = 1; f <= 12; ++f)
    CHECK(r.error[std::size_t(f)] == r.baseline[std::size_t(f)]);
  // the same through CameraFrame
  Run run(clip);
  const Cloud cloud = view(clip.frames[1]);
  const ap::CameraFrame<Cloud> frame{&cloud, small.data(), 320, 240};
  CHECK(run.tracker.track(run.garment, &frame, 1).has(ap::kMaskIgnored));
}

TEST_CASE("tracker faults: no allocation after the first frame through every fault",
          "[perception][faults]") {
  const Clip& clip = flat_clip();
  const int w = int(clip.frames[0].cloud.width), h = int(clip.frames[0].cloud.height);
  const Xyz nan_xyz = Xyz::Constant(3, Eigen::Index(w) * h, kNaN), empty(3, 0);
  const std::vector<std::uint8_t> small(320 * 240, 1);
  auto wrong = cli::tracker_settings(clip.camera);
  wrong.intrinsics.fx *= 1.1;
  Run run(clip), off(clip, wrong);
  run.tracker.track(run.garment, view(clip.frames[1]));
  off.tracker.track(off.garment, view(clip.frames[1]));
  // Counted from the first faulty frame on, program-wide. (The writhe constraint's gradient
  // scratch once grew on the first violation of the bound; Solver::add() now sizes it.)
  long allocations = 0;
  std::uint32_t seen = 0;
  for (int f = 2; f < 24; ++f) {
    const auto& frame = clip.at(f, true);
    const Cloud good = view(frame), bumped = view(clip.bumped[std::size_t(1 + (f - 1) % 11)]),
                nan = view(nan_xyz, w, h), none = view(empty, 0, 0);
    const long before = abcm_test::allocation_count();
    switch (f % 6) {
      case 0:
        seen |= run.tracker.track(run.garment, nan).faults;
        break;
      case 1:
        seen |= run.tracker.track(run.garment, none).faults;
        break;
      case 2:
        seen |= run.tracker.track(run.garment, bumped).faults;
        break;
      case 3:
        seen |= run.tracker.track(run.garment, good, small.data(), 320, 240).faults;
        break;
      default:
        seen |= run.tracker.track(run.garment, good).faults;
        seen |= run.tracker.track(run.garment, good).faults;  // repeated
    }
    seen |= off.tracker.track(off.garment, good).faults;
    allocations += abcm_test::allocation_count() - before;
  }
  CHECK(allocations == 0);
  for (auto fault : {ap::kNoData, ap::kCameraMoved, ap::kMaskIgnored, ap::kFrozenInput,
                     ap::kIntrinsicsMismatch, ap::kNoEdges})
    CHECK((seen & fault) != 0);
  CHECK(run.garment.store().positions().allFinite());
}

TEMPLATE_TEST_CASE("input check: no data, infinite points, frozen input, intrinsics fitted",
                   "[perception][faults]", float, double) {
  using S = TestType;
  using M = Eigen::Matrix<S, 3, Eigen::Dynamic>;
  const ap::PinholeIntrinsics<double> K;  // the synthetic renderer's
  const auto table = [](unsigned seed) {
    return abcm_test::render({{Eigen::Vector3d(0, 0, 0.9), Eigen::Vector3d::UnitZ(), 0.0, 0.1}},
                             1.0, 640, 480, 0.0015, seed)
        .template cast<S>()
        .eval();
  };
  const M a = table(1), b = table(2);
  ap::InputCheck<S> check;
  const ap::PinholeIntrinsics<S> Ks{S(K.fx), S(K.fy), S(K.cx), S(K.cy)};
  abcm::Plane<S> plane{abcm::Vec3<S>(0, 0, 1), abcm::Vec3<S>(0, 0, -1), S(0)};
  auto st = check.check(ap::OrganizedCloud<S>::from_packed(a, 640, 480), Ks, &plane);
  CHECK(st.faults == ap::kFaultNone);
  CHECK(st.usable);
  CHECK(st.valid == st.samples);
  CHECK(st.reprojection_px < S(0.01));
  CHECK(st.table_fraction > S(0.9));
  st = check.check(ap::OrganizedCloud<S>::from_packed(a, 640, 480), Ks, &plane);
  CHECK(st.faults == ap::kFrozenInput);
  CHECK(st.usable);
  st = check.check(ap::OrganizedCloud<S>::from_packed(b, 640, 480), Ks, &plane);
  CHECK(st.faults == ap::kFaultNone);
  // infinite coordinates are invalid points, all NaN is no data, so is 0 x 0
  M c = b;
  for (Eigen::Index i = 0; i < c.cols(); i += 101)
    c(2, i) = std::numeric_limits<S>::infinity();
  st = check.check(ap::OrganizedCloud<S>::from_packed(c, 640, 480), Ks, &plane);
  CHECK(st.faults == ap::kInvalidPoints);
  c.setConstant(std::numeric_limits<S>::quiet_NaN());
  st = check.check(ap::OrganizedCloud<S>::from_packed(c, 640, 480), Ks, &plane);
  CHECK(st.faults == ap::kNoData);
  CHECK_FALSE(st.usable);
  st = check.check(ap::OrganizedCloud<S>::from_packed(M(3, 0), 0, 0), Ks, &plane);
  CHECK(st.faults == ap::kNoData);
  // 60 % of the points missing at random: sparse, not used
  c = b;
  std::mt19937 drop(2);
  for (Eigen::Index i = 0; i < c.cols(); ++i)
    if (drop() % 10 < 6) c.col(i).setConstant(std::numeric_limits<S>::quiet_NaN());
  st = check.check(ap::OrganizedCloud<S>::from_packed(c, 640, 480), Ks, &plane);
  CHECK(st.faults == ap::kSparseData);
  CHECK_FALSE(st.usable);
  // wrong intrinsics: mismatch, and the fitted ones are the renderer's
  ap::PinholeIntrinsics<S> wrong = Ks;
  wrong.fy *= S(0.9);
  wrong.cy += S(20);
  st = check.check(ap::OrganizedCloud<S>::from_packed(a, 640, 480), wrong, &plane);
  CHECK(st.faults == ap::kIntrinsicsMismatch);
  CHECK(st.usable);
  CHECK(st.intrinsics.fx == Approx(K.fx).epsilon(1e-3));
  CHECK(st.intrinsics.fy == Approx(K.fy).epsilon(1e-3));
  CHECK(st.intrinsics.cx == Approx(K.cx).margin(0.1));
  CHECK(st.intrinsics.cy == Approx(K.cy).margin(0.1));
  // the right intrinsics for a cloud of another size: mismatch, and not usable
  const ap::PinholeIntrinsics<double> Kh{K.fx / 2, K.fy / 2, K.cx / 2, K.cy / 2};
  const M half = abcm_test::render({}, 1.0, 320, 240, 0.0015, 5, Kh).template cast<S>();
  st = check.check(ap::OrganizedCloud<S>::from_packed(half, 320, 240), Ks, &plane);
  CHECK(st.faults == ap::kIntrinsicsMismatch);
  CHECK_FALSE(st.usable);
  // points that are no pinhole image at all: mismatch, and not usable
  M shuffled = a;
  std::mt19937 rng(3);
  for (Eigen::Index i = shuffled.cols() - 1; i > 0; --i)
    shuffled.col(i).swap(shuffled.col(Eigen::Index(rng() % std::uint32_t(i + 1))));
  st = check.check(ap::OrganizedCloud<S>::from_packed(shuffled, 640, 480), Ks, &plane);
  CHECK((st.faults & ap::kIntrinsicsMismatch) != 0);
  CHECK_FALSE(st.usable);
  // the table far from where the calibration puts it: the camera moved
  const M far = abcm_test::render({}, 1.3, 640, 480, 0.0015, 4).template cast<S>();
  st = check.check(ap::OrganizedCloud<S>::from_packed(far, 640, 480), Ks, &plane);
  CHECK(st.faults == ap::kCameraMoved);
  CHECK_FALSE(st.usable);
  CHECK(std::string(ap::fault_name(ap::kCameraMoved)) == "camera_moved");
  CHECK(std::string(ap::fault_name(ap::kNoEdges)) == "all_openings_without_edges");
}
