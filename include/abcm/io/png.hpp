// SPDX-License-Identifier: BSD-3-Clause
/// @file png.hpp
/// @brief PNG reading and writing (zlib): 8-bit colour and gray, 16-bit depth in millimetres.
///
/// Reading accepts every standard PNG: colour types gray, gray + alpha, RGB,
/// RGBA and palette; bit depths 1, 2, 4, 8, 16; interlaced (Adam7) or not.
/// Every chunk's CRC is checked, sizes are limited, and truncated or corrupt
/// data, unknown critical chunks and out-of-range palette indices are rejected
/// with an IoError naming the file and the problem. Ancillary chunks (gAMA,
/// tEXt, ...) are skipped; tRNS is applied to palette images only.
///
/// Writing produces 8- or 16-bit gray, gray + alpha, RGB or RGBA, with
/// per-row adaptive filtering.
#pragma once

#include <zlib.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../core/config.hpp"
#include "error.hpp"
#include "limits.hpp"

namespace abcm {
namespace io {

/// @brief An image with interleaved channels, rows top to bottom, pixels left to right:
/// sample (x, y, c) is `data[(y * width + x) * channels + c]`.
/// @tparam T std::uint8_t or std::uint16_t.
template <class T>
struct Image {
  /// Width in pixels.
  Index width = 0;
  /// Height in pixels.
  Index height = 0;
  /// Channels per pixel: 1 gray, 2 gray + alpha, 3 RGB, 4 RGBA.
  int channels = 0;
  /// width * height * channels samples.
  std::vector<T> data;

  /// An empty image.
  Image() = default;
  /// @brief An image filled with `fill`.
  Image(Index w, Index h, int c, T fill = T(0))
      : width(w), height(h), channels(c), data(static_cast<std::size_t>(w * h * c), fill) {}

