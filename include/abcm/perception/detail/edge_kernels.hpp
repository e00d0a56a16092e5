// SPDX-License-Identifier: BSD-3-Clause
/// @file edge_kernels.hpp
/// @brief Row kernels of EdgeDetector: branch-free loops over contiguous pixels of one row
/// (restrict pointers, every operation unconditional, selects instead of branches), so that
/// the compiler vectorises them with the default x86-64 flags (SSE2). Neighbours are read
/// without bounds checks: the detector's buffers have a border of depth -infinity.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define ABCM_PERCEPTION_SSE2 1
#endif

namespace abcm::perception::detail {

/// Bits of EdgeDetector's per-pixel position relative to the table plane.
inline constexpr std::uint8_t kTableNear = 1;   ///< within the table band
inline constexpr std::uint8_t kTableAbove = 2;  ///< at least `contour_height` above the table
inline constexpr std::uint8_t kTableBelow = 4;  ///< below `contour_height`
/// Per-pixel switches of the score pass (from the pixel's parameter set).
inline constexpr std::uint8_t kDepthOn = 32;    ///< depth edges
inline constexpr std::uint8_t kMissingOn = 64;  ///< missing depth counts as an edge
inline constexpr std::uint8_t kNormalOn = 128;  ///< normal-angle edges

/// @brief The row kernels for one scalar type.
template <class Scalar>
struct EdgeKernels {
  /// Integer of the scalar's width (comparison masks of float and double lanes).
  using Mask = std::conditional_t<sizeof(Scalar) <= 4, std::int32_t, std::int64_t>;

  /// c ? a : b as bit operations. A floating-point `?:` after a comparison is a branch
  /// that GCC does not if-convert under its default -ftrapping-math; this vectorises.
  static Scalar pick(bool c, Scalar a, Scalar b) {
    Mask ia, ib;
    std::memcpy(&ia, &a, sizeof(Scalar));
    std::memcpy(&ib, &b, sizeof(Scalar));
    const Mask m = -Mask(c), r = (ia & m) | (ib & ~m);
    Scalar f;
    std::memcpy(&f, &r, sizeof(Scalar));
    return f;
  }
  /// c ? a : b for masks.
  static Mask pick(bool c, Mask a, Mask b) {
    const Mask m = -Mask(c);
    return (a & m) | (b & ~m);
  }

  /// Both parameter sets' values that the steps of a radius need ([0] general, [1] near table).
  struct StepParameters {
    Scalar rf[2];         ///< radius times focal length (pixels at depth 1 m)
    Scalar j0[2], j2[2];  ///< depth jump threshold j0 + j2 z^2
    Scalar max_step;      ///< largest step
    Scalar inv_focal;     ///< 1 / focal length
  };

  /// Points [a, b) of a row of xyz triples `stride` scalars apart (x at p[x * stride]),
  /// NaN unless all three are finite and z > 0.
  template <class In>
  static void fetch(const In* __restrict p, std::ptrdiff_t stride, Scalar* __restrict rx,
                    Scalar* __restrict ry, Scalar* __restrict rz, int a, int b) {
    const Scalar big = std::numeric_limits<Scalar>::max(),
                 none = std::numeric_limits<Scalar>::quiet_NaN();
    for (int x = a; x < b; ++x) {
      const In* q = p + std::ptrdiff_t(x) * stride;
      const Scalar px = Scalar(q[0]), py = Scalar(q[1]), pz = Scalar(q[2]);
      const bool fx = std::abs(px) <= big, fy = std::abs(py) <= big;  // finite (NaN: false)
      const bool fz = pz <= big, positive = pz > Scalar(0);
      const bool ok = fx & fy & fz & positive;
      rx[x] = pick(ok, px, none);
      ry[x] = pick(ok, py, none);
      rz[x] = pick(ok, pz, none);
    }
  }

