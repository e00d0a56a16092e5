// SPDX-License-Identifier: BSD-3-Clause
/// @file pcd.hpp
/// @brief PCD (Point Cloud Library) files, v0.7 (v0.6 read): `ascii`, `binary` and
/// `binary_compressed` (LZF), read and write.
///
/// Reading accepts any field list: `x y z` are required (any numeric type, count 1),
/// colour is taken from a `rgb` (F 4 or U 4, packed 0xXXRRGGBB, alpha read as 255) or `rgba` (U 4,
/// 0xAARRGGBB) field, every other field (normals, curvature, padding `_`) is
/// skipped. Writing produces `x y z` (F 4, or F 8 on request) and, with colour,
/// `rgb` (F 4, as PCL's `PointXYZRGB`) or `rgba` (U 4, as `PointXYZRGBA`), in PCL's
/// header order, so PCL and other tools open the files. Binary data is
/// little-endian. Malformed headers, wrong sizes, truncated or corrupt data
/// are rejected with an IoError naming the file and the problem.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "../core/config.hpp"
#include "detail/lzf.hpp"
#include "detail/text.hpp"
#include "error.hpp"
#include "limits.hpp"
#include "point_cloud.hpp"

namespace abcm {
namespace io {

/// How the points of a PCD file are stored.
enum class PcdEncoding {
  ascii,             ///< one text line per point
  binary,            ///< packed little-endian records, point after point
  binary_compressed  ///< LZF-compressed, field after field
};

/// @brief One field of a PCD file.
struct PcdField {
  std::string name;  ///< e.g. "x", "rgb", "normal_x", "_"
  int size = 4;      ///< bytes per element: 1, 2, 4 or 8
  char type = 'F';   ///< 'F' float, 'I' signed, 'U' unsigned integer
  int count = 1;     ///< elements
};

/// @brief The header of a PCD file.
struct PcdHeader {
  std::string version;                                      ///< "0.7" (or ".7", "0.6")
  std::vector<PcdField> fields;                             ///< in file order
  Index width = 0;                                          ///< points per row
  Index height = 0;                                         ///< rows
  std::array<double, 7> viewpoint = {0, 0, 0, 1, 0, 0, 0};  ///< tx ty tz qw qx qy qz
  Index points = 0;                                         ///< width * height
  PcdEncoding encoding = PcdEncoding::ascii;                ///< DATA
  std::size_t data_offset = 0;                              ///< byte where the data starts
  /// Bytes of one point record.
  std::size_t point_size() const {
    std::size_t s = 0;
    for (const PcdField& f : fields)
      s += std::size_t(f.size) * std::size_t(f.count);
    return s;
  }
  /// Index of the field called name, or -1.
  int find(std::string_view name) const {
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (fields[i].name == name) return int(i);
    return -1;
  }
};

/// Which colour field the PCD writer uses.
enum class PcdColourField {
  rgb,  ///< `rgb`, F 4 holding 0xAARRGGBB bits, as PCL >= 1.8 writes `PointXYZRGB`
  rgba  ///< `rgba`, U 4 holding 0xAARRGGBB (PCL PointXYZRGBA)
};

/// @brief Options of the PCD writer.
struct PcdWriteOptions {
  PcdColourField colour_field = PcdColourField::rgb;  ///< used when the cloud has colour
  bool double_precision = false;  ///< x y z as F 8 (PCL's point types expect F 4)
};

namespace detail {

inline bool host_little_endian() {
  const std::uint16_t one = 1;
  std::uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

inline std::uint64_t pcd_load_le(const std::uint8_t* p, int size) {
  std::uint64_t v = 0;
  for (int i = size - 1; i >= 0; --i)
    v = (v << 8) | p[i];
  return v;
}

inline void pcd_store_le(std::uint8_t* p, std::uint64_t v, int size) {
  for (int i = 0; i < size; ++i) {
    p[i] = std::uint8_t(v & 0xff);
    v >>= 8;
  }
}

// Value of one element as double.
inline double pcd_element(const std::uint8_t* p, const PcdField& f) {
  const std::uint64_t bits = pcd_load_le(p, f.size);
  if (f.type == 'F') {
    if (f.size == 4) {
      float x;
      const std::uint32_t b = std::uint32_t(bits);
      std::memcpy(&x, &b, 4);
      return double(x);
    }
    double x;
    std::memcpy(&x, &bits, 8);
    return x;
  }
  if (f.type == 'U') return double(bits);
  const int shift = 64 - 8 * f.size;  // sign-extend
  return double(std::int64_t(bits << shift) >> shift);
}

/// A PCD number: a whole token, finite or `inf`/`nan`, not out of range.
inline bool pcd_parse_double(std::string_view s, double& v) {
  return parse_decimal(s, v) == DecimalParse::ok;
}

/// Parses the header; data_offset is set to the first byte after the DATA line.
inline PcdHeader pcd_parse_header(const std::uint8_t* data, std::size_t size,
                                  const std::string& source) {
  PcdHeader h;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  TextLines lines(text);
  bool have[8] = {false, false, false, false, false, false, false, false};  // keyword seen
  enum { kVersion, kFields, kSize, kType, kCount, kWidth, kHeight, kPoints };
  std::vector<std::string_view> sizes, types, counts;
  bool have_viewpoint = false;
  constexpr std::size_t max_header = std::size_t(1) << 20;
  for (;;) {
    const bool too_long = lines.offset() > max_header;
    if (too_long || !lines.next())
      throw IoError(source, too_long ? "PCD header longer than 1 MiB (not a PCD file?)"
                                     : "PCD header has no DATA line (truncated or not a PCD file)");
    const std::string where = "PCD header line " + std::to_string(lines.number()) + ": ";
    if (has_control_bytes(lines.line(), true))
      throw IoError(source, where + "binary garbage in the header (not a PCD file?)");
    const std::vector<std::string_view> t = split_tokens(lines.line());
    if (t.empty() || t[0].front() == '#') continue;
    const std::string_view key = t[0];
    const std::size_t n = t.size() - 1;
    auto need_one = [&](int k) {
      if (have[k]) throw IoError(source, where + "duplicate " + std::string(key));
      have[k] = true;
      if (n != 1) throw IoError(source, where + std::string(key) + " needs one value");
    };
    auto parse_count = [&](std::string_view s, long long lo, long long hi) {
      long long v = 0;
      if (!parse_integer(s, v) || v < lo || v > hi)
        throw IoError(source,
                      where + "invalid " + std::string(key) + " value '" + std::string(s) + "'");
      return v;
    };
    if (key == "VERSION") {
      need_one(kVersion);
      h.version = std::string(t[1]);
      if (h.version != "0.7" && h.version != ".7" && h.version != "0.6" && h.version != ".6")
        throw IoError(source, where + "unsupported PCD version " + h.version);
    } else if (key == "FIELDS") {
      if (have[kFields]) throw IoError(source, where + "duplicate FIELDS");
      have[kFields] = true;
      if (n == 0 || n > 1024) throw IoError(source, where + "FIELDS needs 1 to 1024 names");
      for (std::size_t i = 1; i < t.size(); ++i)
        h.fields.push_back(PcdField{std::string(t[i]), 4, 'F', 1});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      const int k = key == "SIZE" ? kSize : key == "TYPE" ? kType : kCount;
      if (have[k]) throw IoError(source, where + "duplicate " + std::string(key));
      have[k] = true;
      auto& list = k == kSize ? sizes : k == kType ? types : counts;
      list.assign(t.begin() + 1, t.end());
    } else if (key == "WIDTH") {
      need_one(kWidth);
      h.width = Index(parse_count(t[1], 0, std::int64_t(1) << 28));
    } else if (key == "HEIGHT") {
      need_one(kHeight);
      h.height = Index(parse_count(t[1], 0, std::int64_t(1) << 28));
    } else if (key == "POINTS") {
      need_one(kPoints);
      h.points = Index(parse_count(t[1], 0, std::int64_t(1) << 28));
    } else if (key == "VIEWPOINT") {
      if (have_viewpoint) throw IoError(source, where + "duplicate VIEWPOINT");
      have_viewpoint = true;
      if (n != 7) throw IoError(source, where + "VIEWPOINT needs 7 values");
      for (std::size_t i = 0; i < 7; ++i)
        if (!pcd_parse_double(t[i + 1], h.viewpoint[i]) || !std::isfinite(h.viewpoint[i]))
          throw IoError(source, where + "invalid VIEWPOINT value '" + std::string(t[i + 1]) + "'");
    } else if (key == "DATA") {
      if (n != 1) throw IoError(source, where + "DATA needs one value");
      if (t[1] == "ascii") {
        h.encoding = PcdEncoding::ascii;
      } else if (t[1] == "binary") {
        h.encoding = PcdEncoding::binary;
      } else if (t[1] == "binary_compressed") {
        h.encoding = PcdEncoding::binary_compressed;
      } else {
        throw IoError(source, where + "unknown DATA encoding '" + std::string(t[1]) + "'");
      }
      h.data_offset = lines.offset();
      break;
    } else {
      throw IoError(source, where + "unknown PCD header keyword '" +
                                std::string(key.substr(0, 32)) + "' (not a PCD file?)");
    }
  }
  const char* names[] = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "POINTS"};
  for (const int k : {kFields, kSize, kType, kWidth, kHeight})
    if (!have[k]) throw IoError(source, std::string("PCD header has no ") + names[k] + " line");
  const std::size_t nf = h.fields.size();
  if (sizes.size() != nf || types.size() != nf || (have[kCount] && counts.size() != nf))
    throw IoError(source, "PCD header: FIELDS has " + std::to_string(nf) +
                              " entries but SIZE, TYPE or COUNT has a different number");
  for (std::size_t i = 0; i < nf; ++i) {
    PcdField& f = h.fields[i];
    long long s = 0, c = 1;
    if (!parse_integer(sizes[i], s) || (s != 1 && s != 2 && s != 4 && s != 8))
      throw IoError(source,
                    "PCD header: invalid SIZE '" + std::string(sizes[i]) + "' of field " + f.name);
    f.size = int(s);
    if (types[i].size() != 1 || (types[i][0] != 'F' && types[i][0] != 'I' && types[i][0] != 'U'))
      throw IoError(source,
                    "PCD header: invalid TYPE '" + std::string(types[i]) + "' of field " + f.name);
    f.type = types[i][0];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      throw IoError(source,
                    "PCD header: field " + f.name + " has TYPE F with SIZE " + std::to_string(s));
    if (have[kCount] && (!parse_integer(counts[i], c) || c < 1 || c > 1 << 20))
      throw IoError(
          source, "PCD header: invalid COUNT '" + std::string(counts[i]) + "' of field " + f.name);
    f.count = int(c);
    for (std::size_t j = 0; j < i; ++j)
      if (h.fields[j].name == f.name && f.name != "_")
        throw IoError(source, "PCD header: duplicate field " + f.name);
  }
  if (!have[kPoints]) h.points = h.width * h.height;
  if (h.points != h.width * h.height)
    throw IoError(source, "PCD header: POINTS " + std::to_string(h.points) +
                              " is not WIDTH * HEIGHT = " + std::to_string(h.width) + " * " +
                              std::to_string(h.height));
  if (h.points > (Index(1) << 28)) throw IoError(source, "PCD header: too many points");
  for (const char* axis : {"x", "y", "z"}) {
    const int i = h.find(axis);
    if (i < 0) throw IoError(source, std::string("PCD file has no field '") + axis + "'");
    if (h.fields[std::size_t(i)].count != 1)
      throw IoError(source, std::string("PCD field '") + axis + "' must have COUNT 1");
  }
  for (const char* colour : {"rgb", "rgba"}) {
    const int i = h.find(colour);
    if (i >= 0 && (h.fields[std::size_t(i)].size != 4 || h.fields[std::size_t(i)].count != 1 ||
                   h.fields[std::size_t(i)].type == 'I'))
      throw IoError(source,
                    std::string("PCD field '") + colour + "' must be F 4 or U 4 with COUNT 1");
  }
  return h;
}

inline void pcd_unpack_colour(std::uint32_t c, bool has_alpha, std::uint8_t* dst) {
  dst[0] = std::uint8_t(c >> 16);
  dst[1] = std::uint8_t(c >> 8);
  dst[2] = std::uint8_t(c);
  dst[3] = has_alpha ? std::uint8_t(c >> 24) : 255;
}

/// Extracts x y z and colour; element i of field f is at `base + offset[f] + i * stride[f]`
/// (binary: records; binary_compressed: field-major blocks).
template <class Scalar>
void pcd_extract(const PcdHeader& h, const std::uint8_t* base,
                 const std::vector<std::size_t>& offset, const std::vector<std::size_t>& stride,
                 PointCloud<Scalar>& cloud) {
  const int axis[3] = {h.find("x"), h.find("y"), h.find("z")};
  const int irgba = h.find("rgba");
  const int ic = irgba >= 0 ? irgba : h.find("rgb");
  const auto n = std::size_t(h.points);
  for (int k = 0; k < 3; ++k) {
    const auto f = std::size_t(axis[k]);
    const PcdField& fd = h.fields[f];
    const std::uint8_t* p = base + offset[f];
    if (fd.type == 'F' && fd.size == 4) {
      for (std::size_t i = 0; i < n; ++i, p += stride[f]) {
        float v;
        std::memcpy(&v, p, 4);  // little-endian hosts; others go through pcd_element
        if (!host_little_endian()) v = float(pcd_element(p, fd));
        cloud.xyz(k, Index(i)) = Scalar(v);
      }
    } else {
      for (std::size_t i = 0; i < n; ++i, p += stride[f])
        cloud.xyz(k, Index(i)) = Scalar(pcd_element(p, fd));
    }
  }
  if (ic >= 0) {
    const auto f = std::size_t(ic);
    const std::uint8_t* p = base + offset[f];
    for (std::size_t i = 0; i < n; ++i, p += stride[f])
      pcd_unpack_colour(std::uint32_t(pcd_load_le(p, 4)), ic == irgba, &cloud.rgba[4 * i]);
  }
}

/// @throws IoError naming the first point with an infinite coordinate (in Scalar: a value
/// beyond float's range read into a float cloud is infinite too); NaN means missing.
template <class Scalar>
void pcd_check_finite(const PointCloud<Scalar>& cloud, const std::string& source) {
  for (Index i = 0; i < cloud.xyz.cols(); ++i)
    for (int k = 0; k < 3; ++k)
      if (std::isinf(cloud.xyz(k, i)))
        throw IoError(source, "PCD point " + std::to_string(i) + ": coordinate " + "xyz"[k] +
                                  " is infinite or out of range for " +
                                  (sizeof(Scalar) == 4 ? "float" : "double"));
}

template <class Scalar>
PointCloud<Scalar> pcd_decode_unchecked(const std::uint8_t* data, std::size_t size,
                                        const std::string& source, const ReadLimits& limits) {
  const PcdHeader h = pcd_parse_header(data, size, source);
  check_limit(source, "PCD header: POINTS", std::uint64_t(h.points), limits.max_points,
              "max_points");
  PointCloud<Scalar> cloud;
  cloud.width = h.width;
  cloud.height = h.height;
  cloud.viewpoint = h.viewpoint;
  // Allocated only once the data is known to be large enough for the announced points.
  auto allocate = [&]() {
    cloud.xyz.resize(3, h.points);
    if (h.find("rgb") >= 0 || h.find("rgba") >= 0) cloud.rgba.assign(std::size_t(4 * h.points), 0);
  };
  const std::size_t point_size = h.point_size();
  const auto n = std::size_t(h.points);
  const std::uint8_t* body = data + h.data_offset;
  const std::size_t available = size - h.data_offset;
  std::vector<std::size_t> offset(h.fields.size());

  if (h.encoding == PcdEncoding::binary) {
    if (available / point_size < n)
      throw IoError(source, "PCD binary data has " + std::to_string(available) +
                                " bytes, expected " + std::to_string(n * point_size) + " (" +
                                std::to_string(n) + " points of " + std::to_string(point_size) +
                                " bytes; truncated?)");
    allocate();
    std::vector<std::size_t> stride(h.fields.size(), point_size);
    std::size_t o = 0;
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
      offset[f] = o;
      o += std::size_t(h.fields[f].size) * std::size_t(h.fields[f].count);
    }
    pcd_extract(h, body, offset, stride, cloud);
    return cloud;
  }