  /// Sample c of pixel (x, y).
  T& operator()(Index x, Index y, int c = 0) {
    return data[static_cast<std::size_t>((y * width + x) * channels + c)];
  }
  /// Sample c of pixel (x, y).
  const T& operator()(Index x, Index y, int c = 0) const {
    return data[static_cast<std::size_t>((y * width + x) * channels + c)];
  }
};

/// 8 bits per sample (colour images).
using Image8 = Image<std::uint8_t>;
/// 16 bits per sample (depth images in millimetres).
using Image16 = Image<std::uint16_t>;

/// @brief The header (IHDR) of a PNG file.
struct PngHeader {
  /// Width in pixels.
  Index width = 0;
  /// Height in pixels.
  Index height = 0;
  /// Bits per sample (per palette index for palette images): 1, 2, 4, 8 or 16.
  int bit_depth = 0;
  /// PNG colour type: 0 gray, 2 RGB, 3 palette, 4 gray + alpha, 6 RGBA.
  int color_type = 0;
  /// Adam7 interlacing.
  bool interlaced = false;
  /// Samples per pixel as stored (palette: 1 index).
  int stored_channels() const {
    return color_type == 2 ? 3 : color_type == 4 ? 2 : color_type == 6 ? 4 : 1;
  }
};

namespace detail {

inline std::uint32_t png_be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

inline void png_put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(std::uint8_t(v >> 24));
  out.push_back(std::uint8_t(v >> 16));
  out.push_back(std::uint8_t(v >> 8));
  out.push_back(std::uint8_t(v));
}

inline const std::array<std::uint8_t, 8>& png_signature() {
  static const std::array<std::uint8_t, 8> sig = {137, 80, 78, 71, 13, 10, 26, 10};
  return sig;
}

/// The Paeth predictor of the PNG specification.
inline std::uint8_t png_paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return std::uint8_t(a);
  if (pb <= pc) return std::uint8_t(b);
  return std::uint8_t(c);
}

/// The chunks of a PNG before decoding: header, palette, and where the IDAT data lie.
struct PngChunks {
  PngHeader header;
  std::vector<std::array<std::uint8_t, 4>> palette;  // RGBA
  bool palette_has_alpha = false;
  std::vector<std::pair<const std::uint8_t*, std::size_t>> idat;  // in the caller's buffer
  std::size_t idat_bytes = 0;
};

/// Undoes the filter of one row in place (`prev`: the previous row, zeros for the first).
inline void png_unfilter_row(std::uint8_t filter, std::uint8_t* cur, const std::uint8_t* prev,
                             std::size_t row_bytes, std::size_t bpp, const std::string& source,
                             Index y) {
  switch (filter) {
    case 0:
      break;
    case 1:
      for (std::size_t i = bpp; i < row_bytes; ++i)
        cur[i] = std::uint8_t(cur[i] + cur[i - bpp]);
      break;
    case 2:
      for (std::size_t i = 0; i < row_bytes; ++i)
        cur[i] = std::uint8_t(cur[i] + prev[i]);
      break;
    case 3:
      for (std::size_t i = 0; i < row_bytes; ++i) {
        const int left = i >= bpp ? cur[i - bpp] : 0;
        cur[i] = std::uint8_t(cur[i] + ((left + prev[i]) >> 1));
      }
      break;
    case 4:
      for (std::size_t i = 0; i < row_bytes; ++i) {
        const int left = i >= bpp ? cur[i - bpp] : 0;
        const int up_left = i >= bpp ? prev[i - bpp] : 0;
        cur[i] = std::uint8_t(cur[i] + png_paeth(left, prev[i], up_left));
      }
      break;
    default:
      throw IoError(source, "invalid PNG filter type " + std::to_string(filter) + " in row " +
                                std::to_string(y));
  }
}

/// @brief Parses the chunks of a PNG held in memory (CRCs, order, header, palette).
/// @throws IoError naming source for a malformed file or an image beyond limits.max_pixels.
inline PngChunks png_parse(const std::uint8_t* data, std::size_t size, const std::string& source,
                           const ReadLimits& limits, bool header_only = false) {
  const auto& sig = png_signature();
  if (size < 8 || !std::equal(sig.begin(), sig.end(), data))
    throw IoError(source, "not a PNG file (bad signature)");
  PngChunks d;
  PngHeader& h = d.header;
  bool have_header = false, have_end = false, idat_done = false, have_idat = false;
  const std::uint8_t* trns = nullptr;
  std::size_t trns_size = 0;
  std::size_t pos = 8;
  while (pos < size) {
    if (size - pos < 12)
      throw IoError(source, "truncated PNG chunk at byte " + std::to_string(pos));
    const std::uint32_t length = png_be32(data + pos);
    const std::uint8_t* type = data + pos + 4;
    const std::string name(reinterpret_cast<const char*>(type), 4);
    for (const char c : name)
      if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')))
        throw IoError(source, "invalid PNG chunk type at byte " + std::to_string(pos));
    if (length > 0x7fffffffu || length > size - pos - 12)
      throw IoError(source, "PNG chunk " + name + " at byte " + std::to_string(pos) + " of " +
                                std::to_string(length) +
                                " bytes runs past the end of the file (truncated?)");
    const std::uint8_t* body = type + 4;
    const std::uint32_t stored_crc = png_be32(body + length);
    const std::uint32_t crc =
        static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), type, length + 4));
    if (crc != stored_crc)
      throw IoError(source,
                    "CRC mismatch in PNG chunk " + name + " at byte " + std::to_string(pos));
    pos += 12 + std::size_t(length);

    if (!have_header && name != "IHDR") throw IoError(source, "PNG does not start with IHDR");
    if (name == "IHDR") {
      if (have_header) throw IoError(source, "duplicate IHDR chunk");
      if (length != 13)
        throw IoError(source, "IHDR chunk has length " + std::to_string(length) + ", expected 13");
      have_header = true;
      const std::uint32_t w = png_be32(body), hh = png_be32(body + 4);
      h.bit_depth = body[8];
      h.color_type = body[9];
      if (w == 0 || hh == 0 || w > 0x7fffffffu || hh > 0x7fffffffu)
        throw IoError(source, "invalid PNG size " + std::to_string(w) + " x " + std::to_string(hh));
      h.width = Index(w);
      h.height = Index(hh);
      const int bd = h.bit_depth, ct = h.color_type;
      const bool ok = (ct == 0 && (bd == 1 || bd == 2 || bd == 4 || bd == 8 || bd == 16)) ||
                      (ct == 3 && (bd == 1 || bd == 2 || bd == 4 || bd == 8)) ||
                      ((ct == 2 || ct == 4 || ct == 6) && (bd == 8 || bd == 16));
      if (!ok)
        throw IoError(source, "invalid PNG colour type " + std::to_string(ct) + " with bit depth " +
                                  std::to_string(bd));
      if (body[10] != 0)
        throw IoError(source, "unknown PNG compression method " + std::to_string(body[10]));
      if (body[11] != 0)
        throw IoError(source, "unknown PNG filter method " + std::to_string(body[11]));
      if (body[12] > 1)
        throw IoError(source, "unknown PNG interlace method " + std::to_string(body[12]));
      h.interlaced = body[12] == 1;
      check_limit(source,
                  "PNG image of " + std::to_string(w) + " x " + std::to_string(hh) + ": pixels",
                  std::uint64_t(w) * hh, limits.max_pixels, "max_pixels");
      if (header_only) return d;
    } else if (name == "PLTE") {
      if (length == 0 || length % 3 != 0 || length / 3 > 256)
        throw IoError(source, "invalid PLTE chunk length " + std::to_string(length));
      if (have_idat) throw IoError(source, "PLTE chunk after IDAT");
      d.palette.resize(length / 3);
      for (std::size_t i = 0; i < d.palette.size(); ++i)
        d.palette[i] = {body[3 * i], body[3 * i + 1], body[3 * i + 2], 255};
    } else if (name == "tRNS") {
      trns = body;
      trns_size = length;
    } else if (name == "IDAT") {
      if (idat_done) throw IoError(source, "IDAT chunks are not consecutive");
      have_idat = true;
      if (length > 0) d.idat.emplace_back(body, std::size_t(length));
      d.idat_bytes += length;
    } else if (name == "IEND") {
      have_end = true;
      break;
    } else if (name[0] >= 'A' && name[0] <= 'Z') {
      throw IoError(source, "unsupported critical PNG chunk " + name);
    }
    if (have_idat && name != "IDAT") idat_done = true;
  }
  if (!have_header) throw IoError(source, "PNG has no IHDR chunk");
  if (!have_idat) throw IoError(source, "PNG has no IDAT chunk (no image data)");
  if (!have_end) throw IoError(source, "PNG has no IEND chunk (truncated file?)");
  if (h.color_type == 3) {
    if (d.palette.empty()) throw IoError(source, "palette PNG without PLTE chunk");
    if (trns_size > d.palette.size()) throw IoError(source, "tRNS chunk longer than the palette");
    for (std::size_t i = 0; i < trns_size; ++i)
      d.palette[i][3] = trns[i];
    d.palette_has_alpha = trns_size > 0;
  }
  return d;
}