  /// The depth-aware horizontal box sums of half width S in one pass, for columns whose
  /// window [x - S, x + S] is inside the row: as start_sums() and add_row_neighbour() for
  /// d = -S..S, in the same order.
  template <int S>
  static void box_sums(const Scalar* __restrict z, Scalar* __restrict sum, Scalar* __restrict cnt,
                       Scalar j0, Scalar j2, int a, int b) {
    for (int x = a; x < b; ++x) {
      const Scalar zc = z[x];
      const Scalar lim = j0 + j2 * zc * zc;
      Scalar s(0), c(0);
      for (int d = -S; d <= S; ++d) {
        const Scalar zj = z[x + d];
        const bool ok = std::abs(zj - zc) < lim;
        s += pick(ok, zj, Scalar(0));
        c += pick(ok, Scalar(1), Scalar(0));
      }
      sum[x] = s;
      cnt[x] = c;
    }
  }

  /// lim = j0 + j2 z^2 (the general depth jump); sum = cnt = 0.
  static void start_sums(const Scalar* __restrict z, Scalar* __restrict lim, Scalar* __restrict sum,
                         Scalar* __restrict cnt, Scalar j0, Scalar j2, int a, int b) {
    for (int x = a; x < b; ++x) {
      const Scalar zc = z[x];
      lim[x] = j0 + j2 * zc * zc;
      sum[x] = Scalar(0);
      cnt[x] = Scalar(0);
    }
  }

  /// Adds the neighbour at column offset d to the depth-aware horizontal box sums
  /// (neighbours farther than lim in depth, or without depth, are left out; NaN compares false).
  static void add_row_neighbour(const Scalar* __restrict z, const Scalar* __restrict lim,
                                Scalar* __restrict sum, Scalar* __restrict cnt, int d, int a,
                                int b) {
    for (int x = a; x < b; ++x) {
      const Scalar zj = z[x + d];
      const bool ok = std::abs(zj - z[x]) < lim[x];
      sum[x] += pick(ok, zj, Scalar(0));
      cnt[x] += pick(ok, Scalar(1), Scalar(0));
    }
  }

  /// Adds another row's horizontal sums (hs, hc) where its depth zj is close to zc.
  static void add_rows(const Scalar* __restrict zj, const Scalar* __restrict zc,
                       const Scalar* __restrict lim, const Scalar* __restrict hs,
                       const Scalar* __restrict hc, Scalar* __restrict sum, Scalar* __restrict cnt,
                       int a, int b) {
    for (int x = a; x < b; ++x) {
      const bool ok = std::abs(zj[x] - zc[x]) < lim[x];
      sum[x] += pick(ok, hs[x], Scalar(0));
      cnt[x] += pick(ok, hc[x], Scalar(0));
    }
  }

  /// Moves each point along its ray to the smoothed depth sum / cnt (NaN stays NaN).
  static void finish_smoothing(const Scalar* __restrict rx, const Scalar* __restrict ry,
                               const Scalar* __restrict zc, const Scalar* __restrict sum,
                               const Scalar* __restrict cnt, Scalar* __restrict X,
                               Scalar* __restrict Y, Scalar* __restrict Z, int a, int b) {
    for (int x = a; x < b; ++x) {
      const Scalar c = cnt[x], z = zc[x];
      const Scalar q = sum[x] / (c * z);
      const Scalar scale = pick(c > Scalar(0), q, Scalar(1));
      X[x] = rx[x] * scale;
      Y[x] = ry[x] * scale;
      Z[x] = z * scale;
    }
  }

  /// Table bits of each point: height h = n . (p - o); near |h| < band, above h >= ch,
  /// below h < ch (neither without depth).
  static void table_flags(const Scalar* __restrict X, const Scalar* __restrict Y,
                          const Scalar* __restrict Z, std::uint8_t* __restrict T, const Scalar* n,
                          const Scalar* o, Scalar band, Scalar ch, int a, int b) {
    const Scalar n0 = n[0], n1 = n[1], n2 = n[2], o0 = o[0], o1 = o[1], o2 = o[2];
    for (int x = a; x < b; ++x) {
      const Scalar h = n0 * (X[x] - o0) + n1 * (Y[x] - o1) + n2 * (Z[x] - o2);
      const int near = int(std::abs(h) < band) * kTableNear;
      const int above = int(h >= ch) * kTableAbove, below = int(h < ch) * kTableBelow;
      T[x] = std::uint8_t(near | above | below);
    }
  }

