// SPDX-License-Identifier: BSD-3-Clause
// The cloud concept (cloud_traits.hpp): trackers of either scalar take clouds of either
// scalar, a type without the members works through a CloudTraits specialisation, and the
// compile-time check tells types that fit from types that do not.
#include <abcm/perception.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "synthetic.hpp"

namespace ap = abcm::perception;

namespace {

// A cloud the algorithms cannot read directly: rows and columns under other names, points
// in a std::vector of float triples. Read through the CloudTraits specialisation below.
struct ForeignCloud {
  int cols = 0, rows = 0;
  std::vector<float> xyz;  // row-major, 3 floats per point
};

struct NoPoint {
  abcm::Index width() const { return 1; }
  abcm::Index height() const { return 1; }
};
struct IntegerPoint {
  abcm::Index width() const { return 1; }
  abcm::Index height() const { return 1; }
  Eigen::Vector3i point(abcm::Index, abcm::Index) const { return Eigen::Vector3i::Zero(); }
};
struct NoHeight {
  abcm::Index width() const { return 1; }
  Eigen::Vector3f point(abcm::Index, abcm::Index) const { return Eigen::Vector3f::Zero(); }
};

}  // namespace

template <>
struct abcm::perception::CloudTraits<ForeignCloud> {
  static abcm::Index width(const ForeignCloud& c) { return c.cols; }
  static abcm::Index height(const ForeignCloud& c) { return c.rows; }
  static Eigen::Vector3f point(const ForeignCloud& c, abcm::Index u, abcm::Index v) {
    return Eigen::Vector3f::Map(c.xyz.data() + 3 * (v * c.cols + u));
  }
};

static_assert(ap::is_organized_cloud_v<ap::OrganizedCloud<float>>);
static_assert(ap::is_organized_cloud_v<ap::OrganizedCloud<double>>);
static_assert(ap::is_organized_cloud_v<ap::DepthImageCloud<double, std::uint16_t>>);
static_assert(ap::is_organized_cloud_v<ForeignCloud>);
static_assert(!ap::is_organized_cloud_v<NoPoint>);
static_assert(!ap::is_organized_cloud_v<IntegerPoint>);
static_assert(!ap::is_organized_cloud_v<NoHeight>);
static_assert(!ap::is_organized_cloud_v<int>);
static_assert(std::is_same_v<ap::cloud_scalar_t<ap::OrganizedCloud<float>>, float>);
static_assert(std::is_same_v<ap::cloud_scalar_t<ForeignCloud>, float>);

// Tracks the moving rim of test_tracking.cpp with a Tracker<TrackerScalar>, the clouds given
// as `CloudScalar` (or through ForeignCloud); returns the largest boundary error.
template <class TrackerScalar, class CloudScalar, bool foreign = false>
double track_moving_rim() {
  Eigen::Vector3d c(0.0, 0.0, 1.0);
  auto garment = abcm_test::rim_garment(0.08, c).cast<TrackerScalar>();
  ap::Tracker<TrackerScalar> tracker;
  double worst = 0;
  for (int f = 0; f < 12; ++f) {
    c += Eigen::Vector3d(0.006, 0.003, 0.0);
    const Eigen::Matrix<float, 3, Eigen::Dynamic> xyzf = abcm_test::render(
        {{c, Eigen::Vector3d::UnitZ(), 0.08, 0.16}}, 1.1, 640, 480, 0.0015, unsigned(10 + f));
    if constexpr (foreign) {
      ForeignCloud cloud{640, 480, std::vector<float>(xyzf.data(), xyzf.data() + xyzf.size())};
      tracker.track(garment, cloud);
    } else {
      const Eigen::Matrix<CloudScalar, 3, Eigen::Dynamic> xyz = xyzf.cast<CloudScalar>();
      tracker.track(garment, ap::OrganizedCloud<CloudScalar>::from_packed(xyz, 640, 480));
    }
    const auto truth = abcm_test::circle(128, 0.08, c).cast<TrackerScalar>().eval();
    worst = std::max(worst, double(ap::boundary_error(garment.opening_points(0), truth)));
  }
  return worst;
}

TEMPLATE_TEST_CASE("a tracker takes clouds of the other scalar and foreign cloud types",
                   "[perception][cloud][scalar]", float, double) {
  using S = TestType;
  using Other = std::conditional_t<std::is_same_v<S, float>, double, float>;
  const double same = track_moving_rim<S, S>();
  const double other = track_moving_rim<S, Other>();
  const double foreign = track_moving_rim<S, float, true>();
  CHECK(same < 0.003);
  CHECK(other < 0.003);
  CHECK(foreign < 0.003);
  // the points are the same to float precision: the results agree closely
  CHECK(std::abs(other - same) < 2e-4);
  CHECK(std::abs(foreign - double(track_moving_rim<S, float>())) < 1e-9);
}

TEMPLATE_TEST_CASE("edges and intrinsics read clouds of either scalar alike",
                   "[perception][cloud][scalar]", float, double) {
  using S = TestType;
  const Eigen::Vector3d c(0.02, -0.01, 1.0);
  const Eigen::Matrix<float, 3, Eigen::Dynamic> xyzf =
      abcm_test::render({{c, Eigen::Vector3d::UnitZ(), 0.08, 0.16}}, 1.1, 320, 240);
  const Eigen::Matrix<double, 3, Eigen::Dynamic> xyzd = xyzf.cast<double>();
  const auto cf = ap::OrganizedCloud<float>::from_packed(xyzf, 320, 240);
  const auto cd = ap::OrganizedCloud<double>::from_packed(xyzd, 320, 240);
  ForeignCloud foreign{320, 240, std::vector<float>(xyzf.data(), xyzf.data() + xyzf.size())};
  ap::PinholeIntrinsics<S> k;
  ap::EdgeDetector<S> a, b, d;
  a.detect(cf, k);
  b.detect(cd, k);
  d.detect(foreign, k);
  CHECK(a.edge_count() > 200);
  CHECK(a.edge_count() == b.edge_count());
  CHECK(a.edge_count() == d.edge_count());
  // render() uses the default intrinsics at 640 x 480: the estimate finds them again
  const auto kf = ap::estimate_intrinsics(cf);
  const auto kforeign = ap::estimate_intrinsics(foreign);
  static_assert(std::is_same_v<decltype(kf), const ap::PinholeIntrinsics<float>>);
  CHECK(kf.fx == Approx(525).epsilon(1e-3));
  CHECK(kf.cx == Approx(319.5).epsilon(1e-3));
  CHECK(kforeign.fy == Approx(kf.fy));
  CHECK(ap::check_cloud<ForeignCloud>());
}