/// @brief Inflates the IDAT stream piece by piece into caller-sized buffers: the decoder
/// never holds more than two scanlines of decompressed data.
class PngInflater {
 public:
  PngInflater(const PngChunks& chunks, const std::string& source)
      : chunks_(chunks), source_(source) {
    if (inflateInit(&zs_) != Z_OK) throw IoError(source, "zlib inflateInit failed");
  }
  ~PngInflater() { inflateEnd(&zs_); }
  PngInflater(const PngInflater&) = delete;
  PngInflater& operator=(const PngInflater&) = delete;

  /// Fills exactly n bytes at out. @throws IoError for corrupt or truncated data.
  void read(std::uint8_t* out, std::size_t n) {
    zs_.next_out = out;
    zs_.avail_out = static_cast<uInt>(n);
    while (zs_.avail_out > 0) {
      if (ended_)
        throw IoError(source_, "truncated PNG image data (the zlib stream ends after " +
                                   std::to_string(zs_.total_out) + " bytes)");
      if (!step())
        throw IoError(source_, "truncated PNG image data (" + std::to_string(zs_.total_out) +
                                   " bytes decompressed)");
    }
  }

  /// @throws IoError unless the stream ends here (no data beyond the image).
  void finish() {
    std::uint8_t extra[64];
    while (!ended_) {
      zs_.next_out = extra;
      zs_.avail_out = sizeof(extra);
      const bool progress = step();
      if (zs_.avail_out != sizeof(extra))
        throw IoError(source_, "PNG image data is longer than the image");
      if (!progress)
        throw IoError(source_, "truncated PNG image data (the zlib stream does not end)");
    }
  }