  if (h.encoding == PcdEncoding::binary_compressed) {
    if (available < 8)
      throw IoError(source, "PCD binary_compressed data is truncated (no size words)");
    const std::size_t compressed = std::size_t(pcd_load_le(body, 4));
    const std::size_t uncompressed = std::size_t(pcd_load_le(body + 4, 4));
    // PCL leaves the padding fields "_" out of compressed data; accept them present too.
    std::size_t unpadded = 0;
    for (const PcdField& f : h.fields)
      if (f.name != "_") unpadded += std::size_t(f.size) * std::size_t(f.count);
    const bool with_padding = uncompressed == n * point_size && unpadded != point_size;
    if (uncompressed != n * unpadded && !with_padding)
      throw IoError(source, "PCD binary_compressed: uncompressed size " +
                                std::to_string(uncompressed) +
                                " is not points * point size = " + std::to_string(n * unpadded));
    if (compressed > available - 8)
      throw IoError(source, "PCD binary_compressed: compressed size " + std::to_string(compressed) +
                                " exceeds the " + std::to_string(available - 8) +
                                " bytes in the file (truncated?)");
    check_limit(source, "PCD binary_compressed: uncompressed size", uncompressed, limits.max_bytes,
                "max_bytes");
    // LZF expands at most 264 bytes from a 3-byte back reference.
    if (uncompressed / 88 > compressed)
      throw IoError(source, "PCD binary_compressed: " + std::to_string(compressed) +
                                " bytes of LZF data cannot hold " + std::to_string(uncompressed) +
                                " bytes");
    allocate();
    std::vector<std::uint8_t> raw(uncompressed);
    if (uncompressed > 0) {
      const std::string problem = lzf_decompress(body + 8, compressed, raw.data(), raw.size());
      if (!problem.empty())
        throw IoError(source, "PCD binary_compressed: corrupt LZF data: " + problem);
    }
    // Field-major: all elements of field 0, then field 1, ...
    std::vector<std::size_t> stride(h.fields.size());
    std::size_t o = 0;
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
      stride[f] = std::size_t(h.fields[f].size) * std::size_t(h.fields[f].count);
      offset[f] = o;
      if (with_padding || h.fields[f].name != "_") o += n * stride[f];
    }
    pcd_extract(h, raw.data(), offset, stride, cloud);
    return cloud;
  }

