// SPDX-License-Identifier: BSD-3-Clause
#include <abcm/perception.hpp>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <thread>

#include "allocation_counter.hpp"
#include "synthetic.hpp"

namespace ap = abcm::perception;

#if defined(__GNUC__) && !defined(__clang__)
// operator delete below frees what operator new below mallocs; GCC cannot see the pairing
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
// Counts heap allocations (program-wide) so a test can assert that a tracker frame
// allocates nothing after warm-up.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
// Every other replaceable form too, so that no allocation made through one of them is freed
// by the other family (AddressSanitizer reports such a mismatch, e.g. Catch2's nothrow new).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
long abcm_test::allocation_count() {
  return g_allocations.load();
}

using abcm_test::circle;
using abcm_test::rim_garment;

namespace {

abcm::Points3<double> ellipse(int n, double a, double b) {
  abcm::Points3<double> P(3, n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * EIGEN_PI * i / n;
    P.col(i) << a * std::cos(t), b * std::sin(t), 0.02 * std::sin(3 * t);
  }
  return P;
}

}  // namespace

TEMPLATE_TEST_CASE("reverse ICP recovers a known rigid transform", "[perception][icp]", float,
                   double) {
  using S = TestType;
  const abcm::Points3<S> truth = ellipse(32, 0.12, 0.07).cast<S>();
  const abcm::Points3<S> dense = abcm::resample_closed(truth, 400);
  // model = A(truth): rotated 6 degrees about a tilted axis, shifted 1.5 cm
  const Eigen::Matrix<S, 3, 3> Ra =
      Eigen::AngleAxis<S>(S(0.105), Eigen::Matrix<S, 3, 1>(S(0.2), S(0.3), S(1)).normalized())
          .toRotationMatrix();
  const Eigen::Matrix<S, 3, 1> ta(S(0.012), S(-0.008), S(0.005));
  abcm::Points3<S> model = (Ra * truth).colwise() + ta;
  ap::IcpSettings<S> s;
  s.iterations = 60;
  s.tolerance = S(1e-7);
  s.max_distance = S(0.05);
  const auto res = ap::reverse_icp<S>(model, dense, s);
  CHECK(res.moved);
  CHECK(res.rms_before > S(0.005));
  CHECK(res.rms_after < S(5e-4));
  CHECK((res.rotation - Ra).norm() < S(5e-3));
  CHECK((res.translation - ta).norm() < S(1e-3));
  CHECK((model - truth).colwise().norm().maxCoeff() < S(1.5e-3));

  // no (or too few) edge points: the model is unchanged and finite
  const abcm::Points3<S> before = model;
  const auto none = ap::reverse_icp<S>(model, abcm::Points3<S>(3, 0), s);
  CHECK_FALSE(none.moved);
  CHECK(model == before);
  abcm::Points3<S> nan_edges(3, 20);
  nan_edges.setConstant(std::numeric_limits<S>::quiet_NaN());
  CHECK_FALSE(ap::reverse_icp<S>(model, nan_edges, s).moved);
  CHECK(model == before);
}

TEMPLATE_TEST_CASE("the Voronoi step moves model points toward the edges", "[perception][voronoi]",
                   float, double) {
  using S = TestType;
  abcm::Points3<S> model = circle(32, 0.10, Eigen::Vector3d::Zero()).cast<S>();
  const abcm::Points3<S> edges = circle(640, 0.11, Eigen::Vector3d::Zero()).cast<S>();
  ap::VoronoiWorkspace<S> ws;
  const auto moved = ap::voronoi_step<S>(model, edges, S(0.5), ws);
  CHECK(moved == 32);
  for (Eigen::Index i = 0; i < model.cols(); ++i) {
    const double r = double(model.col(i).norm());
    CHECK(r == Approx(0.105).margin(2e-4));  // halfway to the edges
  }
  // gain 1 moves onto the centroid; an empty region leaves a point where it is
  abcm::Points3<S> m2 = circle(8, 0.10, Eigen::Vector3d::Zero()).cast<S>();
  abcm::Points3<S> one(3, 1);
  one.col(0) = m2.col(0) + Eigen::Matrix<S, 3, 1>(S(0.01), S(0), S(0));
  const abcm::Points3<S> before = m2;
  CHECK(ap::voronoi_step<S>(m2, one, S(1), ws) == 1);
  CHECK((m2.col(0) - one.col(0)).norm() < S(1e-6));
  CHECK(m2.rightCols(7) == before.rightCols(7));
  CHECK(ap::voronoi_step<S>(m2, abcm::Points3<S>(3, 0), S(1), ws) == 0);
}