 private:
  // One inflate call, fed with the next IDAT chunk when the input is used up; false when
  // nothing could be produced (no input left and no output pending).
  bool step() {
    if (zs_.avail_in == 0 && next_ < chunks_.idat.size()) {
      zs_.next_in = const_cast<Bytef*>(chunks_.idat[next_].first);
      zs_.avail_in = static_cast<uInt>(chunks_.idat[next_].second);
      ++next_;
    }
    const uInt before_out = zs_.avail_out, before_in = zs_.avail_in;
    const int ret = inflate(&zs_, Z_NO_FLUSH);
    if (ret == Z_STREAM_END) {
      ended_ = true;
      return true;
    }
    if (ret != Z_OK && ret != Z_BUF_ERROR)
      throw IoError(source_, "corrupt PNG image data (zlib: " +
                                 std::string(zs_.msg ? zs_.msg : "data error") + ")");
    return zs_.avail_out != before_out || zs_.avail_in != before_in;
  }

  const PngChunks& chunks_;
  const std::string& source_;
  z_stream zs_{};
  std::size_t next_ = 0;
  bool ended_ = false;
};

/// @brief Decodes the image of parsed chunks straight into `channels` (0 = natural) at
/// 8 or 16 bits per sample: scanline by scanline, so the peak memory is the output image
/// plus two scanlines (and the file the chunks point into).
template <class T>
Image<T> png_decode_image(const PngChunks& d, int channels, const std::string& source) {
  constexpr int bits = sizeof(T) == 1 ? 8 : 16;
  const PngHeader& h = d.header;
  const bool palette = h.color_type == 3;
  const int natural = palette ? (d.palette_has_alpha ? 4 : 3) : h.stored_channels();
  if (channels == 0) channels = natural;
  if (channels < 1 || channels > 4)
    throw IoError(source, "cannot convert a PNG to " + std::to_string(channels) + " channels");

  struct Pass {
    int x0, y0, dx, dy;
  };
  static const Pass adam7[7] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
  static const Pass single[1] = {{0, 0, 1, 1}};
  const Pass* passes = h.interlaced ? adam7 : single;
  const int n_passes = h.interlaced ? 7 : 1;
  const int sc = h.stored_channels();
  const std::size_t bits_per_pixel = std::size_t(sc) * std::size_t(h.bit_depth);
  const std::size_t bpp = std::max<std::size_t>(1, bits_per_pixel / 8);
  auto pass_size = [&](const Pass& ps, Index& pw, Index& ph) {
    pw = h.width > ps.x0 ? (h.width - ps.x0 + ps.dx - 1) / ps.dx : 0;
    ph = h.height > ps.y0 ? (h.height - ps.y0 + ps.dy - 1) / ps.dy : 0;
  };
  std::uint64_t expected = 0;
  for (int p = 0; p < n_passes; ++p) {
    Index pw, ph;
    pass_size(passes[p], pw, ph);
    if (pw > 0 && ph > 0)
      expected += std::uint64_t(ph) * (1 + (std::uint64_t(pw) * bits_per_pixel + 7) / 8);
  }
  // Deflate expands at most about 1032:1: refuse before allocating for a garbage size.
  if (expected / 1032 > d.idat_bytes + 64)
    throw IoError(source, "truncated PNG image data (" + std::to_string(d.idat_bytes) +
                              " compressed bytes cannot hold " + std::to_string(expected) + ")");

  const int src_bits = palette ? 8 : h.bit_depth;
  const std::uint32_t src_max = (std::uint32_t(1) << src_bits) - 1;
  const std::uint32_t dst_max = (std::uint32_t(1) << bits) - 1;
  // Rounded rescaling without a division per sample: a table for 1 to 8 source bits, a
  // division by a constant for 16 to 8 bits.
  std::array<T, 256> table{};
  for (std::uint32_t v = 0; src_bits <= 8 && v <= src_max; ++v)
    table[v] = T((v * dst_max + src_max / 2) / src_max);
  auto scale = [&](std::uint32_t v) -> T {
    if (src_bits == bits) return T(v);
    if (src_bits == 16) return T((v * 255u + 32767u) / 65535u);
    return table[v];
  };
  const bool gray = natural <= 2;
  const bool direct = !palette && channels == sc;  // no channel conversion
  Image<T> img(h.width, h.height, channels);
  PngInflater z(d, source);
  for (int p = 0; p < n_passes; ++p) {
    const Pass& ps = passes[p];
    Index pw, ph;
    pass_size(ps, pw, ph);
    if (pw == 0 || ph == 0) continue;
    const std::size_t row_bytes = (std::size_t(pw) * bits_per_pixel + 7) / 8;
    std::vector<std::uint8_t> cur(row_bytes + 1), prev(row_bytes + 1, 0);
    for (Index y = 0; y < ph; ++y) {
      z.read(cur.data(), row_bytes + 1);
      png_unfilter_row(cur[0], cur.data() + 1, prev.data() + 1, row_bytes, bpp, source, y);
      const std::uint8_t* row = cur.data() + 1;
      const Index iy = ps.y0 + y * ps.dy;
      if (direct && ps.dx == 1) {  // same channels, whole rows: samples straight to the image
        T* out = &img(0, iy);
        const std::size_t n = std::size_t(pw) * std::size_t(sc);
        if (h.bit_depth == 16) {
          for (std::size_t i = 0; i < n; ++i)
            out[i] = scale(std::uint32_t((row[2 * i] << 8) | row[2 * i + 1]));
        } else if (h.bit_depth == 8) {
          for (std::size_t i = 0; i < n; ++i)
            out[i] = scale(row[i]);
        } else {
          const int bd = h.bit_depth, mask = (1 << bd) - 1;
          for (std::size_t i = 0; i < n; ++i) {
            const std::size_t bit = i * std::size_t(bd);
            out[i] = scale(std::uint32_t((row[bit / 8] >> (8 - bd - int(bit % 8))) & mask));
          }
        }
        cur.swap(prev);
        continue;
      }
      for (Index x = 0; x < pw; ++x) {
        std::uint32_t v[4] = {0, 0, 0, 0};
        for (int c = 0; c < sc; ++c) {
          const std::size_t s = std::size_t(x) * std::size_t(sc) + std::size_t(c);
          if (h.bit_depth == 16) {
            v[c] = std::uint32_t((row[2 * s] << 8) | row[2 * s + 1]);
          } else if (h.bit_depth == 8) {
            v[c] = row[s];
          } else {
            const std::size_t bit = s * std::size_t(h.bit_depth);
            const int shift = 8 - h.bit_depth - int(bit % 8);
            v[c] = std::uint32_t((row[bit / 8] >> shift) & ((1 << h.bit_depth) - 1));
          }
        }
        std::uint32_t r, g, b, a;
        if (palette) {
          if (v[0] >= d.palette.size())
            throw IoError(source, "palette index " + std::to_string(v[0]) + " at pixel (" +
                                      std::to_string(ps.x0 + x * ps.dx) + ", " +
                                      std::to_string(iy) + ") out of range (palette has " +
                                      std::to_string(d.palette.size()) + " entries)");
          const auto& e = d.palette[v[0]];
          r = e[0], g = e[1], b = e[2], a = e[3];
        } else if (gray) {
          r = g = b = v[0];
          a = sc == 2 ? v[1] : src_max;
        } else {
          r = v[0], g = v[1], b = v[2];
          a = sc == 4 ? v[3] : src_max;
        }
        T* dst = &img(ps.x0 + x * ps.dx, iy);
        if (channels <= 2) {
          const std::uint32_t l = gray ? r : (299 * r + 587 * g + 114 * b + 500) / 1000;
          dst[0] = scale(l);
          if (channels == 2) dst[1] = scale(a);
        } else {
          dst[0] = scale(r);
          dst[1] = scale(g);
          dst[2] = scale(b);
          if (channels == 4) dst[3] = scale(a);
        }
      }
      cur.swap(prev);
    }
  }
  z.finish();
  return img;
}

