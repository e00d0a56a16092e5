// SPDX-License-Identifier: BSD-3-Clause
// abcm::ros from outside: a Tracker<double> follows a moving rim in organized
// sensor_msgs::PointCloud2 messages (float x, y, z, 16-byte points, as drivers publish them).
#include <abcm/adapters/ros.hpp>
#include <abcm/perception.hpp>
#include <cstdio>
#include <cstring>

#include "scene.hpp"

int main() {
  Eigen::Vector3d c(0, 0, 1);
  auto garment = consumer::rim_garment(c);
  abcm::perception::Tracker<double> tracker;
  sensor_msgs::PointCloud2 msg;
  msg.width = 640;
  msg.height = 480;
  for (const char* name : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = std::uint32_t(4 * msg.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  msg.is_bigendian = abcm::adapters::detail::host_big_endian();
  msg.point_step = 16;
  msg.row_step = 16 * msg.width;
  double worst = 0;
  for (int f = 0; f < 6; ++f) {
    c += Eigen::Vector3d(0.006, 0.003, 0);
    msg.data.assign(std::size_t(msg.row_step) * msg.height, 0);
    consumer::render_rim(c, [&](int u, int v, float x, float y, float z) {
      const float p[3] = {x, y, z};
      std::memcpy(&msg.data[std::size_t(v) * msg.row_step + std::size_t(u) * msg.point_step], p,
                  sizeof(p));
    });
    tracker.track(garment, abcm::adapters::organized_cloud<float>(msg));
    worst = std::max(worst, consumer::rim_error(garment, c));
  }
  std::printf("ros: largest rim error %.2f mm over 6 frames of sensor_msgs::PointCloud2\n",
              worst * 1000);
  return worst < 0.004 ? 0 : 1;
}
