// SPDX-License-Identifier: BSD-3-Clause
/// @file arrays.hpp
/// @brief numpy arrays as abcm's Eigen types and back, for the Python bindings: point sets of
/// shape (n, 3) or (3, n) viewed in place (any strides), results as (n, 3) arrays, and the
/// checks that turn bad input into a clear Python exception (TypeError for a wrong dtype,
/// ValueError for a wrong shape or a NaN where none is allowed).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <abcm/core/config.hpp>
#include <cstring>
#include <string>
#include <type_traits>

namespace abcm::python {

namespace py = pybind11;

/// A 3 x n view of numpy memory with any (element) strides.
template <class S>
using PointsMap = Eigen::Map<const Eigen::Matrix<S, 3, Eigen::Dynamic>, 0,
                             Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;

/// @brief A point set given from Python: the array (kept alive) and its layout as a 3 x n
/// matrix of float or double.
struct PointsArg {
  py::array array;      ///< the array (the caller's, or a converted copy of a list)
  bool single = false;  ///< float32 (else float64)
  Index n = 0;          ///< number of points
  Index outer = 0;      ///< elements from one point to the next
  Index inner = 0;      ///< elements from x to y of a point
  std::string what;     ///< name used in error messages
};

/// @brief Raises TypeError unless `a` holds float32 or float64 values.
inline bool is_single(const py::array& a, const std::string& what) {
  if (a.dtype().is(py::dtype::of<float>())) return true;
  if (a.dtype().is(py::dtype::of<double>())) return false;
  throw py::type_error(what + ": expected float32 or float64 values, got dtype " +
                       std::string(py::str(a.dtype())));
}

/// @brief `obj` (an array, or anything numpy converts, e.g. a list of lists) as a point set of
/// shape (n, 3) (a point per row; (3, 3) is read this way too) or (3, n) (a point per
/// column), without copying an array. Raises ValueError for another shape, fewer than
/// `min_points` points, or (with `finite`) a NaN or infinite coordinate.
inline PointsArg points_arg(const py::handle& obj, const std::string& what, Index min_points = 1,
                            bool finite = true) {
  PointsArg p;
  p.what = what;
  p.array = py::array::ensure(obj);
  if (!p.array) throw py::type_error(what + ": expected an array of points");
  if (p.array.dtype().kind() == 'i' || p.array.dtype().kind() == 'u')
    p.array = py::array_t<double, py::array::forcecast>::ensure(p.array);  // integers are exact
  p.single = is_single(p.array, what);
  const auto shape = [&](int d) { return Index(p.array.shape(d)); };
  if (p.array.ndim() != 2 || (shape(1) != 3 && shape(0) != 3))
    throw py::value_error(what + ": expected an array of shape (n, 3) or (3, n), got " +
                          std::string(py::str(p.array.attr("shape"))));
  const Index item = Index(p.array.itemsize());
  bool strided_ok = true;
  for (int d = 0; d < 2; ++d)
    strided_ok = strided_ok && p.array.strides(d) >= 0 && p.array.strides(d) % item == 0;
  if (!strided_ok)  // negative or odd strides: a contiguous copy
    p.array = py::array::ensure(py::module_::import("numpy").attr("ascontiguousarray")(p.array));
  const bool rows = shape(1) == 3;
  p.n = rows ? shape(0) : shape(1);
  p.outer = Index(p.array.strides(rows ? 0 : 1)) / item;
  p.inner = Index(p.array.strides(rows ? 1 : 0)) / item;
  if (p.n < min_points)
    throw py::value_error(what + ": needs at least " + std::to_string(min_points) +
                          " points, got " + std::to_string(p.n));
  if (finite) {
    const bool ok = p.single ? PointsMap<float>(static_cast<const float*>(p.array.data()), 3, p.n,
                                                {p.outer, p.inner})
                                   .allFinite()
                             : PointsMap<double>(static_cast<const double*>(p.array.data()), 3, p.n,
                                                 {p.outer, p.inner})
                                   .allFinite();
    if (!ok) throw py::value_error(what + ": contains NaN or infinite coordinates");
  }
  return p;
}

/// @brief Calls `f(map)` with the point set as a PointsMap<float> or PointsMap<double>.
template <class F>
decltype(auto) with_points(const PointsArg& p, F&& f) {
  if (p.single)
    return f(
        PointsMap<float>(static_cast<const float*>(p.array.data()), 3, p.n, {p.outer, p.inner}));
  return f(
      PointsMap<double>(static_cast<const double*>(p.array.data()), 3, p.n, {p.outer, p.inner}));
}

/// @brief A point set as `Points3<double>` (copied: for inputs the model keeps).
inline Points3<double> points3(const py::handle& obj, const std::string& what,
                               Index min_points = 1) {
  const PointsArg p = points_arg(obj, what, min_points, true);
  return with_points(p, [](const auto& m) { return Points3<double>(m.template cast<double>()); });
}

/// @brief A 3-vector from a sequence of 3 finite numbers. Raises ValueError otherwise.
inline Vec3<double> vec3(const py::handle& obj, const std::string& what) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (!a || a.size() != 3) throw py::value_error(what + ": expected 3 numbers");
  const Vec3<double> v(a.data()[0], a.data()[1], a.data()[2]);
  if (!v.allFinite()) throw py::value_error(what + ": contains NaN or infinity");
  return v;
}

/// @brief A 3 x n matrix as a new (n, 3) array (a point per row).
template <class Derived>
py::array_t<typename Derived::Scalar> rows_array(const Eigen::MatrixBase<Derived>& P) {
  using S = typename Derived::Scalar;
  py::array_t<S> out({py::ssize_t(P.cols()), py::ssize_t(3)});
  auto w = out.template mutable_unchecked<2>();
  for (Index i = 0; i < P.cols(); ++i)
    for (int d = 0; d < 3; ++d)
      w(i, d) = P(d, i);
  return out;
}

/// @brief (n, 3) view of `n` packed points at `data` (x, y, z per point), owned by `base`.
template <class S>
py::array_t<S> rows_view(S* data, Index n, const py::handle& base, bool writable = true) {
  py::array_t<S> a({py::ssize_t(n), py::ssize_t(3)},
                   {py::ssize_t(3 * sizeof(S)), py::ssize_t(sizeof(S))}, data, base);
  if (!writable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// A fixed-size Eigen vector or matrix as a new numpy array (vectors 1-D, matrices row-major).
template <class Derived>
py::array_t<typename Derived::Scalar> small_array(const Eigen::MatrixBase<Derived>& M) {
  using S = typename Derived::Scalar;
  if (M.cols() == 1) {
    py::array_t<S> out(py::ssize_t(M.rows()));
    for (Index i = 0; i < M.rows(); ++i)
      out.mutable_at(i) = M(i, 0);
    return out;
  }
  py::array_t<S> out({py::ssize_t(M.rows()), py::ssize_t(M.cols())});
  for (Index i = 0; i < M.rows(); ++i)
    for (Index j = 0; j < M.cols(); ++j)
      out.mutable_at(i, j) = M(i, j);
  return out;
}

/// @brief A 3 x 3 matrix from a (3, 3) array of finite numbers. Raises ValueError otherwise.
inline Eigen::Matrix3d mat3(const py::handle& obj, const std::string& what) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
    throw py::value_error(what + ": expected a (3, 3) array");
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      R(i, j) = a.at(i, j);
  if (!R.allFinite()) throw py::value_error(what + ": contains NaN or infinity");
  return R;
}

}  // namespace abcm::python