/// Encodes samples (big-endian for 16 bits) with adaptive per-row filtering and zlib.
template <class T>
std::vector<std::uint8_t> png_encode(const Image<T>& img, int level, const std::string& source) {
  constexpr int bytes_per_sample = int(sizeof(T));
  if (img.channels < 1 || img.channels > 4)
    throw IoError(source, "cannot write a PNG with " + std::to_string(img.channels) + " channels");
  if (img.width <= 0 || img.height <= 0 || img.width > 0x7fffffff || img.height > 0x7fffffff)
    throw IoError(source, "cannot write a PNG of size " + std::to_string(img.width) + " x " +
                              std::to_string(img.height));
  if (img.data.size() != std::size_t(img.width * img.height * img.channels))
    throw IoError(source, "image buffer has " + std::to_string(img.data.size()) +
                              " samples, expected width * height * channels = " +
                              std::to_string(img.width * img.height * img.channels));
  if (level < 0 || level > 9) throw IoError(source, "zlib compression level must be 0..9");
  const std::size_t bpp = std::size_t(img.channels * bytes_per_sample);
  const std::size_t row_bytes = std::size_t(img.width) * bpp;
  const std::size_t rows = std::size_t(img.height);
  std::vector<std::uint8_t> raw(rows * (row_bytes + 1));
  std::vector<std::uint8_t> cur(row_bytes), prev(row_bytes, 0), trial(row_bytes), best(row_bytes);
  for (std::size_t y = 0; y < rows; ++y) {
    const T* src = &img.data[y * std::size_t(img.width) * std::size_t(img.channels)];
    for (std::size_t i = 0; i < std::size_t(img.width) * std::size_t(img.channels); ++i) {
      if (bytes_per_sample == 2) {
        cur[2 * i] = std::uint8_t(std::uint32_t(src[i]) >> 8);
        cur[2 * i + 1] = std::uint8_t(src[i] & 0xff);
      } else {
        cur[i] = std::uint8_t(src[i]);
      }
    }
    // Pick the filter with the smallest sum of absolute (signed) residuals; one tight loop
    // per filter type, so the compiler can vectorise the first four.
    const std::uint8_t* c = cur.data();
    const std::uint8_t* u = prev.data();
    std::uint8_t* t = trial.data();
    std::uint64_t best_cost = std::numeric_limits<std::uint64_t>::max();
    int best_filter = 0;
    for (int f = 0; f < 5; ++f) {
      const std::size_t head = std::min(bpp, row_bytes);
      switch (f) {
        case 0:
          std::copy(c, c + row_bytes, t);
          break;
        case 1:
          std::copy(c, c + head, t);
          for (std::size_t i = bpp; i < row_bytes; ++i)
            t[i] = std::uint8_t(c[i] - c[i - bpp]);
          break;
        case 2:
          for (std::size_t i = 0; i < row_bytes; ++i)
            t[i] = std::uint8_t(c[i] - u[i]);
          break;
        case 3:
          for (std::size_t i = 0; i < head; ++i)
            t[i] = std::uint8_t(c[i] - (u[i] >> 1));
          for (std::size_t i = bpp; i < row_bytes; ++i)
            t[i] = std::uint8_t(c[i] - ((unsigned(c[i - bpp]) + unsigned(u[i])) >> 1));
          break;
        default:
          for (std::size_t i = 0; i < head; ++i)
            t[i] = std::uint8_t(c[i] - u[i]);
          for (std::size_t i = bpp; i < row_bytes; ++i)
            t[i] = std::uint8_t(c[i] - png_paeth(c[i - bpp], u[i], u[i - bpp]));
          break;
      }
      std::uint64_t cost = 0;
      for (std::size_t i = 0; i < row_bytes; ++i) {
        const unsigned r = t[i];
        cost += r < 128u ? r : 256u - r;
      }
      if (cost < best_cost) {
        best_cost = cost;
        best_filter = f;
        best.swap(trial);
        t = trial.data();
      }
    }
    std::uint8_t* line = &raw[y * (row_bytes + 1)];
    line[0] = std::uint8_t(best_filter);
    std::copy(best.begin(), best.end(), line + 1);
    prev.swap(cur);
  }

  z_stream zs{};
  if (deflateInit(&zs, level) != Z_OK) throw IoError(source, "zlib deflateInit failed");
  std::vector<std::uint8_t> z(deflateBound(&zs, static_cast<uLong>(raw.size())));
  zs.next_in = raw.data();
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = z.data();
  zs.avail_out = static_cast<uInt>(z.size());
  const int ret = deflate(&zs, Z_FINISH);
  z.resize(zs.total_out);
  deflateEnd(&zs);
  if (ret != Z_STREAM_END) throw IoError(source, "zlib deflate failed");

  std::vector<std::uint8_t> out(png_signature().begin(), png_signature().end());
  auto chunk = [&out](const char* type, const std::uint8_t* body, std::size_t length) {
    png_put32(out, static_cast<std::uint32_t>(length));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), body, body + length);
    png_put32(out, static_cast<std::uint32_t>(
                       crc32(crc32(0L, Z_NULL, 0), &out[start], uInt(length + 4))));
  };
  std::vector<std::uint8_t> ihdr;
  png_put32(ihdr, static_cast<std::uint32_t>(img.width));
  png_put32(ihdr, static_cast<std::uint32_t>(img.height));
  static const std::uint8_t color_types[5] = {0, 0, 4, 2, 6};
  ihdr.push_back(std::uint8_t(8 * bytes_per_sample));
  ihdr.push_back(color_types[img.channels]);
  ihdr.push_back(0);
  ihdr.push_back(0);
  ihdr.push_back(0);
  chunk("IHDR", ihdr.data(), ihdr.size());
  constexpr std::size_t max_idat = std::size_t(1) << 20;
  for (std::size_t off = 0; off < z.size(); off += max_idat)
    chunk("IDAT", z.data() + off, std::min(max_idat, z.size() - off));
  chunk("IEND", nullptr, 0);
  return out;
}

}  // namespace detail