  /// Per pixel: the step K of a radius (rf / z rounded, in [1, max_step]; 0 without depth),
  /// the depth jump J of its parameter set and the depth limit L of neighbours at that step
  /// (J plus a 70 degree slope over K pixels).
  template <bool Table>
  static void steps(const Scalar* __restrict Z, const std::uint8_t* __restrict T,
                    const StepParameters& p, std::int32_t* __restrict K, Scalar* __restrict J,
                    Scalar* __restrict L, int a, int b) {
    const Scalar rf0 = p.rf[0], rf1 = p.rf[1], j00 = p.j0[0], j01 = p.j0[1];
    const Scalar j20 = p.j2[0], j21 = p.j2[1], ms = p.max_step, inv_focal = p.inv_focal;
    for (int x = a; x < b; ++x) {
      const Scalar z0 = Z[x];
      const bool near = Table && (T[x] & kTableNear) != 0;  // without a table: general
      const Scalar rf = pick(near, rf1, rf0), j0 = pick(near, j01, j00), j2 = pick(near, j21, j20);
      Scalar v = rf * (Scalar(1) / z0) + Scalar(0.5);
      v = pick(v >= Scalar(1), v, Scalar(1));  // also NaN
      v = pick(v <= ms, v, ms);
      const std::int32_t k = std::int32_t(v);
      const Scalar jmp = j0 + j2 * z0 * z0;
      K[x] = k & -std::int32_t(z0 > Scalar(0));
      J[x] = jmp;
      L[x] = jmp + Scalar(2.75) * Scalar(k) * z0 * inv_focal;
    }
  }