TEMPLATE_TEST_CASE("the Voronoi shell: only a region's nearest edge points pull its point",
                   "[perception][voronoi]", float, double) {
  // The fold of a flat opening: its model point (0) sees the rim's edge point beside it and
  // the outline of the cloth running on from the rim into the garment (+y) for 2 cm, on one
  // side only. The region's centroid lies 1 cm into the garment; the nearest shell does not.
  using S = TestType;
  using V = Eigen::Matrix<S, 3, 1>;
  abcm::Points3<S> model(3, 2);
  model.col(0) = V::Zero();
  model.col(1) = V(S(0.1), S(0), S(0));
  abcm::Points3<S> edges(3, 21);
  for (int k = 0; k <= 20; ++k)
    edges.col(k) = V(S(-0.001), S(0.001) * S(k), S(0));
  ap::VoronoiWorkspace<S> ws;
  abcm::Points3<S> whole = model, shell = model;
  CHECK(ap::voronoi_step<S>(whole, edges, S(1), ws, S(0.025)) == 1);
  CHECK(double(whole(1, 0)) == Approx(0.010).margin(1e-6));  // pulled 1 cm into the garment
  CHECK(ap::voronoi_step<S>(shell, edges, S(1), ws, S(0.025), S(0.002)) == 1);
  // the edge points within 2 mm of the nearest one (at 1 mm): y = 0, 1, 2 mm
  CHECK(double(shell(0, 0)) == Approx(-0.001).margin(1e-6));
  CHECK(double(shell(1, 0)) == Approx(0.001).margin(1e-6));
  CHECK(shell.col(1) == model.col(1));
  // the shell never takes edges beyond max_distance, and NaN edges are skipped
  edges.col(0).setConstant(std::numeric_limits<S>::quiet_NaN());
  abcm::Points3<S> far = model;
  CHECK(ap::voronoi_step<S>(far, edges, S(1), ws, S(0.0005), S(0.002)) == 0);
  CHECK(far == model);
  CHECK(ap::voronoi_step<S>(far, edges, S(1), ws, S(0.025), S(0.002)) == 1);
  CHECK(far.allFinite());
}

TEST_CASE("boundary error: mean of the two directed mean distances", "[perception][metrics]") {
  const auto a = circle(64, 0.10, Eigen::Vector3d::Zero());
  const auto b = circle(64, 0.11, Eigen::Vector3d::Zero());
  CHECK(ap::boundary_error(a, b) == Approx(0.01).margin(2e-4));
  CHECK(ap::boundary_error(a, a) == Approx(0.0).margin(1e-12));
  CHECK_THROWS_AS(ap::boundary_error(a, abcm::Points3<double>(3, 0)), std::invalid_argument);
}

TEST_CASE("tracker follows a moving rim in synthetic clouds without allocating",
          "[perception][tracker]") {
  // Rim (inner edge of an annulus) 10 cm above a table, camera frame = model frame.
  Eigen::Vector3d c(0.0, 0.0, 1.0);
  auto garment = rim_garment(0.08, c);
  ap::TrackerSettings<double> s;
  ap::Tracker<double> tracker(s);
  long allocations_late = 0;
  for (int f = 0; f < 24; ++f) {
    c += Eigen::Vector3d(0.006, 0.003, 0.0);  // 6.7 mm per frame
    const auto xyzf = abcm_test::render({{c, Eigen::Vector3d::UnitZ(), 0.08, 0.16}}, 1.1, 640, 480,
                                        0.0015, unsigned(10 + f));
    const Eigen::Matrix<double, 3, Eigen::Dynamic> xyz = xyzf.cast<double>();
    const auto cloud = ap::OrganizedCloud<double>::from_packed(xyz, 640, 480);
    const long before = g_allocations.load();
    const auto& d = tracker.track(garment, cloud);
    if (f >= 2) allocations_late += g_allocations.load() - before;
    REQUIRE(d.openings.size() == 1);
    CHECK(d.openings[0].edge_points >= 100);
    CHECK_FALSE(d.openings[0].occluded);
    const double err = ap::boundary_error(garment.opening_points(0), circle(128, 0.08, c));
    CHECK(err < 0.003);
  }
  CHECK(allocations_late == 0);
  CHECK(garment.store().positions().allFinite());
}