  // ascii: one line per point, whitespace-separated elements.
  std::size_t total = 0;
  for (const PcdField& f : h.fields)
    total += std::size_t(f.count);
  std::vector<std::size_t> first(h.fields.size());
  for (std::size_t f = 0, o = 0; f < h.fields.size(); ++f) {
    first[f] = o;
    o += std::size_t(h.fields[f].count);
  }
  const int ix = h.find("x"), iy = h.find("y"), iz = h.find("z");
  const int irgb = h.find("rgb"), irgba = h.find("rgba");
  const int ic = irgba >= 0 ? irgba : irgb;
  // Every value takes at least one character and a separator.
  if (n > 0 && (available + 1) / (2 * total) < n)
    throw IoError(source, "PCD ascii data has " + std::to_string(available) +
                              " bytes, too few for " + std::to_string(n) + " points of " +
                              std::to_string(total) + " values (truncated?)");
  allocate();
  const std::string_view text(reinterpret_cast<const char*>(body), available);
  TextLines lines(text);
  std::vector<std::string_view> tok;
  for (std::size_t i = 0; i < n; ++i) {
    // Next non-empty line.
    do {
      if (!lines.next())
        throw IoError(source, "PCD ascii data ends after " + std::to_string(i) + " of " +
                                  std::to_string(n) + " points (truncated?)");
      tok = split_tokens(lines.line());
    } while (tok.empty());
    if (tok.size() != total)
      throw IoError(source, "PCD ascii point " + std::to_string(i) + " has " +
                                std::to_string(tok.size()) + " values, expected " +
                                std::to_string(total));
    auto value = [&](int f) {
      const std::string_view s = tok[first[std::size_t(f)]];
      double v = 0;
      if (!pcd_parse_double(s, v)) {
        if (s == "nan" || s == "-nan" || s == "NaN" || s == "-NaN" || s == "+nan")
          return std::numeric_limits<double>::quiet_NaN();
        throw IoError(source, "PCD ascii point " + std::to_string(i) + ": invalid number '" +
                                  std::string(s.substr(0, 32)) + "' in field " +
                                  h.fields[std::size_t(f)].name);
      }
      const PcdField& fd = h.fields[std::size_t(f)];
      return fd.type == 'F' && fd.size == 4 ? double(float(v)) : v;  // the field's precision
    };
    // (No comma initializer here: value() may throw.)
    const double x = value(ix), y = value(iy), z = value(iz);
    cloud.xyz(0, Index(i)) = Scalar(x);
    cloud.xyz(1, Index(i)) = Scalar(y);
    cloud.xyz(2, Index(i)) = Scalar(z);
    if (ic >= 0) {
      // PCL writes colour as the integer of its bits; old files hold the float value.
      const std::string_view s = tok[first[std::size_t(ic)]];
      long long iv = 0;
      std::uint32_t c = 0;
      if (parse_integer(s, iv) && iv >= 0 && iv <= 0xffffffffLL) {
        c = std::uint32_t(iv);
      } else {
        double d = 0;
        if (!pcd_parse_double(s, d))
          throw IoError(source, "PCD ascii point " + std::to_string(i) + ": invalid colour '" +
                                    std::string(s.substr(0, 32)) + "'");
        const float fl = float(d);
        std::memcpy(&c, &fl, 4);
      }
      pcd_unpack_colour(c, ic == irgba, &cloud.rgba[4 * i]);
    }
  }
  return cloud;
}

template <class Scalar>
PointCloud<Scalar> pcd_decode(const std::uint8_t* data, std::size_t size, const std::string& source,
                              const ReadLimits& limits) {
  PointCloud<Scalar> cloud = pcd_decode_unchecked<Scalar>(data, size, source, limits);
  pcd_check_finite(cloud, source);
  return cloud;
}

inline void pcd_append_number(std::string& out, double v, bool single) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[64];
  const auto r = single ? std::to_chars(buf, buf + sizeof(buf), float(v))
                        : std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

}  // namespace detail

