// SPDX-License-Identifier: BSD-3-Clause
/// @file config.hpp
/// @brief Basic types and the overridable assertion macro of abcm.
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>

/// @def ABCM_ASSERT(cond, msg)
/// @brief Checks a programming error (a broken precondition, never bad user data).
///
/// Define `ABCM_ASSERT` before including any abcm header to route failures to
/// your own handler; by default a failure prints the message and aborts, and
/// `NDEBUG` does not turn it off. Bad user input is reported through return
/// statuses or exceptions instead.
#ifndef ABCM_ASSERT
#define ABCM_ASSERT(cond, msg)                                                            \
  do {                                                                                    \
    if (!(cond)) {                                                                        \
      std::fprintf(stderr, "abcm: assertion '%s' failed at %s:%d: %s\n", #cond, __FILE__, \
                   __LINE__, msg);                                                        \
      std::abort();                                                                       \
    }                                                                                     \
  } while (false)
#endif

namespace abcm {

/// Index of a particle (point) in a particle store.
using Index = Eigen::Index;

/// 3 x N matrix of points, one point per column.
template <class Scalar>
using Points3 = Eigen::Matrix<Scalar, 3, Eigen::Dynamic>;

/// A 3D vector.
template <class Scalar>
using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

/// A dynamic column vector.
template <class Scalar>
using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

namespace detail {
/// `T` in a context that takes no part in template argument deduction, so that
/// an Eigen expression converts to it (e.g. a `Vec3<Scalar>` parameter given `UnitZ()`).
template <class T>
struct NonDeducedHolder {
  using type = T;  ///< T itself
};
/// `T`, not deduced.
template <class T>
using NonDeduced = typename NonDeducedHolder<T>::type;

/// The smallest squared length abcm treats as non-zero (a segment, a normal).
/// Below it the quantity is degenerate and handled as a special case instead
/// of being divided by: 1e-12 (float, 1 um^2) or 1e-24 (double).
template <class Scalar>
constexpr Scalar tiny_squared_norm() {
  return sizeof(Scalar) <= 4 ? Scalar(1e-12) : Scalar(1e-24);
}
}  // namespace detail

}  // namespace abcm