/// @brief Reads only the header of a PNG file (size, bit depth, colour type).
/// @throws IoError naming the file if it is not a valid PNG header or exceeds `limits`.
inline PngHeader read_png_header(const std::string& path, const ReadLimits& limits = {}) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path, limits.max_bytes);
  return detail::png_parse(bytes.data(), bytes.size(), path, limits, true).header;
}

/// @brief Decodes a PNG held in memory to 8 bits per sample.
/// @param source name for error messages.
/// @param channels 0: natural (gray 1, gray + alpha 2, RGB and palette 3, RGBA and palette
/// with tRNS 4); 1: gray (luma 0.299 R + 0.587 G + 0.114 B); 2: gray + alpha; 3: RGB; 4: RGBA.
/// 16-bit samples are rounded to 8 bits, 1/2/4-bit gray is scaled to 0..255.
/// @param limits ReadLimits::max_pixels bounds the image (peak memory: the image plus two
/// scanlines).
/// @throws IoError naming source and the problem for any malformed input.
inline Image8 decode_png8(const std::uint8_t* data, std::size_t size, const std::string& source,
                          int channels = 0, const ReadLimits& limits = {}) {
  return detail::png_decode_image<std::uint8_t>(detail::png_parse(data, size, source, limits),
                                                channels, source);
}

