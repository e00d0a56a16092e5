// SPDX-License-Identifier: BSD-3-Clause
// abcm::pcl from outside: a Tracker<double> follows a moving rim in float PCL clouds.
#include <abcm/adapters/pcl.hpp>
#include <abcm/perception.hpp>
#include <cstdio>

#include "scene.hpp"

int main() {
  Eigen::Vector3d c(0, 0, 1);
  auto garment = consumer::rim_garment(c);
  abcm::perception::Tracker<double> tracker;
  pcl::PointCloud<pcl::PointXYZRGBA> cloud(640, 480);
  double worst = 0;
  for (int f = 0; f < 6; ++f) {
    c += Eigen::Vector3d(0.006, 0.003, 0);
    consumer::render_rim(c, [&](int u, int v, float x, float y, float z) {
      auto& p = cloud.at(u, v);
      p.x = x;
      p.y = y;
      p.z = z;
    });
    tracker.track(garment, abcm::adapters::organized_cloud(cloud));
    worst = std::max(worst, consumer::rim_error(garment, c));
  }
  std::printf("pcl: largest rim error %.2f mm over 6 frames of pcl::PointXYZRGBA clouds\n",
              worst * 1000);
  return worst < 0.004 ? 0 : 1;
}
