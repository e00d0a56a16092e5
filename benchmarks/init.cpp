// SPDX-License-Identifier: BSD-3-Clause
// Benchmarks of abcm::init (Sec. VI): the whole initialisation pipeline (segmentation,
// boundary, polygon, classification against the 14 shipped priors, opening search) on one
// 640 x 480 simulated RGB-D frame and on the 1280 x 1024 real CloPeMa colour image.
#include <benchmark/benchmark.h>

#include <abcm/init.hpp>
#include <abcm/io.hpp>
#include <abcm/sim.hpp>
#include <fstream>
#include <string>
#include <vector>

namespace {

std::vector<abcm::init::GarmentPrior> priors() {
  std::vector<abcm::init::GarmentPrior> p;
  const std::string dir = std::string(ABCM_SOURCE_DIR) + "/share/abcm/templates";
  for (const auto& c : abcm::sim::garment_categories())
    for (const char* size : {"child", "adult"})
      p.push_back(
          abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, size, dir)));
  return p;
}

abcm::init::RgbdInitSettings settings(bool grabcut) {
  abcm::init::RgbdInitSettings s;
  s.method =
      grabcut ? abcm::init::SegmentationMethod::Auto : abcm::init::SegmentationMethod::ColourModels;
  return s;
}

// Simulated sweater on the multicoloured table cloth with Kinect noise (VGA colour + heights),
// or the real CloPeMa pants (1280 x 1024 colour only).
void BM_InitPipeline(benchmark::State& state, bool rgbd, bool grabcut) {
  if (grabcut && !abcm::init::grabcut_available()) {
    state.SkipWithError("abcm built without OpenCV");
    return;
  }
  const auto p = priors();
  const auto s = settings(grabcut);
  if (rgbd) {
    abcm::sim::ScenarioOptions<double> so;
    so.template_dir = std::string(ABCM_SOURCE_DIR) + "/share/abcm/templates";
    so.background = abcm::sim::Background::Multicolor;
    abcm::sim::Scenario<double> scene("sweater", "flat", 3, so);
    const auto frame = scene.render();
    const auto rgbd = abcm::init::rgbd_frame_from(frame, scene.camera());
    for (auto _ : state) {  // the table plane is fitted to the depth, as from a real camera
      const auto r = abcm::init::initialise_rgbd(rgbd, p, s);
      benchmark::DoNotOptimize(r.result.prior);
    }
    return;
  }
  const std::string path = std::string(ABCM_TEST_DATA_DIR) + "/clopema/cloC00023.png";
  if (!std::ifstream(path)) {
    state.SkipWithError("real data not found");
    return;
  }
  const auto image = abcm::io::read_png8(path, 3);
  abcm::init::RgbdFrame<float> colour;
  colour.width = int(image.width);
  colour.height = int(image.height);
  colour.colour = image.data.data();
  for (auto _ : state) {
    const auto r = abcm::init::initialise_rgbd(colour, p, s);
    benchmark::DoNotOptimize(r.result.prior);
  }
}
BENCHMARK_CAPTURE(BM_InitPipeline, vga_rgbd_colour_models, true, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_InitPipeline, vga_rgbd_grabcut, true, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_InitPipeline, colour_1280x1024_colour_models, false, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_InitPipeline, colour_1280x1024_grabcut, false, true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