  /// Calls f(a, b, k) for runs [a, b) of pixels with the same step k; pixels without depth
  /// (step 0) join a neighbouring run.
  template <class F>
  static void for_runs(const std::int32_t* K, int a, int b, F&& f) {
    int x = a;
    while (x < b) {
      int e = x;
      while (e < b && K[e] == 0)
        ++e;
      const int k = e < b ? K[e] : 1;
#ifdef ABCM_PERCEPTION_SSE2
      // four steps at a time while all are k or 0
      const __m128i vk = _mm_set1_epi32(k), zero = _mm_setzero_si128();
      for (; e + 4 <= b; e += 4) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(K + e));
        const __m128i same = _mm_or_si128(_mm_cmpeq_epi32(v, vk), _mm_cmpeq_epi32(v, zero));
        if (_mm_movemask_epi8(same) != 0xFFFF) break;
      }
#endif
      while (e < b && (K[e] == k || K[e] == 0))
        ++e;
      f(x, e, k);
      x = e;
    }
  }

  /// Un-normalised normals (cross product of the vertical and horizontal differences at
  /// step k, centred or one-sided) into N, and their squared length into len (NaN when
  /// undefined: no consistent neighbour on an axis, or shorter than tiny).
  /// Pointers are at the row start; neighbours at +-k and +-kw (kw = k * width).
  static void normal_run(const Scalar* __restrict X, const Scalar* __restrict Y,
                         const Scalar* __restrict Z, const Scalar* __restrict L,
                         Scalar* __restrict NX, Scalar* __restrict NY, Scalar* __restrict NZ,
                         Scalar* __restrict len, std::ptrdiff_t k, std::ptrdiff_t kw, Scalar tiny,
                         int a, int b) {
    for (int x = a; x < b; ++x) {
      const Scalar z0 = Z[x], lim = L[x], x0 = X[x], y0 = Y[x];
      const Scalar zl = Z[x - k], zr = Z[x + k], zu = Z[x - kw], zd = Z[x + kw];
      const Scalar xl = X[x - k], xr = X[x + k], xu = X[x - kw], xd = X[x + kw];
      const Scalar yl = Y[x - k], yr = Y[x + k], yu = Y[x - kw], yd = Y[x + kw];
      const bool okl = std::abs(zl - z0) < lim, okr = std::abs(zr - z0) < lim;
      const bool oku = std::abs(zu - z0) < lim, okd = std::abs(zd - z0) < lim;
      const Scalar dx0 = pick(okr, xr, x0) - pick(okl, xl, x0);
      const Scalar dx1 = pick(okr, yr, y0) - pick(okl, yl, y0);
      const Scalar dx2 = pick(okr, zr, z0) - pick(okl, zl, z0);
      const Scalar dy0 = pick(okd, xd, x0) - pick(oku, xu, x0);
      const Scalar dy1 = pick(okd, yd, y0) - pick(oku, yu, y0);
      const Scalar dy2 = pick(okd, zd, z0) - pick(oku, zu, z0);
      const Scalar n0 = dy1 * dx2 - dy2 * dx1;
      const Scalar n1 = dy2 * dx0 - dy0 * dx2;
      const Scalar n2 = dy0 * dx1 - dy1 * dx0;
      const Scalar len2 = n0 * n0 + n1 * n1 + n2 * n2;
      const bool ok = (okl | okr) & (oku | okd) & (len2 > tiny);
      NX[x] = n0;
      NY[x] = n1;
      NZ[x] = n2;
      len[x] = pick(ok, len2, std::numeric_limits<Scalar>::quiet_NaN());
    }
  }

  /// v = 1 / sqrt(v) (correctly rounded division and square root, as the scalar code).
  static void inverse_sqrt(Scalar* v, int a, int b) {
    int x = a;
#ifdef ABCM_PERCEPTION_SSE2
    if constexpr (std::is_same_v<Scalar, float>) {
      const __m128 one = _mm_set1_ps(1.f);
      for (; x + 4 <= b; x += 4)
        _mm_storeu_ps(v + x, _mm_div_ps(one, _mm_sqrt_ps(_mm_loadu_ps(v + x))));
    } else if constexpr (std::is_same_v<Scalar, double>) {
      const __m128d one = _mm_set1_pd(1.0);
      for (; x + 2 <= b; x += 2)
        _mm_storeu_pd(v + x, _mm_div_pd(one, _mm_sqrt_pd(_mm_loadu_pd(v + x))));
    }
#endif
    for (; x < b; ++x)
      v[x] = Scalar(1) / std::sqrt(v[x]);
  }

  /// N *= inv (inv = 1 / |N|), negated where N points away from the camera.
  static void orient_normals(const Scalar* __restrict X, const Scalar* __restrict Y,
                             const Scalar* __restrict Z, const Scalar* __restrict inv_len,
                             Scalar* __restrict NX, Scalar* __restrict NY, Scalar* __restrict NZ,
                             int a, int b) {
    for (int x = a; x < b; ++x) {
      const Scalar n0 = NX[x], n1 = NY[x], n2 = NZ[x];
      const Scalar inv = inv_len[x];
      const bool away = n0 * X[x] + n1 * Y[x] + n2 * Z[x] > Scalar(0);
      const Scalar s = pick(away, -inv, inv);
      NX[x] = n0 * s;
      NY[x] = n1 * s;
      NZ[x] = n2 * s;
    }
  }

  /// Per pixel of a row: the switches and label bits of its parameter set (`on[1]` near the
  /// table, `on[0]` elsewhere), plus `contour_bit` where it is above the contour height with
  /// a 4-neighbour below it (near the table only). T is at the row start, its rows `w` apart.
  /// (Bytes only, so that it vectorises 16 pixels at a time.)
  static void score_flags(const std::uint8_t* __restrict T, std::ptrdiff_t w,
                          const std::uint8_t on[2], std::uint8_t contour_bit,
                          std::uint8_t* __restrict F, int a, int b) {
    const std::uint8_t g = on[0], n = on[1];
    for (int x = a; x < b; ++x) {
      const std::uint8_t t = T[x];
      const std::uint8_t nb = std::uint8_t(T[x - 1] | T[x + 1] | T[x - w] | T[x + w]);
      const std::uint8_t near = std::uint8_t(-(t & kTableNear));
      const std::uint8_t above = std::uint8_t(-((t & kTableAbove) >> 1));
      const std::uint8_t below = std::uint8_t(-((nb & kTableBelow) >> 2));
      F[x] = std::uint8_t((n & near) | (g & ~near) | (contour_bit & near & above & below));
    }
  }

  /// m = f (zero-extended).
  static void widen(const std::uint8_t* __restrict f, Mask* __restrict m, int a, int b) {
    for (int x = a; x < b; ++x)
      m[x] = Mask(f[x]);
  }

  /// Label bits of the score pass and the normal-angle score (smallest cosine between the
  /// pixel's normal and those of its neighbours at step k with consistent depth) with its
  /// axis (0 horizontal, 1 vertical). Z and N at the row start, rows `w` apart; J, L the
  /// jump and limit of the pixel, F its flags; S, A, LAB the outputs.
  static void score_run(const Scalar* __restrict Z, const Scalar* __restrict NX,
                        const Scalar* __restrict NY, const Scalar* __restrict NZ,
                        const Scalar* __restrict L, const Scalar* __restrict J,
                        const Mask* __restrict F, std::ptrdiff_t w, std::ptrdiff_t k,
                        Scalar* __restrict S, Mask* __restrict A, Mask* __restrict LAB,
                        Mask label_bits, Mask normal_bit, Mask depth_bit, int a, int b) {
    const std::ptrdiff_t kw = k * w, w2 = 2 * w;
    for (int x = a; x < b; ++x) {
      const Scalar z0 = Z[x], jmp = J[x], lim = L[x];
      const Mask f = pick(z0 > Scalar(0), F[x], Mask(0));
      const bool missing = (f & kMissingOn) != 0;
      // Discontinuity test at two pixels. A neighbour without depth makes an edge only when
      // the pixel between is missing too (isolated dropouts are no silhouettes). Beyond the
      // image border (depth -inf) there is no edge, and a pixel one from the border has
      // neither neighbour on that side.
      const Scalar border = -std::numeric_limits<Scalar>::infinity();
      auto is_edge = [&](Scalar zn, Scalar zn1) {
        const bool out = zn == border;
        zn1 = pick(out, border, zn1);
        return (zn - z0 > jmp) | (zn1 - z0 > jmp) |
               (missing & !out & !(zn > Scalar(0)) & !(zn1 > Scalar(0)));
      };
      const bool depth =
          ((f & kDepthOn) != 0) & (is_edge(Z[x - 2], Z[x - 1]) | is_edge(Z[x + 2], Z[x + 1]) |
                                   is_edge(Z[x - w2], Z[x - w]) | is_edge(Z[x + w2], Z[x + w]));
      const Scalar n0 = NX[x], n1 = NY[x], n2 = NZ[x];
      Scalar score(1);
      Mask axis = 0;
      // neighbours in the order left, right, up, down; the first smallest cosine wins
      auto compare = [&](Scalar zj, Scalar mx, Scalar my, Scalar mz, Mask q) {
        const bool ok = std::abs(zj - z0) < lim;
        const Scalar c = n0 * mx + n1 * my + n2 * mz;
        const bool lower = ok & (c < score);  // NaN normals compare false
        score = pick(lower, c, score);
        axis = pick(lower, q, axis);
      };
      compare(Z[x - k], NX[x - k], NY[x - k], NZ[x - k], 0);
      compare(Z[x + k], NX[x + k], NY[x + k], NZ[x + k], 0);
      compare(Z[x - kw], NX[x - kw], NY[x - kw], NZ[x - kw], 1);
      compare(Z[x + kw], NX[x + kw], NY[x + kw], NZ[x + kw], 1);
      const bool normal = (f & kNormalOn) != 0;
      S[x] = pick(normal, score, Scalar(1));
      A[x] = pick(normal, axis, Mask(0));
      LAB[x] =
          (f & label_bits) | pick(n0 == n0, normal_bit, Mask(0)) | pick(depth, depth_bit, Mask(0));
    }
  }

  /// out = m (the low byte).
  static void narrow(const Mask* __restrict m, std::uint8_t* __restrict out, int a, int b) {
    for (int x = a; x < b; ++x)
      out[x] = std::uint8_t(m[x]);
  }
};

}  // namespace abcm::perception::detail