TEST_CASE("tracker: NaN clouds and a fully occluded opening leave the model unchanged",
          "[perception][tracker]") {
  const Eigen::Vector3d c(0.0, 0.0, 1.0);
  auto garment = rim_garment(0.08, c);
  ap::Tracker<double> tracker;
  const abcm::Points3<double> before = garment.store().positions();

  Eigen::Matrix<double, 3, Eigen::Dynamic> nan_xyz(3, 640 * 480);
  nan_xyz.setConstant(std::numeric_limits<double>::quiet_NaN());
  const auto& d =
      tracker.track(garment, ap::OrganizedCloud<double>::from_packed(nan_xyz, 640, 480));
  CHECK(d.openings[0].edge_points == 0);
  CHECK_FALSE(d.openings[0].moved);
  CHECK(garment.store().positions().allFinite());
  CHECK((garment.store().positions() - before).cwiseAbs().maxCoeff() < 1e-9);

  // The rim shifted by 2 cm, but a hand (a disc at 0.6 m) covers it: not moved by vision.
  const Eigen::Vector3d moved = c + Eigen::Vector3d(0.02, 0, 0);
  const auto xyzf = abcm_test::render({{moved, Eigen::Vector3d::UnitZ(), 0.08, 0.16},
                                       {{0.0, 0.0, 0.6}, Eigen::Vector3d::UnitZ(), 0.0, 0.15}},
                                      1.1, 640, 480, 0.0015, 3);
  const Eigen::Matrix<double, 3, Eigen::Dynamic> xyz = xyzf.cast<double>();
  const auto& d2 = tracker.track(garment, ap::OrganizedCloud<double>::from_packed(xyz, 640, 480));
  CHECK(d2.openings[0].occluded);
  CHECK(d2.occluded_openings == 1);
  CHECK(d2.openings[0].occluded_points == 32);
  CHECK((garment.store().positions() - before).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("tracker: free space brings down an opening the camera sees through",
          "[perception][tracker]") {
  // The rim's cloth has fallen away: the model hangs 12 cm above an empty table. No edges
  // are within range, but every model point has the table behind it.
  const Eigen::Vector3d c(0.0, 0.0, 0.98);
  const double table = 1.1;
  const auto xyzf = abcm_test::render({}, table, 640, 480, 0.0015, 5);
  const Eigen::Matrix<double, 3, Eigen::Dynamic> xyz = xyzf.cast<double>();
  const auto cloud = ap::OrganizedCloud<double>::from_packed(xyz, 640, 480);
  auto run = [&](double margin, int frames) {
    auto garment = rim_garment(0.08, c);
    ap::TrackerSettings<double> s;
    s.free_space_margin = margin;
    ap::Tracker<double> tracker(s);
    int moved = 0;
    for (int f = 0; f < frames; ++f) {
      const auto& d = tracker.track(garment, cloud);
      CHECK(d.openings[0].edge_points < s.min_edge_points);
      moved += d.openings[0].free_space_moved;
    }
    CHECK(garment.store().positions().allFinite());
    return std::make_pair(abcm::mean_point(garment.opening_points(0)).z(), moved);
  };
  const auto [z_off, moved_off] = run(0.0, 6);
  CHECK(moved_off == 0);
  CHECK(z_off == Approx(c.z()).margin(1e-9));
  const auto [z_on, moved_on] = run(0.02, 6);
  CHECK(moved_on > 0);
  // half way per frame (the skeleton, still up, holds it back a little): at least 8 of the
  // 12 cm after 6 frames, and never behind the table
  CHECK(z_on > c.z() + 0.08);
  CHECK(z_on < table + 1e-6);
}

TEST_CASE("edge coverage: the fraction of a loop with an edge point within the radius",
          "[perception][metrics]") {
  const auto loop = circle(8, 0.10, Eigen::Vector3d::Zero());
  abcm::Points3<double> edges(3, 3);
  edges.col(0) = loop.col(0) + Eigen::Vector3d(0.005, 0, 0);  // covers vertex 0
  edges.col(1) = loop.col(4) + Eigen::Vector3d(0, 0, 0.009);  // covers vertex 4
  edges.col(2) = loop.col(2) + Eigen::Vector3d(0, 0, 0.02);   // too far from vertex 2
  CHECK(ap::edge_coverage(loop, edges, 0.01) == Approx(2.0 / 8.0));
  CHECK(ap::edge_coverage(loop, edges, 0.03) == Approx(3.0 / 8.0));
  edges(0, 0) = std::numeric_limits<double>::quiet_NaN();  // skipped, not a crash
  CHECK(ap::edge_coverage(loop, edges, 0.01) == Approx(1.0 / 8.0));
  CHECK(ap::edge_coverage(loop, abcm::Points3<double>(3, 0), 0.01) == 0.0);
  CHECK(ap::edge_coverage(loop, loop, 1e-9) == 1.0);
  CHECK_THROWS_AS(ap::edge_coverage(abcm::Points3<double>(3, 0), edges, 0.01),
                  std::invalid_argument);
  CHECK_THROWS_AS(ap::edge_coverage(loop, edges, 0.0), std::invalid_argument);
}

TEST_CASE("solver: the first violation of a writhe bound allocates nothing",
          "[perception][allocation]") {
  // A coil of two turns on a torus (an unknot with |Wr| near 1): the bound 0.25 is violated.
  const abcm::Index n = 48;
  abcm::Points3<double> x(3, n);
  for (abcm::Index k = 0; k < n; ++k) {
    const double t = 4 * EIGEN_PI * double(k) / double(n);
    const double r = 1 + 0.3 * std::cos(0.5 * t);
    x.col(k) << r * std::cos(t), r * std::sin(t), 0.3 * std::sin(0.5 * t);
  }
  abcm::VecX<double> w = abcm::VecX<double>::Ones(n);
  // a fresh thread: no earlier test has grown its thread-local scratch
  long allocations = -1;
  double violation = 0;
  std::thread([&] {
    abcm::Solver<abcm::WritheConstraint<double>> solver;
    abcm::WritheConstraint<double> c;
    c.first = 0;
    c.count = n;
    solver.add(c);  // sizes the scratch of this thread
    const long before = abcm_test::allocation_count();
    violation = solver.constraints<abcm::WritheConstraint<double>>()[0].project(x, w).violation;
    allocations = abcm_test::allocation_count() - before;
  }).join();
  CHECK(violation > 0.5);
  CHECK(allocations == 0);
  CHECK(x.allFinite());
}
