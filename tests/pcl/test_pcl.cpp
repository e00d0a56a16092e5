// SPDX-License-Identifier: BSD-3-Clause
// The PCL adapter (abcm/adapters/pcl.hpp) with the real PCL: organized PointXYZ, PointXYZRGB
// and PointXYZRGBA clouds viewed without copies, and tracked by float and double trackers.
#include <abcm/adapters/pcl.hpp>
#include <abcm/perception.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "../perception/synthetic.hpp"

namespace ap = abcm::perception;

namespace {

template <class PointT>
pcl::PointCloud<PointT> scene(const Eigen::Vector3d& c, unsigned seed) {
  const auto xyz =
      abcm_test::render({{c, Eigen::Vector3d::UnitZ(), 0.08, 0.16}}, 1.1, 640, 480, 0.0015, seed);
  pcl::PointCloud<PointT> cloud(640, 480);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = xyz(0, abcm::Index(i));
    cloud[i].y = xyz(1, abcm::Index(i));
    cloud[i].z = xyz(2, abcm::Index(i));
    if constexpr (pcl::traits::has_color_v<PointT>) {
      cloud[i].r = std::uint8_t(i % 251);
      cloud[i].g = std::uint8_t(i % 13);
      cloud[i].b = std::uint8_t(i % 7);
    }
  }
  return cloud;
}

}  // namespace

TEMPLATE_TEST_CASE("PCL: organized clouds are viewed in place, colour included", "[pcl][adapters]",
                   pcl::PointXYZ, pcl::PointXYZRGB, pcl::PointXYZRGBA) {
  const auto cloud = scene<TestType>(Eigen::Vector3d(0, 0, 1), 2);
  const auto view = abcm::adapters::organized_cloud(cloud);
  CHECK(view.width() == 640);
  CHECK(view.height() == 480);
  CHECK(view.data(0, 0) == &cloud.points[0].x);  // zero copy
  CHECK(view.data(17, 9) == &cloud.at(17, 9).x);
  for (int v = 0; v < 480; v += 31)
    for (int u = 0; u < 640; u += 29) {
      const auto& p = cloud.at(u, v);
      const Eigen::Vector3f q = view.point(u, v);
      if (!std::isfinite(p.z)) {
        CHECK_FALSE(view.valid(u, v));
        continue;
      }
      CHECK(q == p.getVector3fMap());
      if constexpr (pcl::traits::has_color_v<TestType>) {
        CHECK(view.colour(u, v, 0) == p.r);
        CHECK(view.colour(u, v, 1) == p.g);
        CHECK(view.colour(u, v, 2) == p.b);
      }
    }
  CHECK(view.has_colour() == pcl::traits::has_color_v<TestType>);
  pcl::PointCloud<TestType> unorganized;
  unorganized.push_back(TestType());
  CHECK_THROWS_AS(abcm::adapters::organized_cloud(unorganized), std::invalid_argument);
}

TEMPLATE_TEST_CASE("PCL: float and double trackers follow the rim in PointXYZRGB clouds",
                   "[pcl][adapters]", float, double) {
  using S = TestType;
  Eigen::Vector3d c(0.0, 0.0, 1.0);
  auto garment = abcm_test::rim_garment(0.08, c).cast<S>();
  ap::Tracker<S> tracker;
  for (int f = 0; f < 10; ++f) {
    c += Eigen::Vector3d(0.006, 0.003, 0.0);
    const auto cloud = scene<pcl::PointXYZRGB>(c, unsigned(30 + f));
    tracker.track(garment, abcm::adapters::organized_cloud(cloud));
    const auto truth = abcm_test::circle(128, 0.08, c).cast<S>().eval();
    CHECK(double(ap::boundary_error(garment.opening_points(0), truth)) < 0.003);
  }
}