/// @brief Parses the header of a PCD file held in memory.
/// @throws IoError naming `source` for a malformed header.
inline PcdHeader decode_pcd_header(const std::uint8_t* data, std::size_t size,
                                   const std::string& source = "<pcd>") {
  return detail::pcd_parse_header(data, size, source);
}

/// @brief Reads the header of a PCD file. @throws IoError naming the file.
inline PcdHeader read_pcd_header(const std::string& path, const ReadLimits& limits = {}) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path, limits.max_bytes);
  return detail::pcd_parse_header(bytes.data(), bytes.size(), path);
}

/// @brief Decodes a PCD file held in memory (any encoding).
/// @param limits ReadLimits::max_points bounds the cloud, max_bytes the decompressed data of
/// binary_compressed files (peak memory: the input, that data, and the cloud).
/// @throws IoError naming `source` and the problem for malformed input, an infinite
/// coordinate (also one beyond Scalar's range) or a size beyond `limits`.
template <class Scalar>
PointCloud<Scalar> decode_pcd(const std::uint8_t* data, std::size_t size,
                              const std::string& source = "<pcd>", const ReadLimits& limits = {}) {
  return detail::pcd_decode<Scalar>(data, size, source, limits);
}

/// @brief Reads a PCD file (ascii, binary or binary_compressed); see decode_pcd.
/// @throws IoError naming the file and the problem for malformed input.
template <class Scalar>
PointCloud<Scalar> read_pcd(const std::string& path, const ReadLimits& limits = {}) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path, limits.max_bytes);
  return detail::pcd_decode<Scalar>(bytes.data(), bytes.size(), path, limits);
}

