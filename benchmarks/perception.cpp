// SPDX-License-Identifier: BSD-3-Clause
// Perception benchmarks: edges on a full 640 x 480 frame and in the ROI of a garment
// model, reverse ICP, and one whole tracker frame (Sec. VII).
#include <benchmark/benchmark.h>

#include <abcm/perception.hpp>

#include "../tests/perception/synthetic.hpp"

namespace ap = abcm::perception;

namespace {

const Eigen::Matrix<float, 3, Eigen::Dynamic>& ring_frame() {
  static const auto xyz = abcm_test::render(
      {{{0.0, 0.0, 1.1}, Eigen::Vector3d::UnitZ(), 0.08, 0.15}}, 1.2, 640, 480, 0.0015, 3);
  return xyz;
}

void BM_EdgesFullFrame(benchmark::State& state) {
  const auto cloud = ap::OrganizedCloud<float>::from_packed(ring_frame(), 640, 480);
  ap::EdgeDetectorSettings<float> settings;
  settings.threads = int(state.range(0));
  ap::EdgeDetector<float> det(settings);
  const ap::PinholeIntrinsics<float> k;
  for (auto _ : state) {
    det.detect(cloud, k);
    benchmark::DoNotOptimize(det.edge_count());
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
  state.counters["edges"] = double(det.edge_count());
}
BENCHMARK(BM_EdgesFullFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
