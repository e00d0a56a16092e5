// SPDX-License-Identifier: BSD-3-Clause
/// @file writhe_kernels.hpp
/// @brief Internals of writhe.hpp: the per-segment-pair solid angle, the fast
/// O(N^2) double-precision kernel and its thread-local workspace.
///
/// Notation. A closed polygon has points \f$ p_0 \dots p_{N-1} \f$ and segments
/// \f$ a_k = p_{k+1} - p_k \f$ (\f$ p_N = p_0 \f$). For segments i and j the
/// Gauss integral of Eq. (11) over the pair, \f$ I_{ij} = \int_0^1\!\int_0^1
/// (a_i \times a_j) \cdot \frac{r_1 - r_2}{|r_1 - r_2|^3} ds\,dt \f$, is minus
/// the solid angle under which the origin sees the parallelogram \f$ \{ r_2 -
/// r_1 \} \f$ with corners \f$ A = p_j - p_i \f$, \f$ B = p_{j+1} - p_i \f$,
/// \f$ C = p_{j+1} - p_{i+1} \f$, \f$ D = p_j - p_{i+1} \f$ (oriented by \f$
/// a_i \times a_j \f$). Split into the triangles ABC and ACD, each solid angle
/// is given by van Oosterom and Strackee, \f$ \tan\frac{\Omega}{2} = \frac{A
/// \cdot (B \times C)}{|A||B||C| + (A \cdot B)|C| + (A \cdot C)|B| + (B \cdot
/// C)|A|} \f$; both triangles have the same triple product \f$ T = A \cdot (a_i
/// \times a_j) \f$, so \f$ I_{ij} = -2[\mathrm{atan2}(T, x_1) +
/// \mathrm{atan2}(T, x_2)] = -2 \arg((x_1 + iT)(x_2 + iT)) \f$ (exact: both
/// half angles have the sign of T and their sum lies in \f$ (-\pi, \pi) \f$ for
/// a pair that does not intersect). Then \f$ Wr = \frac{1}{4\pi}\sum_{i \ne j}
/// I_{ij} = \frac{1}{2\pi}\sum_{i<j} I_{ij} \f$ (adjacent pairs are coplanar
/// and give 0).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "../../config.hpp"