/// @brief Decodes a PNG held in memory to 16 bits per sample: 16-bit samples unchanged
/// (depth in millimetres stays exact), lower bit depths scaled to 0..65535.
/// @param channels, limits as for decode_png8.
/// @throws IoError naming source and the problem for any malformed input.
inline Image16 decode_png16(const std::uint8_t* data, std::size_t size, const std::string& source,
                            int channels = 0, const ReadLimits& limits = {}) {
  return detail::png_decode_image<std::uint16_t>(detail::png_parse(data, size, source, limits),
                                                 channels, source);
}

/// @brief Reads a PNG file at 8 bits per sample (see decode_png8).
/// @throws IoError naming the file and the problem.
inline Image8 read_png8(const std::string& path, int channels = 0, const ReadLimits& limits = {}) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path, limits.max_bytes);
  return decode_png8(bytes.data(), bytes.size(), path, channels, limits);
}

/// @brief Reads a PNG file at 16 bits per sample (see decode_png16).
/// @throws IoError naming the file and the problem.
inline Image16 read_png16(const std::string& path, int channels = 0,
                          const ReadLimits& limits = {}) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path, limits.max_bytes);
  return decode_png16(bytes.data(), bytes.size(), path, channels, limits);
}

/// @brief Encodes an 8-bit image (1-4 channels) as PNG.
/// @param level zlib compression level 0..9 (default 1: fast, about 10% larger than 9).
/// @throws IoError for an inconsistent image.
inline std::vector<std::uint8_t> encode_png(const Image8& image, int level = 1) {
  return detail::png_encode(image, level, "<png>");
}

/// @brief Encodes a 16-bit image (1-4 channels) as PNG.
/// @throws IoError for an inconsistent image.
inline std::vector<std::uint8_t> encode_png(const Image16& image, int level = 1) {
  return detail::png_encode(image, level, "<png>");
}

/// @brief Writes an 8-bit PNG file (gray, gray + alpha, RGB or RGBA by image.channels).
/// @throws IoError naming the file for an inconsistent image or a write error.
inline void write_png(const std::string& path, const Image8& image, int level = 1) {
  const std::vector<std::uint8_t> bytes = detail::png_encode(image, level, path);
  detail::write_file_bytes(path, bytes.data(), bytes.size());
}

