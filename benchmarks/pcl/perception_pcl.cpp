// SPDX-License-Identifier: BSD-3-Clause
// The frame of BM_EdgesFullFrame (640 x 480, a ring above a table, Kinect-like noise) through
// PCL's organized pipeline, for the side-by-side of issue 6: IntegralImageNormalEstimation
// for normals and OrganizedEdgeFromNormals for depth-discontinuity and high-curvature edges
// (PCL's nearest equivalent of the normal-angle edges of Ueckermann et al.).
// Built only with -DABCM_BENCH_PCL=ON where PCL is installed (Debian: libpcl-dev).
#include <benchmark/benchmark.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/organized_edge_detection.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "../edges_full_frame.hpp"

namespace {

using abcm_bench::kFrameHeight;
using abcm_bench::kFrameWidth;
using abcm_bench::ring_frame;

pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_frame() {
  static pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = [] {
    pcl::PointCloud<pcl::PointXYZ>::Ptr c(
        new pcl::PointCloud<pcl::PointXYZ>(kFrameWidth, kFrameHeight));
    const auto& xyz = ring_frame();
    for (int i = 0; i < kFrameWidth * kFrameHeight; ++i)
      c->points[std::size_t(i)] = pcl::PointXYZ(xyz(0, i), xyz(1, i), xyz(2, i));
    c->is_dense = false;
    return c;
  }();
  return cloud;
}

using NormalEstimation = pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal>;

void estimate_normals(
    const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, pcl::PointCloud<pcl::Normal>& normals,
    NormalEstimation::NormalEstimationMethod method = NormalEstimation::COVARIANCE_MATRIX) {
  NormalEstimation ne;
  ne.setNormalEstimationMethod(method);
  ne.setMaxDepthChangeFactor(0.02f);
  ne.setNormalSmoothingSize(10.0f);
  ne.setInputCloud(cloud);
  ne.compute(normals);
}

std::size_t detect_edges(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud,
                         const pcl::PointCloud<pcl::Normal>::Ptr& normals) {
  pcl::OrganizedEdgeFromNormals<pcl::PointXYZ, pcl::Normal, pcl::Label> oed;
  oed.setInputNormals(normals);
  oed.setInputCloud(cloud);
  oed.setDepthDisconThreshold(0.02f);
  oed.setMaxSearchNeighbors(50);
  oed.setEdgeType(oed.EDGELABEL_NAN_BOUNDARY | oed.EDGELABEL_OCCLUDING | oed.EDGELABEL_OCCLUDED |
                  oed.EDGELABEL_HIGH_CURVATURE);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> indices;
  oed.compute(labels, indices);
  std::size_t n = 0;
  for (const auto& ix : indices)
    n += ix.indices.size();
  return n;
}

// PCL's normals of the frame: argument 0 COVARIANCE_MATRIX (used for the edges below),
// 1 AVERAGE_3D_GRADIENT (PCL's fastest method).
void BM_PclIntegralImageNormals(benchmark::State& state) {
  const auto cloud = pcl_frame();
  pcl::PointCloud<pcl::Normal> normals;
  const auto method = state.range(0) == 0 ? NormalEstimation::COVARIANCE_MATRIX
                                          : NormalEstimation::AVERAGE_3D_GRADIENT;
  for (auto _ : state) {
    estimate_normals(cloud, normals, method);
    benchmark::DoNotOptimize(normals.points.data());
  }
}
BENCHMARK(BM_PclIntegralImageNormals)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// PCL's edges of the frame, normals given.
void BM_PclOrganizedEdgeFromNormals(benchmark::State& state) {
  const auto cloud = pcl_frame();
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  estimate_normals(cloud, *normals);
  std::size_t edges = 0;
  for (auto _ : state) {
    edges = detect_edges(cloud, normals);
    benchmark::DoNotOptimize(edges);
  }
  state.counters["edges"] = double(edges);
}
BENCHMARK(BM_PclOrganizedEdgeFromNormals)->Unit(benchmark::kMillisecond)->UseRealTime();

// PCL's whole pipeline (normals, then edges), to compare with BM_EdgesFullFrame/1 (one
// thread, as PCL).
void BM_PclNormalsAndEdges(benchmark::State& state) {
  const auto cloud = pcl_frame();
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  std::size_t edges = 0;
  for (auto _ : state) {
    estimate_normals(cloud, *normals);
    edges = detect_edges(cloud, normals);
    benchmark::DoNotOptimize(edges);
  }
  state.counters["edges"] = double(edges);
}
BENCHMARK(BM_PclNormalsAndEdges)->Unit(benchmark::kMillisecond)->UseRealTime();

// abcm's edges of the same frame (1 and 2 threads), as in bench_perception.
using abcm_bench::BM_EdgesFullFrame;
BENCHMARK(BM_EdgesFullFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