namespace abcm {
namespace detail {

/// @brief Half of the (signed) solid angle \f$ -I/2 \f$ of one segment pair,
/// from the corner vectors A, B, C, D of its parallelogram (generic scalar:
/// works with automatic-differentiation types; uses two atan2 calls).
template <class S>
S pair_half_solid_angle(const Vec3<S>& A, const Vec3<S>& B, const Vec3<S>& C, const Vec3<S>& D,
                        const Vec3<S>& ai, const Vec3<S>& aj) {
  using std::atan2;
  using std::sqrt;
  const S dA = sqrt(A.squaredNorm()), dB = sqrt(B.squaredNorm());
  const S dC = sqrt(C.squaredNorm()), dD = sqrt(D.squaredNorm());
  // Segments sharing a point (a zero-length segment between them) are coplanar.
  const S tiny = S(1e-12) * (dA + dB + dC + dD);
  if (!(dA > tiny && dB > tiny && dC > tiny && dD > tiny)) return S(0);
  const S T = A.dot(ai.cross(aj));
  const S x1 = dA * dB * dC + A.dot(B) * dC + A.dot(C) * dB + B.dot(C) * dA;
  const S x2 = dA * dC * dD + A.dot(C) * dD + A.dot(D) * dC + C.dot(D) * dA;
  return atan2(T, x1) + atan2(T, x2);
}

/// @brief Reference O(N^2) writhe for any scalar type (two atan2 per pair).
/// @param Q 3 x N points (already centred and scaled by the caller, or not).
template <class S, class Derived>
S writhe_generic(const Eigen::MatrixBase<Derived>& Q) {
  const Index n = Q.cols();
  S sum(0);
  for (Index i = 0; i + 2 < n; ++i) {
    const Vec3<S> pi = Q.col(i), pi1 = Q.col(i + 1);
    const Vec3<S> ai = pi1 - pi;
    const Index jmax = i == 0 ? n - 2 : n - 1;
    for (Index j = i + 2; j <= jmax; ++j) {
      const Vec3<S> pj = Q.col(j), pj1 = Q.col(j + 1 == n ? 0 : j + 1);
      const Vec3<S> aj = pj1 - pj;
      sum += pair_half_solid_angle<S>(pj - pi, pj1 - pi, pj1 - pi1, pj - pi1, ai, aj);
    }
  }
  // Wr = (1/2pi) sum_{i<j} I_ij with I_ij = -2 * (half angle sum).
  return -sum / S(EIGEN_PI);
}

/// Reusable buffers of the fast kernel (one per thread, grown on demand).
struct WritheWorkspace {
  std::vector<double> buffer;  ///< kernel rows
  std::vector<double> coords;  ///< centred, scaled coordinates (x, y, z with wrap-around)
  /// At least `count` doubles of `buffer`.
  double* reserve(std::size_t count) {
    if (buffer.size() < count) buffer.resize(count);
    return buffer.data();
  }
  /// At least `count` doubles of `coords`.
  double* reserve_coords(std::size_t count) {
    if (coords.size() < count) coords.resize(count);
    return coords.data();
  }
};

/// The calling thread's workspace (no allocation once it is large enough).
inline WritheWorkspace& writhe_workspace() {
  thread_local WritheWorkspace workspace;
  return workspace;
}

// The row kernel, compiled once per instruction set. For pair (i, j):
// T2 = 2 A . (a_i x a_j); x1, x2 = twice the van Oosterom-Strackee denominators
// of triangles ABC and ACD, every dot product by polarisation from squared
// distances; w = (x1 + i T)(x2 + i T) scaled to unit size (any positive scale
// keeps the argument). A pair whose segments share a point (a zero-length
// segment between them; distances relative to the unit RMS radius) is coplanar:
// the factor 1. Inputs: centred coordinates x, y, z (N + 1, point N = point 0),
// segment vectors ax, ay, az and squared lengths l2, squared distances s0 and
// distances d0 from p_i, s1 and d1 from p_{i+1}; output: the pair terms wr[j -
// j0] + i wi[j - j0] for j = j0 .. jmax.
// (__restrict parameters: GCC ignores restrict on local variables. Keep the
// body branch-free, selections as arithmetic masks: a std::min or a ?: on
// values made GCC 12 give up vectorising it, a 1.4x slowdown.)
#define ABCM_DETAIL_WRITHE_ROW_FUNCTION(ATTRIBUTES, NAME)                                    \
  ATTRIBUTES inline void NAME(                                                               \
      const double* __restrict x, const double* __restrict y, const double* __restrict z,    \
      const double* __restrict ax, const double* __restrict ay, const double* __restrict az, \
      const double* __restrict l2, const double* __restrict s0, const double* __restrict d0, \
      const double* __restrict s1, const double* __restrict d1, double* __restrict wr,       \
      double* __restrict wi, Index i, Index j0, Index jmax) {                                \
    const double xi = x[i], yi = y[i], zi = z[i];                                            \
    const double aix = ax[i], aiy = ay[i], aiz = az[i], li = l2[i];                          \
    for (Index j = j0; j <= jmax; ++j) {                                                     \
      const double Ax = x[j] - xi, Ay = y[j] - yi, Az = z[j] - zi;                           \
      const double cx = aiy * az[j] - aiz * ay[j];                                           \
      const double cy = aiz * ax[j] - aix * az[j];                                           \
      const double cz = aix * ay[j] - aiy * ax[j];                                           \
      const double T2 = 2.0 * (Ax * cx + Ay * cy + Az * cz);                                 \
      const double sA = s0[j], sB = s0[j + 1], sC = s1[j + 1], sD = s1[j];                   \
      const double dA = d0[j], dB = d0[j + 1], dC = d1[j + 1], dD = d1[j];                   \
      const double lj = l2[j];                                                               \
      const double AB = sA + sB - lj, CD = sC + sD - lj;                                     \
      const double AD = sA + sD - li, BC = sB + sC - li;                                     \
      const double AC = sB + sD - li - lj;                                                   \
      const double x1 = 2.0 * dA * dB * dC + AB * dC + AC * dB + BC * dA;                    \
      const double x2 = 2.0 * dA * dC * dD + AC * dD + AD * dC + CD * dA;                    \
      const double re = x1 * x2 - T2 * T2;                                                   \
      const double im = T2 * (x1 + x2);                                                      \
      const double scale = std::abs(re) + std::abs(im);                                      \
      const double inv = 1.0 / (scale + std::numeric_limits<double>::min());                 \
      const double dab = dA < dB ? dA : dB, dcd = dC < dD ? dC : dD;                         \
      const double apart = double((dab < dcd ? dab : dcd) > 1e-12);                          \
      wr[j - j0] = apart * (re * inv) + (1.0 - apart);                                       \
      wi[j - j0] = apart * (im * inv);                                                       \
    }                                                                                        \
  }

/// Pair terms of row i (segments j = j0 .. jmax) into wr, wi (portable build).
ABCM_DETAIL_WRITHE_ROW_FUNCTION(, writhe_row_terms)

// Multiplies the pair terms wr + i wi, k = 0 .. count - 1 (count a multiple of
// 8), into eight running complex products zr + i zi (lane k % 8), counting
// branch-cut crossings: a factor with positive argument (< pi) that takes a
// product from the upper to the lower half plane crossed the negative real axis
// (+2 pi), and conversely. Eight independent chains hide the latency of the
// complex multiply.
#define ABCM_DETAIL_WRITHE_PRODUCT_FUNCTION(ATTRIBUTES, NAME)                            \
  ATTRIBUTES inline void NAME(const double* __restrict wr, const double* __restrict wi,  \
                              Index count, double* __restrict zr, double* __restrict zi, \
                              double* __restrict wraps) {                                \
    double r[8], im[8], c[8];                                                            \
    for (int l = 0; l < 8; ++l) {                                                        \
      r[l] = zr[l];                                                                      \
      im[l] = zi[l];                                                                     \
      c[l] = wraps[l];                                                                   \
    }                                                                                    \
    for (Index k = 0; k < count; k += 8) {                                               \
      for (int l = 0; l < 8; ++l) {                                                      \
        const double br = wr[k + l], bi = wi[k + l];                                     \
        const double nr = r[l] * br - im[l] * bi;                                        \
        const double ni = r[l] * bi + im[l] * br;                                        \
        c[l] += double((im[l] >= 0.0) & (ni < 0.0) & (bi > 0.0)) -                       \
                double((im[l] < 0.0) & (ni >= 0.0) & (bi < 0.0));                        \
        r[l] = nr;                                                                       \
        im[l] = ni;                                                                      \
      }                                                                                  \
    }                                                                                    \
    for (int l = 0; l < 8; ++l) {                                                        \
      zr[l] = r[l];                                                                      \
      zi[l] = im[l];                                                                     \
      wraps[l] = c[l];                                                                   \
    }                                                                                    \
  }

/// The buffered factors into the running products (portable build).
ABCM_DETAIL_WRITHE_PRODUCT_FUNCTION(, writhe_row_product)

/// d[k] = sqrt(s[k]) for k < count (Eigen's vectorised sqrt: no errno check).
inline void sqrt_row(const double* s, double* d, Index count) {
  Eigen::Map<Eigen::ArrayXd>(d, count) = Eigen::Map<const Eigen::ArrayXd>(s, count).sqrt();
}

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(ABCM_NO_RUNTIME_DISPATCH) && !defined(__AVX2__)
#define ABCM_DETAIL_WRITHE_AVX2_DISPATCH 1
/// writhe_row_terms() compiled for AVX2 + FMA (chosen at run time when the CPU
/// has them).
ABCM_DETAIL_WRITHE_ROW_FUNCTION(__attribute__((target("avx2,fma"))), writhe_row_terms_avx2)
/// writhe_row_product() compiled for AVX2 + FMA.
ABCM_DETAIL_WRITHE_PRODUCT_FUNCTION(__attribute__((target("avx2,fma"))), writhe_row_product_avx2)
/// sqrt_row() with 256-bit vectors.
__attribute__((target("avx2,fma"))) inline void sqrt_row_avx2(const double* s, double* d,
                                                              Index count) {
  typedef double v4d __attribute__((vector_size(32)));
  Index k = 0;
  for (; k + 4 <= count; k += 4) {
    v4d v;
    __builtin_memcpy(&v, s + k, sizeof v);
    v = __builtin_ia32_sqrtpd256(v);
    __builtin_memcpy(d + k, &v, sizeof v);
  }
  for (; k < count; ++k)
    d[k] = std::sqrt(s[k]);
}
/// True when this CPU runs the AVX2 + FMA kernels.
inline bool writhe_use_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}
#endif

/// @brief Fast exact O(N^2) writhe in double precision.
///
/// `x, y, z` hold N + 1 coordinates (point N repeats point 0), centred and
/// scaled to unit RMS radius. For each i the pair terms \f$ w_{ij} = (x_1 +
/// iT)(x_2 + iT) \f$ of a row are computed in a vectorisable loop from
/// precomputed rows of squared distances (all dot products follow from them by
/// polarisation, e.g. \f$ A \cdot C = \frac{1}{2}(|B|^2 + |D|^2 - |a_i|^2 -
/// |a_j|^2) \f$), scaled to unit size, and multiplied into eight running
/// complex products whose branch-cut crossings are counted; eight atan2 calls
/// at the very end give \f$ \sum_{i<j} \arg w_{ij} \f$ exactly (no
/// transcendental call per pair). On x86 with GCC or Clang the two vectorised
/// loops are also compiled for AVX2 + FMA and chosen at run time (define
/// ABCM_NO_RUNTIME_DISPATCH to disable).
/// @return \f$ \sum_{i<j} (\text{half-angle sums}) \f$; Wr is \f$ -\f$ this \f$
/// / \pi \f$.
constexpr Index kHalfAngleLanes = 8;  ///< SIMD lanes the pair-term buffer is padded for
/// Capacity of the pair-term buffer of writhe_half_angle_sum() for N points.
inline Index half_angle_capacity(Index n) {
  return 2048 + n + kHalfAngleLanes;
}
/// Doubles of the workspace writhe_half_angle_sum() uses for N points.
inline std::size_t half_angle_workspace_size(Index n) {
  return 8 * (static_cast<std::size_t>(n) + 1) +
         2 * static_cast<std::size_t>(half_angle_capacity(n));
}

inline double writhe_half_angle_sum(const double* x, const double* y, const double* z, Index n) {
  if (n < 4) return 0.0;
  constexpr Index kLanes = kHalfAngleLanes;
  const std::size_t m = static_cast<std::size_t>(n) + 1;
  // Pair terms of consecutive rows are buffered and multiplied in one stream
  // (no per-row padding); the buffer is flushed when the next row might not
  // fit.
  const Index capacity = half_angle_capacity(n);
  double* base = writhe_workspace().reserve(half_angle_workspace_size(n));
  double* ax = base;
  double* ay = ax + m;
  double* az = ay + m;
  double* l2 = az + m;
  double* s0 = l2 + m;  // squared distances from p_i
  double* d0 = s0 + m;  // distances from p_i
  double* s1 = d0 + m;  // squared distances from p_{i+1}
  double* d1 = s1 + m;
  double* wr = d1 + m;  // buffered pair terms
  double* wi = wr + capacity;
  for (Index k = 0; k < n; ++k) {
    ax[k] = x[k + 1] - x[k];
    ay[k] = y[k + 1] - y[k];
    az[k] = z[k + 1] - z[k];
    l2[k] = ax[k] * ax[k] + ay[k] * ay[k] + az[k] * az[k];
  }
#ifdef ABCM_DETAIL_WRITHE_AVX2_DISPATCH
  const bool avx2 = writhe_use_avx2();
#endif
  // Squared distances and distances from point c to points j0 .. n.
  auto distance_row = [&](Index c, Index j0, double* s, double* d) {
    const double xc = x[c], yc = y[c], zc = z[c];
    for (Index j = j0; j <= n; ++j) {
      const double ex = x[j] - xc, ey = y[j] - yc, ez = z[j] - zc;
      s[j] = ex * ex + ey * ey + ez * ez;
    }
#ifdef ABCM_DETAIL_WRITHE_AVX2_DISPATCH
    if (avx2) return sqrt_row_avx2(s + j0, d + j0, n - j0 + 1);
#endif
    sqrt_row(s + j0, d + j0, n - j0 + 1);
  };
  // Eight running complex products and their branch-cut crossing counts.
  double zr[kLanes] = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  double zi[kLanes] = {};
  double wraps[kLanes] = {};
  Index used = 0;
  auto flush = [&] {
    for (; used % kLanes != 0; ++used) {  // identity factors up to a multiple of 8
      wr[used] = 1.0;
      wi[used] = 0.0;
    }
#ifdef ABCM_DETAIL_WRITHE_AVX2_DISPATCH
    if (avx2)
      writhe_row_product_avx2(wr, wi, used, zr, zi, wraps);
    else
#endif
      writhe_row_product(wr, wi, used, zr, zi, wraps);
    for (Index l = 0; l < kLanes; ++l) {  // keep the products near unit size
      const double s = std::abs(zr[l]) + std::abs(zi[l]);
      const double inv = 1.0 / (s + std::numeric_limits<double>::min());
      zr[l] *= inv;
      zi[l] *= inv;
    }
    used = 0;
  };
  distance_row(0, 2, s0, d0);
  for (Index i = 0; i + 2 < n; ++i) {
    const Index j0 = i + 2;
    const Index jmax = i == 0 ? n - 2 : n - 1;
    if (used + (jmax - j0 + 1) + kLanes > capacity) flush();
    distance_row(i + 1, j0, s1, d1);
#ifdef ABCM_DETAIL_WRITHE_AVX2_DISPATCH
    if (avx2)
      writhe_row_terms_avx2(x, y, z, ax, ay, az, l2, s0, d0, s1, d1, wr + used, wi + used, i, j0,
                            jmax);
    else
#endif
      writhe_row_terms(x, y, z, ax, ay, az, l2, s0, d0, s1, d1, wr + used, wi + used, i, j0, jmax);
    used += jmax - j0 + 1;
    // Next row: p_{i+1} becomes p_i.
    std::swap(s0, s1);
    std::swap(d0, d1);
  }
  flush();
  double total = 0.0;
  for (Index l = 0; l < kLanes; ++l)
    total += std::atan2(zi[l], zr[l]) + 2.0 * double(EIGEN_PI) * wraps[l];
  return total;
}

}  // namespace detail
}  // namespace abcm