/// @brief Writes a 16-bit PNG file (e.g. depth in millimetres as 1-channel gray).
/// @throws IoError naming the file for an inconsistent image or a write error.
inline void write_png(const std::string& path, const Image16& image, int level = 1) {
  const std::vector<std::uint8_t> bytes = detail::png_encode(image, level, path);
  detail::write_file_bytes(path, bytes.data(), bytes.size());
}

/// Depth image in metres, height x width (row y of the matrix is image row y), NaN = missing.
template <class Scalar>
using DepthImage = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// @brief Converts a 16-bit depth image (1 channel, `unit` metres per count, 0 = missing)
/// to metres, NaN where missing.
/// @throws IoError if the image does not have exactly one channel.
template <class Scalar>
DepthImage<Scalar> depth_from_image(const Image16& image, Scalar unit = Scalar(0.001),
                                    const std::string& source = "<depth>") {
  if (image.channels != 1)
    throw IoError(source,
                  "a depth image has 1 channel, this one has " + std::to_string(image.channels));
  DepthImage<Scalar> depth(image.height, image.width);
  for (Index y = 0; y < image.height; ++y)
    for (Index x = 0; x < image.width; ++x) {
      const std::uint16_t v = image(x, y);
      depth(y, x) = v == 0 ? std::numeric_limits<Scalar>::quiet_NaN() : Scalar(v) * unit;
    }
  return depth;
}

/// @brief Converts depth in metres (height x width, any Eigen expression) to a 16-bit image
/// of round(depth / unit) counts; NaN, non-positive depths and depths beyond
/// 65535 * unit (not representable) become 0 = missing.
template <class Derived>
Image16 depth_to_image(const Eigen::MatrixBase<Derived>& depth,
                       typename Derived::Scalar unit = typename Derived::Scalar(0.001)) {
  using Scalar = typename Derived::Scalar;
  ABCM_ASSERT(unit > Scalar(0), "depth_to_image: unit must be positive");
  Image16 image(depth.cols(), depth.rows(), 1);
  for (Index y = 0; y < depth.rows(); ++y)
    for (Index x = 0; x < depth.cols(); ++x) {
      const Scalar counts = std::round(depth(y, x) / unit);
      image(x, y) = (counts >= Scalar(1) && counts <= Scalar(65535)) ? std::uint16_t(counts) : 0;
    }
  return image;
}

/// @brief Decodes a depth PNG held in memory (16-bit gray, `unit` metres per count,
/// 0 = missing) to metres. @throws IoError naming source if it is not a 16-bit gray PNG or is
/// malformed.
template <class Scalar>
DepthImage<Scalar> decode_depth_png(const std::uint8_t* data, std::size_t size,
                                    const std::string& source, Scalar unit = Scalar(0.001),
                                    const ReadLimits& limits = {}) {
  const detail::PngChunks d = detail::png_parse(data, size, source, limits);
  if (d.header.bit_depth != 16 || d.header.color_type != 0)
    throw IoError(source, "a depth PNG is 16-bit gray, this one has bit depth " +
                              std::to_string(d.header.bit_depth) + " and colour type " +
                              std::to_string(d.header.color_type));
  return depth_from_image(detail::png_decode_image<std::uint16_t>(d, 1, source), unit, source);
}

/// @brief Reads a depth PNG (16-bit gray, `unit` metres per count, 0 = missing) in metres.
/// @throws IoError naming the file if it is not a 16-bit gray PNG or is malformed.
template <class Scalar>
DepthImage<Scalar> read_depth_png(const std::string& path, Scalar unit = Scalar(0.001),
                                  const ReadLimits& limits = {}) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path, limits.max_bytes);
  return decode_depth_png<Scalar>(bytes.data(), bytes.size(), path, unit, limits);
}

/// @brief Writes depth in metres as a 16-bit gray PNG in `unit` (default millimetres),
/// 0 = missing (see depth_to_image).
/// @throws IoError naming the file on a write error.
template <class Derived>
void write_depth_png(const std::string& path, const Eigen::MatrixBase<Derived>& depth,
                     typename Derived::Scalar unit = typename Derived::Scalar(0.001),
                     int level = 1) {
  write_png(path, depth_to_image(depth, unit), level);
}

}  // namespace io
}  // namespace abcm
