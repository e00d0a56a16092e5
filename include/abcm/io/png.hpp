// SPDX-License-Identifier: BSD-3-Clause
/// @file png.hpp
/// @brief PNG reading and writing through libpng: 8-bit colour and gray, 16-bit depth in
/// millimetres.
///
/// Reading accepts every standard PNG: colour types gray, gray + alpha, RGB,
/// RGBA and palette; bit depths 1, 2, 4, 8, 16; interlaced (Adam7) or not.
/// libpng checks every chunk's CRC (ancillary ones too), the sizes are limited
/// (ReadLimits) before the image is allocated, and truncated or corrupt data,
/// unknown critical chunks and out-of-range palette indices are rejected with an
/// IoError naming the file and libpng's reason. Ancillary chunks (gAMA, tEXt,
/// ...) are skipped; tRNS is applied to palette images only.
///
/// Writing produces 8- or 16-bit gray, gray + alpha, RGB or RGBA, with
/// libpng's adaptive filtering.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "../core/config.hpp"
#include "detail/libpng.hpp"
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

/// The palette of a PNG as RGBA (tRNS applied), and its number of entries.
struct PngPalette {
  std::array<std::array<std::uint8_t, 4>, 256> rgba{};
  int entries = 0;
};

/// @brief Converts one decoded row to `channels`: from `natural` channels of samples, or, with
/// a palette, from one index byte per pixel (checked against the palette). Gray from colour is
/// the luma 0.299 R + 0.587 G + 0.114 B; a missing alpha is opaque.
/// @param y the row in the image, for the error message.
/// @throws IoError naming source for a palette index out of range.
template <class T>
void png_convert_row(const T* src, const PngPalette* palette, int natural, T* dst, int channels,
                     Index width, Index y, const std::string& source) {
  const std::uint32_t opaque = std::numeric_limits<T>::max();
  const std::uint32_t from8 = sizeof(T) == 1 ? 1 : 257;  // palette entries: 8 bits to T
  const auto* indices = reinterpret_cast<const std::uint8_t*>(src);
  const bool gray = natural <= 2;
  for (Index x = 0; x < width; ++x, dst += channels) {
    std::uint32_t r, g, b, a;
    if (palette) {
      const int i = indices[x];
      if (i >= palette->entries)
        throw IoError(source, "palette index " + std::to_string(i) + " at pixel (" +
                                  std::to_string(x) + ", " + std::to_string(y) +
                                  ") out of range (palette has " +
                                  std::to_string(palette->entries) + " entries)");
      const auto& e = palette->rgba[std::size_t(i)];
      r = e[0] * from8, g = e[1] * from8, b = e[2] * from8, a = e[3] * from8;
    } else {
      r = src[0], g = gray ? r : src[1], b = gray ? r : src[2];
      a = natural == 2 ? src[1] : natural == 4 ? src[3] : opaque;
      src += natural;
    }
    if (channels <= 2) {
      dst[0] = T(gray ? r : (299 * r + 587 * g + 114 * b + 500) / 1000);
      if (channels == 2) dst[1] = T(a);
    } else {
      dst[0] = T(r);
      dst[1] = T(g);
      dst[2] = T(b);
      if (channels == 4) dst[3] = T(a);
    }
  }
}

/// The palette and tRNS libpng read.
inline PngPalette png_palette(PngCodec& codec) {
  PngPalette p;
  png_colorp colours = nullptr;
  int n = 0;
  if (png_get_PLTE(codec.png(), codec.info(), &colours, &n) == 0) n = 0;
  p.entries = std::min(n, 256);
  for (int i = 0; i < p.entries; ++i)
    p.rgba[std::size_t(i)] = {colours[i].red, colours[i].green, colours[i].blue, 255};
  png_bytep alpha = nullptr;
  int n_alpha = 0;
  if (png_get_tRNS(codec.png(), codec.info(), &alpha, &n_alpha, nullptr) != 0 && alpha)
    for (int i = 0; i < std::min(n_alpha, p.entries); ++i)
      p.rgba[std::size_t(i)][3] = alpha[i];
  return p;
}

