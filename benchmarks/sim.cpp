// SPDX-License-Identifier: BSD-3-Clause
// Benchmarks of abcm::sim: rendering a 640 x 480 Kinect frame and one cloth step.
#include <benchmark/benchmark.h>

#include <abcm/sim.hpp>
#include <string>

namespace {

abcm::sim::ScenarioOptions<double> options() {
  abcm::sim::ScenarioOptions<double> o;
  o.template_dir = std::string(ABCM_SOURCE_DIR) + "/share/abcm/templates";
  return o;
}

// A pants mesh lifted by a hand (frame 45 of "lift"), rendered as 640 x 480 registered depth
// and colour with the Kinect noise model (no point cloud): the simulated sensor's image cost.
void BM_RenderFrame(benchmark::State& state) {
  abcm::sim::Scenario<double> s("pants", "lift", 1, options());
  for (int f = 0; f < 45; ++f)
    s.advance();
  abcm::sim::Renderer<double> r(s.camera());
  abcm::sim::RenderBuffers buf;
  std::vector<std::uint8_t> scratch;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    r.begin(buf);
    r.draw(buf, s.cloth().positions(), s.mesh().triangles, s.garment_color(),
           abcm::sim::kLabelGarment);
    abcm::sim::apply_kinect_noise(buf, s.options().noise, ++seed, scratch);
    benchmark::DoNotOptimize(buf.depth.data());
  }
  state.counters["triangles"] = double(s.mesh().triangles.size());
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond);

// The whole Scenario::render(): images with the hand, noise, organized cloud (double) and
// ground truth.
void BM_ScenarioFrame(benchmark::State& state) {
  abcm::sim::Scenario<double> s("pants", "lift", 1, options());
  for (int f = 0; f < 45; ++f)
    s.advance();
  abcm::sim::Frame<double> frame;
  for (auto _ : state) {
    s.render(frame);
    benchmark::DoNotOptimize(frame.cloud.xyz.data());
  }
}
BENCHMARK(BM_ScenarioFrame)->Unit(benchmark::kMillisecond);

// One fixed cloth time step (1/120 s, 8 solver sweeps) of a garment held up by the hand
// (frame 45 of "lift"), default resolution (2 cm).
void BM_ClothStep(benchmark::State& state, const std::string& category) {
  abcm::sim::Scenario<double> s(category, category == "cap" ? "cap" : "lift", 1, options());
  for (int f = 0; f < 45; ++f)
    s.advance();
  abcm::sim::Cloth<double> cloth = s.cloth();
  for (auto _ : state) {
    cloth.step();
    benchmark::DoNotOptimize(cloth.positions().data());
  }
  state.counters["vertices"] = double(s.mesh().vertex_count());
  state.counters["constraints"] = double(cloth.solver().size());
  state.SetItemsProcessed(state.iterations() * s.mesh().vertex_count());
}
BENCHMARK_CAPTURE(BM_ClothStep, pants, std::string("pants"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ClothStep, cap, std::string("cap"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ClothStep, sweater, std::string("sweater"))->Unit(benchmark::kMicrosecond);

}  // namespace
