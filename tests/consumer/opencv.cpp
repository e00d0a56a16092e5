// SPDX-License-Identifier: BSD-3-Clause
// abcm::opencv from outside: a Tracker<double> follows a moving rim in 16-bit cv::Mat depth.
#include <abcm/adapters/opencv.hpp>
#include <abcm/perception.hpp>
#include <cstdio>

#include "scene.hpp"

int main() {
  Eigen::Vector3d c(0, 0, 1);
  auto garment = consumer::rim_garment(c);
  abcm::perception::Tracker<double> tracker;
  cv::Mat depth(480, 640, CV_16UC1);
  double worst = 0;
  for (int f = 0; f < 6; ++f) {
    c += Eigen::Vector3d(0.006, 0.003, 0);
    consumer::render_rim(c, [&](int u, int v, float, float, float z) {
      depth.at<std::uint16_t>(v, u) = std::uint16_t(std::lround(z * 1000));
    });
    tracker.track(garment, abcm::adapters::depth_cloud<double, std::uint16_t>(
                               depth, tracker.settings().intrinsics, 0.001));
    worst = std::max(worst, consumer::rim_error(garment, c));
  }
  std::printf("opencv: largest rim error %.2f mm over 6 frames of cv::Mat CV_16UC1 depth\n",
              worst * 1000);
  return worst < 0.004 ? 0 : 1;
}