/// @brief Checks a PNG's size against `limits` and reads its header with libpng, before
/// anything image-sized is allocated. @throws IoError naming source.
inline PngInfo png_open(PngCodec& codec, const std::uint8_t* data, std::size_t size,
                        const std::string& source, const ReadLimits& limits) {
  if (size < 8 || png_sig_cmp(data, 0, 8) != 0)
    throw IoError(source, "not a PNG file (bad signature)");
  // The size, from the IHDR chunk that must come first (libpng checks the rest of it), against
  // the pixel limit before libpng reads on: a file cut after its header already fails here.
  const auto be32 = [&](std::size_t at) {
    return std::uint64_t(data[at]) << 24 | std::uint64_t(data[at + 1]) << 16 |
           std::uint64_t(data[at + 2]) << 8 | std::uint64_t(data[at + 3]);
  };
  if (size >= 24 && be32(8) == 13 && std::memcmp(data + 12, "IHDR", 4) == 0) {
    const std::uint64_t w = be32(16), h = be32(20);
    check_limit(source,
                "PNG image of " + std::to_string(w) + " x " + std::to_string(h) + ": pixels", w * h,
                limits.max_pixels, "max_pixels");
  }
  const png_alloc_size_t max_chunk =
      png_alloc_size_t(std::min<std::uint64_t>(limits.max_bytes, PNG_SIZE_MAX));
  PngInfo h;
  if (!png_read_header(codec, data, size, max_chunk, &h)) codec.fail(source);
  return h;
}

/// The PngHeader of what libpng read.
inline PngHeader png_header(const PngInfo& info) {
  PngHeader h;
  h.width = Index(info.width);
  h.height = Index(info.height);
  h.bit_depth = info.bit_depth;
  h.color_type = info.color_type;
  h.interlaced = info.interlace != PNG_INTERLACE_NONE;
  return h;
}

/// @brief Decodes a PNG in memory with libpng into `channels` (0 = natural) at 8 or 16 bits
/// per sample. Peak memory: the output image plus one row, or, for an interlaced file that
/// needs a channel conversion, plus the image at its natural channels.
/// @param depth require 16-bit gray (a depth image).
/// @throws IoError naming source and the problem for any malformed input.
template <class T>
Image<T> png_decode_image(const std::uint8_t* data, std::size_t size, const std::string& source,
                          int channels, const ReadLimits& limits, bool depth = false) {
  constexpr int bits = sizeof(T) == 1 ? 8 : 16;
  PngCodec codec(false, source);
  const PngInfo info = png_open(codec, data, size, source, limits);
  const PngHeader h = png_header(info);
  if (depth && (h.bit_depth != 16 || h.color_type != 0))
    throw IoError(source, "a depth PNG is 16-bit gray, this one has bit depth " +
                              std::to_string(h.bit_depth) + " and colour type " +
                              std::to_string(h.color_type));
  const bool is_palette = h.color_type == 3;
  const int natural = is_palette ? (info.palette_alpha ? 4 : 3) : h.stored_channels();
  if (channels == 0) channels = natural;
  if (channels < 1 || channels > 4)
    throw IoError(source, "cannot convert a PNG to " + std::to_string(channels) + " channels");
  // Deflate expands at most about 1032:1: refuse before allocating for a garbage size.
  const std::uint64_t stored_row =
      1 + (std::uint64_t(h.width) * std::uint64_t(h.stored_channels() * h.bit_depth) + 7) / 8;
  const std::uint64_t expected = std::uint64_t(h.height) * stored_row;
  if (expected / 1032 > size + 64)
    throw IoError(source, "truncated PNG image data (" + std::to_string(size) +
                              " compressed bytes cannot hold " + std::to_string(expected) + ")");
  std::size_t rowbytes = 0;
  if (!png_read_setup(codec, info, bits, &rowbytes)) codec.fail(source);
  const std::size_t decoded = std::size_t(h.width) * std::size_t(is_palette ? 1 : natural);
  if (rowbytes != decoded * (is_palette ? 1 : sizeof(T)))
    throw IoError(source, "libpng decodes rows of " + std::to_string(rowbytes) + " bytes");
  const std::size_t row_samples = (rowbytes + sizeof(T) - 1) / sizeof(T);  // T per decoded row
  const PngPalette palette = is_palette ? png_palette(codec) : PngPalette{};

  Image<T> img(h.width, h.height, channels);
  std::vector<png_bytep> rows(std::size_t(h.height));
  auto point_rows = [&](std::vector<T>& samples, std::size_t stride) {
    for (std::size_t y = 0; y < rows.size(); ++y)
      rows[y] = reinterpret_cast<png_bytep>(&samples[y * stride]);
  };
  auto convert = [&](const T* row, Index y) {
    png_convert_row(row, is_palette ? &palette : nullptr, natural, &img(0, y), channels, h.width, y,
                    source);
  };
  if (!is_palette && channels == natural) {  // straight into the image
    point_rows(img.data, row_samples);
    if (!png_read_rows(codec, rows.data())) codec.fail(source);
  } else if (!h.interlaced) {  // row by row through one decoded row
    std::vector<T> row(row_samples);
    for (Index y = 0; y < h.height; ++y) {
      if (!png_read_next_row(codec, reinterpret_cast<png_bytep>(row.data()))) codec.fail(source);
      convert(row.data(), y);
    }
    if (!png_read_finish(codec)) codec.fail(source);
  } else {  // Adam7 fills rows pass by pass: the whole decoded image first
    std::vector<T> whole(row_samples * rows.size());
    point_rows(whole, row_samples);
    if (!png_read_rows(codec, rows.data())) codec.fail(source);
    for (Index y = 0; y < h.height; ++y)
      convert(&whole[std::size_t(y) * row_samples], y);
  }
  return img;
}