/// @brief Encodes a cloud as a PCD v0.7 file.
/// @throws IoError if the cloud's buffers do not match its size.
template <class Scalar>
std::vector<std::uint8_t> encode_pcd(const PointCloud<Scalar>& cloud,
                                     PcdEncoding encoding = PcdEncoding::binary,
                                     const PcdWriteOptions& options = {},
                                     const std::string& source = "<pcd>") {
  cloud.check(source);
  const bool colour = cloud.has_colour();
  const bool rgba_field = options.colour_field == PcdColourField::rgba;
  const int xyz_size = options.double_precision ? 8 : 4;
  const auto n = std::size_t(cloud.size());
  std::string head = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
  head += colour ? (rgba_field ? "FIELDS x y z rgba\n" : "FIELDS x y z rgb\n") : "FIELDS x y z\n";
  const std::string s = std::to_string(xyz_size);
  head += "SIZE " + s + " " + s + " " + s + (colour ? " 4\n" : "\n");
  // PCL writes an rgb field as U in ascii files (its integer value), F otherwise.
  const bool colour_u = rgba_field || encoding == PcdEncoding::ascii;
  head += colour ? (colour_u ? "TYPE F F F U\n" : "TYPE F F F F\n") : "TYPE F F F\n";
  head += colour ? "COUNT 1 1 1 1\n" : "COUNT 1 1 1\n";
  head +=
      "WIDTH " + std::to_string(cloud.width) + "\nHEIGHT " + std::to_string(cloud.height) + "\n";
  head += "VIEWPOINT";
  for (const double v : cloud.viewpoint) {
    head += ' ';
    detail::pcd_append_number(head, v, false);
  }
  head += "\nPOINTS " + std::to_string(n) + "\nDATA ";
  head += encoding == PcdEncoding::ascii    ? "ascii\n"
          : encoding == PcdEncoding::binary ? "binary\n"
                                            : "binary_compressed\n";
  auto colour_word = [&](std::size_t i) {
    const std::uint8_t* c = &cloud.rgba[4 * i];
    return (std::uint32_t(c[3]) << 24) | (std::uint32_t(c[0]) << 16) | (std::uint32_t(c[1]) << 8) |
           std::uint32_t(c[2]);
  };

  std::vector<std::uint8_t> out(head.begin(), head.end());
  if (encoding == PcdEncoding::ascii) {
    std::string body;
    body.reserve(n * 32);
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (k > 0) body += ' ';
        detail::pcd_append_number(body, double(cloud.xyz(k, Index(i))), !options.double_precision);
      }
      if (colour) {
        body += ' ';
        body += std::to_string(colour_word(i));
      }
      body += '\n';
    }
    out.insert(out.end(), body.begin(), body.end());
    return out;
  }
  const std::size_t point_size = std::size_t(3 * xyz_size + (colour ? 4 : 0));
  std::vector<std::uint8_t> raw(n * point_size);
  // binary: record stride point_size; compressed: field-major blocks.
  const bool soa = encoding == PcdEncoding::binary_compressed;
  auto put = [&](std::size_t field, std::size_t i, std::uint64_t bits, int bytes) {
    const std::size_t at =
        soa ? n * std::size_t(field) * std::size_t(xyz_size) + i * std::size_t(bytes)
            : i * point_size + field * std::size_t(xyz_size);
    detail::pcd_store_le(&raw[at], bits, bytes);
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      std::uint64_t bits = 0;
      if (options.double_precision) {
        const double v = double(cloud.xyz(k, Index(i)));
        std::memcpy(&bits, &v, 8);
      } else {
        const float v = float(cloud.xyz(k, Index(i)));
        std::uint32_t b32;
        std::memcpy(&b32, &v, 4);
        bits = b32;
      }
      put(std::size_t(k), i, bits, xyz_size);
    }
    if (colour) put(3, i, colour_word(i), 4);
  }
  if (!soa) {
    out.insert(out.end(), raw.begin(), raw.end());
    return out;
  }
  const std::vector<std::uint8_t> z = detail::lzf_compress(raw.data(), raw.size());
  if (raw.size() > 0xffffffffu || z.size() > 0xffffffffu)
    throw IoError(source, "cloud too large for binary_compressed");
  std::uint8_t sizes[8];
  detail::pcd_store_le(sizes, z.size(), 4);
  detail::pcd_store_le(sizes + 4, raw.size(), 4);
  out.insert(out.end(), sizes, sizes + 8);
  out.insert(out.end(), z.begin(), z.end());
  return out;
}

/// @brief Writes a cloud as a PCD v0.7 file (organized when height > 1).
/// @throws IoError naming the file for an inconsistent cloud or a write error.
template <class Scalar>
void write_pcd(const std::string& path, const PointCloud<Scalar>& cloud,
               PcdEncoding encoding = PcdEncoding::binary, const PcdWriteOptions& options = {}) {
  const std::vector<std::uint8_t> bytes = encode_pcd(cloud, encoding, options, path);
  detail::write_file_bytes(path, bytes.data(), bytes.size());
}

}  // namespace io
}  // namespace abcm
