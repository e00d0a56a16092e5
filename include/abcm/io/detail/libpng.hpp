// SPDX-License-Identifier: BSD-3-Clause
/// @file libpng.hpp
/// @brief The libpng glue of io/png.hpp: reading from and writing to memory, with libpng's
/// setjmp/longjmp errors turned into IoError.
///
/// libpng reports an error by longjmp to the last setjmp. Every function here that calls
/// into libpng does so between its own setjmp and return, with only trivially destructible
/// locals (no C++ object is skipped by a longjmp), and returns false on an error; the message
/// is kept in the PngCodec and thrown as an IoError by the C++ caller after the jump. The
/// callbacks (read, write, error, warning) hold no C++ objects either and never let an
/// exception into libpng.
#pragma once

#include <png.h>

#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "../error.hpp"

namespace abcm {
namespace io {
namespace detail {

/// The state libpng's callbacks see: the input (reading) or output (writing) and the last
/// error message. Trivially destructible.
struct PngCodecState {
  const std::uint8_t* in = nullptr;
  std::size_t in_size = 0;
  std::size_t in_pos = 0;
  std::vector<std::uint8_t>* out = nullptr;
  bool out_failed = false;
  char message[256] = {0};
  char warning[256] = {0};  // the last warning, which often says what an error is about
};

/// libpng error callback: keeps the message and jumps back to the active setjmp.
inline void png_on_error(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngCodecState*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof(s->message), "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}

/// libpng warning callback: not an error; the last one is kept for the error message (libpng
/// warns "Invalid bit depth in IHDR" before it fails with "Invalid IHDR data").
inline void png_on_warning(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngCodecState*>(png_get_error_ptr(png));
  std::snprintf(s->warning, sizeof(s->warning), "%s", message ? message : "");
}

/// libpng read callback: copies from the memory buffer, a clear error past its end.
inline void png_on_read(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<PngCodecState*>(png_get_io_ptr(png));
  if (n > s->in_size - s->in_pos) {
    std::snprintf(s->message, sizeof(s->message),
                  "truncated file (%zu bytes wanted at byte %zu of %zu)", std::size_t(n), s->in_pos,
                  s->in_size);
    png_longjmp(png, 1);
  }
  std::memcpy(out, s->in + s->in_pos, n);
  s->in_pos += n;
}

/// libpng write callback: appends to the output vector (an allocation failure becomes a
/// libpng error, raised after the catch block so that no exception crosses libpng).
inline void png_on_write(png_structp png, png_bytep data, png_size_t n) {
  auto* s = static_cast<PngCodecState*>(png_get_io_ptr(png));
  try {
    s->out->insert(s->out->end(), data, data + n);
  } catch (...) {
    s->out_failed = true;
  }
  if (s->out_failed) png_error(png, "out of memory while writing the PNG");
}

/// libpng flush callback: nothing to flush in memory.
inline void png_on_flush(png_structp) {}

/// @brief Owns a libpng read or write struct and its info struct.
class PngCodec {
 public:
  /// @param write a write struct (else a read struct).
  /// @throws IoError naming source when libpng cannot allocate its structs.
  PngCodec(bool write, const std::string& source) : write_(write) {
    png_ =
        write
            ? png_create_write_struct(PNG_LIBPNG_VER_STRING, &state_, png_on_error, png_on_warning)
            : png_create_read_struct(PNG_LIBPNG_VER_STRING, &state_, png_on_error, png_on_warning);
    if (png_) info_ = png_create_info_struct(png_);
    if (!png_ || !info_) {
      destroy();
      throw IoError(source, "libpng could not allocate its state");
    }
  }
  ~PngCodec() { destroy(); }
  PngCodec(const PngCodec&) = delete;
  PngCodec& operator=(const PngCodec&) = delete;

  /// The libpng struct.
  png_structp png() const { return png_; }
  /// The libpng info struct.
  png_infop info() const { return info_; }
  /// The callbacks' state (input, output, last error).
  PngCodecState& state() { return state_; }
  /// Throws the last libpng error (and the last warning before it) as an IoError naming source.
  [[noreturn]] void fail(const std::string& source) const {
    std::string problem = std::string("PNG: ") + (state_.message[0] ? state_.message : "error");
    if (state_.warning[0]) problem += std::string(" (libpng warned: ") + state_.warning + ")";
    throw IoError(source, problem);
  }

 private:
  void destroy() {
    if (write_)
      png_destroy_write_struct(&png_, info_ ? &info_ : nullptr);
    else
      png_destroy_read_struct(&png_, info_ ? &info_ : nullptr, nullptr);
  }

  bool write_;
  PngCodecState state_;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

/// The IHDR fields libpng read, with the first decoding choices made.
struct PngInfo {
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int bit_depth = 0;
  int color_type = 0;
  int interlace = 0;
  bool palette_alpha = false;
};

/// @brief Starts reading a PNG in memory: strict checks, every chunk's CRC, ancillary chunks
/// other than tRNS skipped, and the header up to the first IDAT (nothing image-sized is
/// allocated yet: the caller checks the size). False on a libpng error.
/// @param max_chunk largest chunk libpng allocates for.
inline bool png_read_header(PngCodec& c, const std::uint8_t* data, std::size_t size,
                            png_alloc_size_t max_chunk, PngInfo* out) {
  png_structp png = c.png();
  png_infop info = c.info();
  if (setjmp(png_jmpbuf(png))) return false;
  c.state().in = data;
  c.state().in_size = size;
  c.state().in_pos = 0;
  png_set_read_fn(png, &c.state(), png_on_read);
  png_set_user_limits(png, 0x7fffffffu, 0x7fffffffu);  // the PNG maximum: ReadLimits decide
  png_set_chunk_malloc_max(png, max_chunk);
  png_set_crc_action(png, PNG_CRC_DEFAULT, PNG_CRC_ERROR_QUIT);  // ancillary CRCs too
  png_set_benign_errors(png, 0);  // too much or too little data, bad palette indices: errors
  // Ancillary chunks are not used: skipped unparsed (their CRC still checked), as unknown ones.
  static const png_byte skipped[] =
      "bKGD\0cHRM\0eXIf\0gAMA\0hIST\0iCCP\0iTXt\0oFFs\0pCAL\0pHYs\0sBIT\0sCAL\0sPLT\0sRGB\0"
      "sTER\0tEXt\0tIME\0zTXt";
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, 0);
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, skipped, int(sizeof(skipped) / 5));
  png_read_info(png, info);
  png_get_IHDR(png, info, &out->width, &out->height, &out->bit_depth, &out->color_type,
               &out->interlace, nullptr, nullptr);
  out->palette_alpha =
      out->color_type == PNG_COLOR_TYPE_PALETTE && png_get_valid(png, info, PNG_INFO_tRNS);
  return true;
}

/// @brief Sets the transforms to the file's channels at `bits` (8 or 16, host byte order) per
/// sample, 1/2/4-bit gray scaled to 8 bits; a palette image stays one index byte per pixel
/// (expanded and range-checked by the caller). False on an error.
/// @param rowbytes receives the bytes of one decoded row.
inline bool png_read_setup(PngCodec& c, const PngInfo& h, int bits, std::size_t* rowbytes) {
  png_structp png = c.png();
  png_infop info = c.info();
  if (setjmp(png_jmpbuf(png))) return false;
  if (h.color_type == PNG_COLOR_TYPE_PALETTE) {
    png_set_packing(png);  // 1/2/4-bit indices to one byte each
  } else {
    if (h.color_type == PNG_COLOR_TYPE_GRAY && h.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (bits == 8 && h.bit_depth == 16) png_set_scale_16(png);
    if (bits == 16 && h.bit_depth < 16) png_set_expand_16(png);
  }
  if (bits == 16 && h.color_type != PNG_COLOR_TYPE_PALETTE) {
    const std::uint16_t one = 1;
    std::uint8_t first;
    std::memcpy(&first, &one, 1);
    if (first == 1) png_set_swap(png);  // little-endian host
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  *rowbytes = png_get_rowbytes(png, info);
  return true;
}

/// @brief Decodes the whole image into `rows` (one pointer per row, each of the setup's
/// rowbytes) and reads to IEND. False on an error.
inline bool png_read_rows(PngCodec& c, png_bytep* rows) {
  png_structp png = c.png();
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

/// @brief Decodes the next row of a non-interlaced image into `row`. False on an error.
inline bool png_read_next_row(PngCodec& c, png_bytep row) {
  png_structp png = c.png();
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_row(png, row, nullptr);
  return true;
}

/// @brief Reads to IEND after the last png_read_next_row (data left over, chunks after the
/// image, palette indices, CRCs). False on an error.
inline bool png_read_finish(PngCodec& c) {
  png_structp png = c.png();
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_end(png, nullptr);
  return true;
}

/// @brief Writes a non-interlaced PNG of `rows` (samples in host order) to the codec's
/// output, adaptive filtering, zlib `level`. False on an error.
/// @param channels 1 gray, 2 gray + alpha, 3 RGB, 4 RGBA; @param bits 8 or 16.
inline bool png_write_rows(PngCodec& c, png_uint_32 width, png_uint_32 height, int channels,
                           int bits, int level, png_bytep* rows) {
  png_structp png = c.png();
  png_infop info = c.info();
  if (setjmp(png_jmpbuf(png))) return false;
  static const int color_types[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                     PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_write_fn(png, &c.state(), png_on_write, png_on_flush);
  png_set_IHDR(png, info, width, height, bits, color_types[channels], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
  png_write_info(png, info);
  if (bits == 16) {
    const std::uint16_t one = 1;
    std::uint8_t first;
    std::memcpy(&first, &one, 1);
    if (first == 1) png_set_swap(png);  // little-endian host
  }
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace detail
}  // namespace io
}  // namespace abcm
