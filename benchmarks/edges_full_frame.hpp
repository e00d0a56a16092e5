// SPDX-License-Identifier: BSD-3-Clause
/// @file edges_full_frame.hpp
/// @brief The full-frame edge benchmark, shared by bench_perception and the PCL
/// side by side (bench_perception_pcl), so that both time the same frame and the same code.
#pragma once

#include <benchmark/benchmark.h>

#include <abcm/perception.hpp>

#include "../tests/perception/synthetic.hpp"

namespace abcm_bench {

constexpr int kFrameWidth = 640, kFrameHeight = 480;  ///< the benchmark frame's size

/// The frame: a ring 10 cm above a table 1.2 m from the camera, 1.5 mm Kinect-like noise.
inline const Eigen::Matrix<float, 3, Eigen::Dynamic>& ring_frame() {
  static const auto xyz =
      abcm_test::render({{{0.0, 0.0, 1.1}, Eigen::Vector3d::UnitZ(), 0.08, 0.15}}, 1.2, kFrameWidth,
                        kFrameHeight, 0.0015, 3);
  return xyz;
}

/// abcm's EdgeDetector (smoothing, normals, edges) on the whole ring frame; argument: threads.
inline void BM_EdgesFullFrame(benchmark::State& state) {
  namespace ap = abcm::perception;
  const auto cloud =
      ap::OrganizedCloud<float>::from_packed(ring_frame(), kFrameWidth, kFrameHeight);
  ap::EdgeDetectorSettings<float> settings;
  settings.threads = int(state.range(0));
  ap::EdgeDetector<float> det(settings);
  const ap::PinholeIntrinsics<float> k;
  for (auto _ : state) {
    det.detect(cloud, k);
    benchmark::DoNotOptimize(det.edge_count());
  }
  state.SetItemsProcessed(state.iterations() * kFrameWidth * kFrameHeight);
  state.counters["edges"] = double(det.edge_count());
}

}  // namespace abcm_bench