/// Encodes an image (1-4 channels, 8 or 16 bits) with libpng: adaptive filtering, zlib level.
template <class T>
std::vector<std::uint8_t> png_encode(const Image<T>& img, int level, const std::string& source) {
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
  const std::size_t row_samples = std::size_t(img.width) * std::size_t(img.channels);
  std::vector<png_bytep> rows(std::size_t(img.height));
  for (std::size_t y = 0; y < rows.size(); ++y)  // libpng copies each row before filtering
    rows[y] = reinterpret_cast<png_bytep>(const_cast<T*>(&img.data[y * row_samples]));
  std::vector<std::uint8_t> out;
  out.reserve(img.data.size() * sizeof(T) / 2 + 1024);
  PngCodec codec(true, source);
  codec.state().out = &out;
  if (!png_write_rows(codec, png_uint_32(img.width), png_uint_32(img.height), img.channels,
                      int(8 * sizeof(T)), level, rows.data()))
    codec.fail(source);
  return out;
}

}  // namespace detail

/// @brief Reads only the header of a PNG file (size, bit depth, colour type).
/// @throws IoError naming the file if it is not a valid PNG header or exceeds `limits`.
inline PngHeader read_png_header(const std::string& path, const ReadLimits& limits = {}) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path, limits.max_bytes);
  detail::PngCodec codec(false, path);
  return detail::png_header(detail::png_open(codec, bytes.data(), bytes.size(), path, limits));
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
  return detail::png_decode_image<std::uint8_t>(data, size, source, channels, limits);
}

/// @brief Decodes a PNG held in memory to 16 bits per sample: 16-bit samples unchanged
/// (depth in millimetres stays exact), lower bit depths scaled to 0..65535.
/// @param channels, limits as for decode_png8.
/// @throws IoError naming source and the problem for any malformed input.
inline Image16 decode_png16(const std::uint8_t* data, std::size_t size, const std::string& source,
                            int channels = 0, const ReadLimits& limits = {}) {
  return detail::png_decode_image<std::uint16_t>(data, size, source, channels, limits);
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
  return depth_from_image(
      detail::png_decode_image<std::uint16_t>(data, size, source, 1, limits, true), unit, source);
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
