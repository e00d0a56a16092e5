// SPDX-License-Identifier: BSD-3-Clause
// Converting garment geometries, parameters and whole garments between float and double.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <type_traits>

namespace {

template <class S>
using OtherScalar = std::conditional_t<std::is_same_v<S, float>, double, float>;

}  // namespace

TEMPLATE_TEST_CASE("garment geometry and parameters convert between scalars",
                   "[skeleton][garment][scalar]", float, double) {
  using S = TestType;
  using T = OtherScalar<S>;
  const auto geo = abcm::default_garment_geometry<S>(abcm::GarmentCategory::Pants);
  const abcm::GarmentGeometry<T> cast = geo.template cast<T>();
  REQUIRE(cast.openings.size() == geo.openings.size());
  REQUIRE(cast.branches.size() == geo.branches.size());
  CHECK(cast.category == geo.category);
  CHECK(cast.entry == geo.entry);
  for (std::size_t k = 0; k < geo.openings.size(); ++k) {
    CHECK(cast.openings[k].name == geo.openings[k].name);
    CHECK((cast.openings[k].loop.template cast<double>() -
           geo.openings[k].loop.template cast<double>())
              .cwiseAbs()
              .maxCoeff() < 1e-6);
    CHECK(cast.branches[k].cols() == geo.branches[k].cols());
  }
  abcm::GarmentParameters<S> p;
  p.abcm.smoothness = S(0.3);
  p.abcm.use_writhe = false;
  p.abcm.planarity_settings.compliance = S(1e-4);
  p.skeleton.bending_tolerance = S(0.7);
  p.skeleton.use_bending = false;
  p.attachment.alignment_tolerance = S(0.2);
  p.attachment.alignment_settings.strength = S(0.5);
  p.skeleton_inverse_mass = S(0.25);
  p.predict_skeleton = false;
  const abcm::GarmentParameters<T> q = p.template cast<T>();
  CHECK(q.abcm.smoothness == Approx(0.3));
  CHECK_FALSE(q.abcm.use_writhe);
  CHECK(q.abcm.planarity_settings.compliance == Approx(1e-4));
  CHECK(q.skeleton.bending_tolerance == Approx(0.7));
  CHECK_FALSE(q.skeleton.use_bending);
  CHECK(q.attachment.alignment_tolerance == Approx(0.2));
  CHECK(q.attachment.alignment_settings.strength == Approx(0.5));
  CHECK(q.skeleton_inverse_mass == Approx(0.25));
  CHECK_FALSE(q.predict_skeleton);
}

TEMPLATE_TEST_CASE("a garment converts with its state, pins and rest shape",
                   "[skeleton][garment][scalar]", float, double) {
  using S = TestType;
  using T = OtherScalar<S>;
  auto g = abcm::make_garment<S>(abcm::GarmentCategory::Pants);
  // deform: stretch the waist by 20 % about its centre, pin one waist point
  const abcm::Vec3<S> c = g.opening_center(0);
  auto waist = g.opening_points(0);
  waist = ((waist.colwise() - c) * S(1.2)).colwise() + c;
  const abcm::Index pinned = g.opening(0).component.first + 3;
  g.store().inverse_masses()(pinned) = S(0);
  const double violation = double(g.max_violation());
  REQUIRE(violation > 1e-3);  // the rest lengths are those before the stretch

  abcm::Garment<T> h = g.template cast<T>();
  REQUIRE(h.opening_count() == g.opening_count());
  CHECK(h.category() == g.category());
  CHECK(h.entry_index() == g.entry_index());
  for (abcm::Index k = 0; k < g.opening_count(); ++k) {
    CHECK(h.opening(k).name == g.opening(k).name);
    CHECK(h.opening(k).component.first == g.opening(k).component.first);
  }
  CHECK(h.store().size() == g.store().size());
  CHECK((h.store().positions().template cast<double>() -
         g.store().positions().template cast<double>())
            .cwiseAbs()
            .maxCoeff() < 1e-6);
  CHECK(h.store().inverse_masses()(pinned) == T(0));
  // same constraints with the same rest values: the same violation, then the same solve
  CHECK(double(h.max_violation()) == Approx(violation).epsilon(1e-3));
  CHECK(h.solver().size() == g.solver().size());
  const abcm::Vec3<S> pin_before = g.store().positions().col(pinned);
  g.solve();
  h.solve();
  CHECK((h.store().positions().template cast<double>() -
         g.store().positions().template cast<double>())
            .cwiseAbs()
            .maxCoeff() < 1e-3);
  CHECK((h.store().positions().col(pinned).template cast<double>() -
         pin_before.template cast<double>())
            .norm() < 1e-6);
  // and back
  const abcm::Garment<S> back = h.template cast<S>();
  CHECK(double(back.max_violation()) == Approx(double(h.max_violation())).margin(1e-5));
}
