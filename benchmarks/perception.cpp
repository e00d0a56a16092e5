// SPDX-License-Identifier: BSD-3-Clause
// Perception benchmarks: edges on a full 640 x 480 frame and in the ROI of a garment
// model, reverse ICP, and one whole tracker frame (Sec. VII).
#include <benchmark/benchmark.h>

#include <abcm/perception.hpp>

#include "../examples/cli/track_session.hpp"
#include "edges_full_frame.hpp"

namespace ap = abcm::perception;

namespace {

using abcm_bench::BM_EdgesFullFrame;
BENCHMARK(BM_EdgesFullFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Scenario options of the benchmarks' pants: the overhead Kinect and, as view 1, the oblique one.
abcm::sim::ScenarioOptions<double> two_views() {
  abcm::sim::ScenarioOptions<double> o;
  o.extra_cameras.push_back(abcm::sim::Camera<double>::kinect_oblique());
  return o;
}

// A pants frame of the simulated lift (frame 20, Kinect noise, hand rendered) and the model
// from its truth; `second` is the same frame from the oblique camera, `mask` the hand pixels.
struct PantsFrame {
  abcm::sim::Scenario<double> scenario{"pants", "lift", 1, two_views()};
  abcm::sim::Frame<double> frame, second;
  std::vector<std::uint8_t> mask, second_mask;
  std::unique_ptr<abcm::Garment<double>> garment;
  PantsFrame() {
    frame = scenario.render();
    for (int f = 0; f < 20; ++f)
      frame = scenario.step();
    scenario.render(second, 1);
    abcm::cli::hand_mask(frame, mask);
    abcm::cli::hand_mask(second, second_mask);
    garment = std::make_unique<abcm::Garment<double>>(abcm::cli::garment_from_truth(
        frame.truth, abcm::cli::garment_parameters("constrained"), 32));
  }
  /// The cloud of view 0 (`first`) or view 1, as the tracker takes it (a view, nothing copied).
  ap::OrganizedCloud<double> cloud(bool first = true) const {
    const auto& c = first ? frame.cloud : second.cloud;
    return ap::OrganizedCloud<double>::from_packed(c.xyz, c.width, c.height);
  }
};
PantsFrame& pants() {
  static PantsFrame p;
  return p;
}

void BM_EdgesRoi(benchmark::State& state) {
  auto& p = pants();
  const auto cloud = p.cloud();
  auto settings = abcm::cli::tracker_settings(p.scenario.camera());
  // regions of interest as the tracker computes them: the tracker's first step, then reuse
  ap::Tracker<double> tracker(settings);
  abcm::Garment<double> g = *p.garment;
  tracker.track(g, cloud);
  std::vector<ap::PixelRect> rects;
  const auto& cam = p.scenario.camera();
  for (abcm::Index k = 0; k < p.garment->opening_count(); ++k) {
    const auto P = cam.to_camera(p.garment->opening_points(k));
    const auto uv = cam.project_all(P);
    const double m = settings.range * cam.intrinsics.fx / P.row(2).minCoeff() + 2;
    rects.push_back({int(uv.row(0).minCoeff() - m), int(uv.row(1).minCoeff() - m),
                     int(uv.row(0).maxCoeff() + m) + 1, int(uv.row(1).maxCoeff() + m) + 1});
  }
  ap::EdgeDetector<double> det(settings.edges);
  for (auto _ : state) {
    det.detect(cloud, settings.intrinsics, rects.data(), rects.size());
    benchmark::DoNotOptimize(det.edge_count());
  }
  std::size_t area = 0;
  for (const auto& r : rects)
    area += std::size_t((r.x1 - r.x0) * (r.y1 - r.y0));
  state.counters["roi_pixels"] = double(area);
  state.counters["edges"] = double(det.edge_count());
}
BENCHMARK(BM_EdgesRoi)->Name("BM_EdgesRoi/pants")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReverseIcp(benchmark::State& state) {
  // a 32-point opening and 400 edge points, 3 ICP rounds (the tracker's default)
  abcm::Points3<double> truth(3, 32);
  for (int i = 0; i < 32; ++i) {
    const double t = 2 * EIGEN_PI * i / 32;
    truth.col(i) << 0.12 * std::cos(t), 0.07 * std::sin(t), 0.01 * std::sin(3 * t);
  }
  const abcm::Points3<double> edges = abcm::resample_closed(truth, int(state.range(0)));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const abcm::Points3<double> start = (R * truth).colwise() + Eigen::Vector3d(0.01, -0.005, 0.004);
  abcm::Points3<double> model = start;
  ap::IcpSettings<double> s;
  s.tolerance = 0;
  for (auto _ : state) {
    model = start;
    benchmark::DoNotOptimize(ap::reverse_icp<double>(model, edges, s).rms_after);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ReverseIcp)->Arg(100)->Arg(400)->Arg(1600)->Unit(benchmark::kMicrosecond);

// One tracker frame of `g` from its positions `start`, with the tracker's history forgotten
// (each iteration of the tracker benchmarks is the same frame).
template <class Cloud>
const ap::FrameDiagnostics<double>& track_from(ap::Tracker<double>& tracker,
                                               abcm::Garment<double>& g,
                                               const abcm::Points3<double>& start,
                                               const ap::CameraFrame<Cloud>* frames,
                                               std::size_t views) {
  g.store().positions() = start;
  tracker.reset();
  return tracker.track(g, frames, views);
}

// One tracker frame. Arg 0: the tracker of the paper as before (one camera, no mask, no
// grasp, hidden points pulled like the others, no table support, the whole Voronoi region,
// contour edges at their pixels); 1: every part on (hand mask and its edges skipped,
// visibility rule, the known grasp held and trusted, table support, Voronoi shell, sub-pixel
// contour edges); 2: the same with the second camera fused.
void BM_TrackerFrame(benchmark::State& state) {
  auto& p = pants();
  using Cloud = ap::OrganizedCloud<double>;
  const Cloud cloud = p.cloud(), second = p.cloud(false);
  const int mode = int(state.range(0));
  auto settings = abcm::cli::tracker_settings(p.scenario.camera());
  if (mode == 0) {
    settings.hidden_points_ignore_edges = false;
    settings.table_support = false;
    settings.voronoi_shell = 0.0;
    settings.edges.subpixel_contour = false;
  }
  if (mode == 2) settings.more_cameras.push_back(abcm::cli::tracker_camera(p.scenario.camera(1)));
  ap::Tracker<double> tracker(settings);
  abcm::Garment<double> g = *p.garment;
  if (mode > 0) abcm::cli::follow_known_grasp(g, p.frame.truth);
  const abcm::Points3<double> start = g.store().positions();
  const ap::CameraFrame<Cloud> frames[2] = {{&cloud, mode > 0 ? p.mask.data() : nullptr},
                                            {&second, p.second_mask.data()}};
  const std::size_t views = mode == 2 ? 2 : 1;
  tracker.track(g, frames, views);  // warm-up
  double edges = 0, solve = 0, registration = 0;
  for (auto _ : state) {
    const auto& d = track_from(tracker, g, start, frames, views);
    edges += d.ms_edges;
    registration += d.ms_registration;
    solve += d.ms_solve;
  }
  const double n = double(state.iterations());
  state.counters["ms_edges"] = edges / n;
  state.counters["ms_icp_voronoi"] = registration / n;
  state.counters["ms_solve"] = solve / n;
}
BENCHMARK(BM_TrackerFrame)
    ->Name("BM_TrackerFrame/pants")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The second camera, side by side: each iteration tracks the frame of BM_TrackerFrame/1 with
// camera 0 alone and then with both cameras (as arg 2), so that both see the same machine
// (sequential runs of those args drift by up to 1.4x on a shared machine). Counters: the
// mean ms of each, camera 0's edge stage (input check, projection, edge pass), and what the
// second camera adds in all and in its edge stage, in units of camera 0's edge stage.
void BM_TrackerSecondCamera(benchmark::State& state) {
  auto& p = pants();
  using Cloud = ap::OrganizedCloud<double>;
  const Cloud cloud = p.cloud(), second = p.cloud(false);
  auto settings = abcm::cli::tracker_settings(p.scenario.camera());
  ap::Tracker<double> one(settings);
  settings.more_cameras.push_back(abcm::cli::tracker_camera(p.scenario.camera(1)));
  ap::Tracker<double> two(settings);
  abcm::Garment<double> g = *p.garment;
  abcm::cli::follow_known_grasp(g, p.frame.truth);
  const abcm::Points3<double> start = g.store().positions();
  const ap::CameraFrame<Cloud> frames[2] = {{&cloud, p.mask.data()},
                                            {&second, p.second_mask.data()}};
  one.track(g, frames, 1);  // warm-up
  g.store().positions() = start;
  two.track(g, frames, 2);
  double ms_one = 0, ms_two = 0, edges_one = 0, edges_two = 0;
  for (auto _ : state) {
    const auto& d1 = track_from(one, g, start, frames, 1);
    ms_one += d1.ms_total;
    edges_one += d1.ms_edges;
    const auto& d2 = track_from(two, g, start, frames, 2);
    ms_two += d2.ms_total;
    edges_two += d2.ms_edges;
  }
  const double n = double(state.iterations());
  state.counters["ms_one_camera"] = ms_one / n;
  state.counters["ms_two_cameras"] = ms_two / n;
  state.counters["ms_edges_camera0"] = edges_one / n;
  state.counters["added_in_edge_passes"] = (ms_two - ms_one) / edges_one;
  state.counters["added_edge_stage"] = (edges_two - edges_one) / edges_one;
}
BENCHMARK(BM_TrackerSecondCamera)
    ->Name("BM_TrackerSecondCamera/pants")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One frame of the cloth prior beside the tracker (sim::ClothPrior: advance by 4 cloth
// steps with the hand, pull, correct) on child pants lifted 10 cm at the waist (seed 1).
void BM_ClothPriorFrame(benchmark::State& state) {
  abcm::sim::Scenario<double> sc("pants", "lift", 1, abcm::sim::ScenarioOptions<double>{});
  const auto f0 = sc.render();
  abcm::Garment<double> g =
      abcm::cli::garment_from_truth(f0.truth, abcm::cli::garment_parameters("constrained"), 32);
  abcm::sim::ClothPrior<double> prior(abcm::sim::load_shipped_template<double>("pants"), g);
  const abcm::Vec3<double> start = g.opening_points(0).col(8);
  abcm::RigidMotion<double> hand{Eigen::Matrix3d::Identity(), start};
  prior.advance(hand, false);
  for (int f = 1; f <= 20; ++f) {
    hand.translation.z() = start.z() + 0.005 * f;
    prior.advance(hand, true);
  }
  int f = 0;
  for (auto _ : state) {  // the hand bobs by 5 mm: the cloth keeps moving
    hand.translation.z() = start.z() + 0.1 + ((f++ & 1) ? 0.005 : 0.0);
    prior.advance(hand, true);
    prior.pull(g);
    prior.correct(g);
    benchmark::DoNotOptimize(g.store().positions().data());
  }
  state.counters["cloth_vertices"] = double(prior.mesh().vertex_count());
}
BENCHMARK(BM_ClothPriorFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The hand's grasp point from its mask (perception::HandEstimator), 640 x 480, the hand of
// frame 20 of `lift` (seed 1).
void BM_HandEstimate(benchmark::State& state) {
  auto& p = pants();
  const auto cloud = p.cloud();
  const auto& cam = p.scenario.camera();
  ap::HandEstimator<double> est;
  int found = 0, points = 0;
  for (auto _ : state) {
    const auto h = est.estimate(cloud, p.mask.data(), cam.rotation, cam.translation);
    found = h.found;
    points = h.points;
    benchmark::DoNotOptimize(h.grasp.data());
  }
  state.counters["found"] = found;
  state.counters["hand_points"] = points;
}
BENCHMARK(BM_HandEstimate)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
