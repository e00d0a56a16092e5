// SPDX-License-Identifier: BSD-3-Clause
/// @file ply.hpp
/// @brief PLY (Stanford polygon) files: points with optional colour and normals, and
/// triangle meshes; ascii, binary_little_endian and binary_big_endian read, ascii and
/// binary_little_endian written.
///
/// Reading takes the `vertex` element's `x y z` (required, any numeric type),
/// `red green blue [alpha]` (integers 0..255, or floats in [0, 1]) and `nx ny nz`,
/// and the `face` element's `vertex_indices` (or `vertex_index`) list; polygons
/// with more than three corners are split into a triangle fan. Every other
/// element and property is skipped. Malformed headers, truncated data,
/// out-of-range indices and garbage are rejected with an IoError naming the
/// file and the problem.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "../core/config.hpp"
#include "detail/text.hpp"
#include "error.hpp"
#include "limits.hpp"
#include "point_cloud.hpp"

namespace abcm {
namespace io {

/// @brief A triangle mesh, or a point set when `triangles` is empty.
template <class Scalar_>
struct Mesh {
  /// Coordinate type.
  using Scalar = Scalar_;
  /// Vertex positions, 3 x V.
  Points3<Scalar> vertices;
  /// Empty, or 4 * V bytes r, g, b, a per vertex.
  std::vector<std::uint8_t> rgba;
  /// Empty (0 columns), or 3 x V vertex normals.
  Points3<Scalar> normals;
  /// Triangles as vertex index triples (empty for a point set).
  std::vector<std::array<Index, 3>> triangles;

  /// Number of vertices.
  Index vertex_count() const { return vertices.cols(); }

  /// @brief Checks that colour, normals and indices match the vertices.
  /// @throws IoError naming `source` otherwise.
  void check(const std::string& source) const {
    const Index v = vertices.cols();
    if (!rgba.empty() && rgba.size() != static_cast<std::size_t>(4 * v))
      throw IoError(source, "mesh colour has " + std::to_string(rgba.size()) +
                                " bytes, expected 4 per vertex");
    if (normals.cols() != 0 && normals.cols() != v)
      throw IoError(source, "mesh has " + std::to_string(normals.cols()) + " normals for " +
                                std::to_string(v) + " vertices");
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (const Index i : triangles[t])
        if (i < 0 || i >= v)
          throw IoError(source, "triangle " + std::to_string(t) + " has vertex index " +
                                    std::to_string(i) + " out of range (" + std::to_string(v) +
                                    " vertices)");
  }
};

/// Single-precision mesh.
using Meshf = Mesh<float>;
/// Double-precision mesh.
using Meshd = Mesh<double>;

/// PLY data encodings.
enum class PlyFormat {
  ascii,                 ///< text
  binary_little_endian,  ///< binary, least significant byte first
  binary_big_endian      ///< binary, most significant byte first (read only)
};

/// @brief Options of the PLY writer.
struct PlyWriteOptions {
  PlyFormat format = PlyFormat::binary_little_endian;  ///< ascii or binary_little_endian
  bool double_precision = false;  ///< coordinates and normals as double instead of float
};

namespace detail {

/// A PLY scalar type: size in bytes, float or not, signed or not.
struct PlyType {
  int size = 0;
  bool is_float = false;
  bool is_signed = false;
};

inline bool ply_type(std::string_view name, PlyType& t) {
  struct Entry {
    const char* name;
    PlyType type;
  };
  static const Entry table[] = {
      {"char", {1, false, true}},    {"int8", {1, false, true}},    {"uchar", {1, false, false}},
      {"uint8", {1, false, false}},  {"short", {2, false, true}},   {"int16", {2, false, true}},
      {"ushort", {2, false, false}}, {"uint16", {2, false, false}}, {"int", {4, false, true}},
      {"int32", {4, false, true}},   {"uint", {4, false, false}},   {"uint32", {4, false, false}},
      {"float", {4, true, true}},    {"float32", {4, true, true}},  {"double", {8, true, true}},
      {"float64", {8, true, true}}};
  for (const Entry& e : table)
    if (name == e.name) {
      t = e.type;
      return true;
    }
  return false;
}

struct PlyProperty {
  std::string name;
  PlyType type;
  bool is_list = false;
  PlyType count_type;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

/// Reads successive values from ascii tokens or binary bytes.
class PlyCursor {
 public:
  PlyCursor(const std::uint8_t* data, std::size_t size, PlyFormat format, const std::string& source)
      : data_(data), size_(size), format_(format), source_(source) {}

  std::size_t remaining() const { return size_ - pos_; }

  double next(const PlyType& t, const char* what) {
    if (format_ == PlyFormat::ascii) return next_ascii(t, what);
    if (remaining() < std::size_t(t.size))
      throw IoError(source_, std::string("PLY data truncated while reading ") + what);
    std::uint64_t bits = 0;
    const std::uint8_t* p = data_ + pos_;
    if (format_ == PlyFormat::binary_little_endian) {
      for (int i = t.size - 1; i >= 0; --i)
        bits = (bits << 8) | p[i];
    } else {
      for (int i = 0; i < t.size; ++i)
        bits = (bits << 8) | p[i];
    }
    pos_ += std::size_t(t.size);
    if (t.is_float) {
      if (t.size == 4) {
        const auto b = std::uint32_t(bits);
        float f;
        std::memcpy(&f, &b, 4);
        return double(f);
      }
      double d;
      std::memcpy(&d, &bits, 8);
      return d;
    }
    if (!t.is_signed) return double(bits);
    const int shift = 64 - 8 * t.size;
    return double(std::int64_t(bits << shift) >> shift);
  }

 private:
  double next_ascii(const PlyType& t, const char* what) {
    while (pos_ < size_ && (data_[pos_] == ' ' || data_[pos_] == '\t' || data_[pos_] == '\r' ||
                            data_[pos_] == '\n'))
      ++pos_;
    const std::size_t start = pos_;
    while (pos_ < size_ && !(data_[pos_] == ' ' || data_[pos_] == '\t' || data_[pos_] == '\r' ||
                             data_[pos_] == '\n'))
      ++pos_;
    if (pos_ == start)
      throw IoError(source_, std::string("PLY data ends while reading ") + what + " (truncated?)");
    const std::string_view token(reinterpret_cast<const char*>(data_ + start), pos_ - start);
    double v = 0;
    if (parse_decimal(token, v) != DecimalParse::ok)
      throw IoError(source_, std::string("PLY ascii data: invalid number '") +
                                 std::string(token.substr(0, 32)) + "' in " + what);
    if (t.is_float && t.size == 4) v = double(float(v));  // the property's precision
    if (!t.is_float && (std::floor(v) != v))
      throw IoError(
          source_,
          std::string("PLY ascii data: non-integer value for an integer property in ") + what);
    return v;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  PlyFormat format_;
  const std::string& source_;
};

/// A value read from a file, as text for a message (no cast that could overflow).
inline std::string ply_number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

template <class Scalar>
Mesh<Scalar> ply_decode(const std::uint8_t* data, std::size_t size, const std::string& source,
                        const ReadLimits& limits) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (size < 4 || text.substr(0, 3) != "ply" || (text[3] != '\n' && text[3] != '\r'))
    throw IoError(source, "not a PLY file (missing 'ply' magic line)");
  std::vector<PlyElement> elements;
  std::set<std::string> element_names, property_names;  // duplicates in O(log n), not O(n)
  PlyFormat format = PlyFormat::ascii;
  bool have_format = false;
  std::size_t body = 0;
  TextLines lines(text);
  constexpr std::size_t max_header = std::size_t(1) << 20;
  for (;;) {
    if (lines.offset() > max_header || !lines.next())
      throw IoError(source, "PLY header has no end_header line (truncated?)");
    const std::string where = "PLY header line " + std::to_string(lines.number()) + ": ";
    if (has_control_bytes(lines.line(), false))
      throw IoError(source, where + "binary garbage in the header");
    const std::vector<std::string_view> t = split_tokens(lines.line());
    if (lines.number() == 1 || t.empty()) continue;  // "ply"
    const std::string_view key = t[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      body = lines.offset();
      break;
    }
    if (key == "format") {
      if (have_format) throw IoError(source, where + "duplicate format line");
      have_format = true;
      if (t.size() != 3 || t[2] != "1.0")
        throw IoError(source, where + "expected 'format <encoding> 1.0'");
      if (t[1] == "ascii") {
        format = PlyFormat::ascii;
      } else if (t[1] == "binary_little_endian") {
        format = PlyFormat::binary_little_endian;
      } else if (t[1] == "binary_big_endian") {
        format = PlyFormat::binary_big_endian;
      } else {
        throw IoError(source, where + "unknown PLY format '" + std::string(t[1]) + "'");
      }
    } else if (key == "element") {
      long long count = -1;
      if (t.size() != 3) throw IoError(source, where + "expected 'element <name> <count>'");
      if (!parse_integer(t[2], count) || count < 0 || count > (1LL << 31))
        throw IoError(source, where + "invalid element count '" + std::string(t[2]) + "'");
      if (!element_names.insert(std::string(t[1])).second)
        throw IoError(source, where + "duplicate element " + std::string(t[1]));
      elements.push_back(PlyElement{std::string(t[1]), std::uint64_t(count), {}});
      property_names.clear();
    } else if (key == "property") {
      if (elements.empty()) throw IoError(source, where + "property before any element");
      PlyProperty p;
      if (t.size() == 5 && t[1] == "list") {
        p.is_list = true;
        if (!ply_type(t[2], p.count_type) || p.count_type.is_float)
          throw IoError(source, where + "invalid list count type '" + std::string(t[2]) + "'");
        if (!ply_type(t[3], p.type))
          throw IoError(source, where + "unknown property type '" + std::string(t[3]) + "'");
        p.name = std::string(t[4]);
      } else if (t.size() == 3) {
        if (!ply_type(t[1], p.type))
          throw IoError(source, where + "unknown property type '" + std::string(t[1]) + "'");
        p.name = std::string(t[2]);
      } else {
        throw IoError(
            source,
            where +
                "expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      if (!property_names.insert(p.name).second)
        throw IoError(source, where + "duplicate property " + p.name);
      elements.back().properties.push_back(p);
    } else {
      throw IoError(source,
                    where + "unknown PLY header keyword '" + std::string(key.substr(0, 32)) + "'");
    }
  }
  if (!have_format) throw IoError(source, "PLY header has no format line");

  Mesh<Scalar> mesh;
  PlyCursor cur(data + body, size - body, format, source);
  bool vertex_done = false;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    if (e.properties.empty() && e.count > 0)
      throw IoError(source, "PLY element " + e.name + " has no properties");
    if (is_face && !vertex_done)
      throw IoError(source, "PLY face element before the vertex element");
    // The least number of bytes an entry takes, so that a garbage count fails before
    // anything is allocated.
    std::uint64_t least = 0;
    for (const PlyProperty& p : e.properties)
      least += format == PlyFormat::ascii
                   ? 2
                   : std::uint64_t(p.is_list ? p.count_type.size : p.type.size);
    if (e.count > 0 && e.count * least > cur.remaining() + 1)
      throw IoError(source, "PLY data truncated: element " + e.name + " has " +
                                std::to_string(e.count) + " entries but only " +
                                std::to_string(cur.remaining()) + " bytes remain");
    if (is_vertex || is_face)
      check_limit(source, "PLY element " + e.name + ": count", e.count, limits.max_points,
                  "max_points");
    int slot[10];  // x y z red green blue alpha nx ny nz -> property index
    std::fill(slot, slot + 10, -1);
    int face_list = -1;
    if (is_vertex) {
      const char* names[10] = {"x", "y", "z", "red", "green", "blue", "alpha", "nx", "ny", "nz"};
      for (std::size_t p = 0; p < e.properties.size(); ++p)
        for (int k = 0; k < 10; ++k)
          if (e.properties[p].name == names[k]) {
            if (e.properties[p].is_list)
              throw IoError(source,
                            "PLY vertex property " + e.properties[p].name + " must not be a list");
            slot[k] = int(p);
          }
      for (int k = 0; k < 3; ++k)
        if (slot[k] < 0)
          throw IoError(source, std::string("PLY vertex element has no property ") + names[k]);
      if ((slot[3] >= 0) != (slot[4] >= 0) || (slot[3] >= 0) != (slot[5] >= 0))
        throw IoError(source, "PLY vertex colour needs all of red, green and blue");
      if ((slot[7] >= 0) != (slot[8] >= 0) || (slot[7] >= 0) != (slot[9] >= 0))
        throw IoError(source, "PLY vertex normals need all of nx, ny and nz");
      mesh.vertices.resize(3, Index(e.count));
      if (slot[3] >= 0) mesh.rgba.assign(std::size_t(4 * e.count), 255);
      if (slot[7] >= 0) mesh.normals.resize(3, Index(e.count));
    } else if (is_face) {
      for (std::size_t p = 0; p < e.properties.size(); ++p)
        if (e.properties[p].is_list &&
            (e.properties[p].name == "vertex_indices" || e.properties[p].name == "vertex_index"))
          face_list = int(p);
      if (face_list < 0) throw IoError(source, "PLY face element has no vertex_indices list");
      mesh.triangles.reserve(std::size_t(e.count));
    }
    std::vector<Index> poly;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      double values[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        if (!prop.is_list) {
          const double v = cur.next(prop.type, prop.name.c_str());
          for (int k = 0; k < 10; ++k)
            if (slot[k] == int(p))
              values[k] = prop.type.is_float && k >= 3 && k <= 6 ? v * 255.0 : v;
          continue;
        }
        const double n = cur.next(prop.count_type, prop.name.c_str());
        if (!(n >= 0 && n <= double(cur.remaining())))
          throw IoError(source, "PLY " + e.name + " " + std::to_string(i) +
                                    ": invalid list length " + ply_number_text(n));
        const auto len = std::size_t(n);
        poly.clear();
        for (std::size_t k = 0; k < len; ++k) {
          const double v = cur.next(prop.type, prop.name.c_str());
          if (int(p) == face_list) {
            if (!(v >= 0 && v < double(mesh.vertices.cols())))
              throw IoError(source, "PLY face " + std::to_string(i) + ": vertex index " +
                                        ply_number_text(v) + " out of range (" +
                                        std::to_string(mesh.vertices.cols()) + " vertices)");
            poly.push_back(Index(v));
          }
        }
        if (int(p) == face_list) {
          if (len < 3)
            throw IoError(source, "PLY face " + std::to_string(i) + " has " + std::to_string(len) +
                                      " vertices, at least 3 needed");
          check_limit(source, "PLY face " + std::to_string(i) + ": triangles so far",
                      std::uint64_t(mesh.triangles.size() + len - 2), limits.max_points,
                      "max_points");
          for (std::size_t k = 1; k + 1 < len; ++k)
            mesh.triangles.push_back({poly[0], poly[k], poly[k + 1]});
        }
      }
      if (is_vertex) {
        const Index c = Index(i);
        mesh.vertices.col(c) << Scalar(values[0]), Scalar(values[1]), Scalar(values[2]);
        if (!mesh.vertices.col(c).allFinite())
          throw IoError(source, "PLY vertex " + std::to_string(i) +
                                    ": non-finite coordinate (or beyond the range of " +
                                    (sizeof(Scalar) == 4 ? "float)" : "double)"));
        if (slot[3] >= 0)
          for (int k = 0; k < 4; ++k) {
            if (k == 3 && slot[6] < 0) break;
            const double v = std::round(std::min(255.0, std::max(0.0, values[3 + k])));
            mesh.rgba[std::size_t(4 * i) + std::size_t(k)] = std::uint8_t(v);
          }
        if (slot[7] >= 0) {
          mesh.normals.col(c) << Scalar(values[7]), Scalar(values[8]), Scalar(values[9]);
          if (!mesh.normals.col(c).allFinite())
            throw IoError(source, "PLY vertex " + std::to_string(i) + ": non-finite normal");
        }
      }
    }
    vertex_done = vertex_done || is_vertex;
  }
  bool have_vertex = false;
  for (const PlyElement& e : elements)
    have_vertex = have_vertex || e.name == "vertex";
  if (!have_vertex) throw IoError(source, "PLY file has no vertex element");
  return mesh;
}

inline void ply_append(std::vector<std::uint8_t>& out, double v, bool dbl, bool ascii) {
  if (ascii) {
    char buf[64];
    const auto r = dbl ? std::to_chars(buf, buf + sizeof(buf), v)
                       : std::to_chars(buf, buf + sizeof(buf), float(v));
    out.insert(out.end(), buf, r.ptr);
    return;
  }
  std::uint64_t bits;
  int n;
  if (dbl) {
    std::memcpy(&bits, &v, 8);
    n = 8;
  } else {
    const float f = float(v);
    std::uint32_t b;
    std::memcpy(&b, &f, 4);
    bits = b;
    n = 4;
  }
  for (int i = 0; i < n; ++i)
    out.push_back(std::uint8_t(bits >> (8 * i)));
}

inline void ply_append_int(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes, bool ascii) {
  if (ascii) {
    const std::string s = std::to_string(v);
    out.insert(out.end(), s.begin(), s.end());
    return;
  }
  for (int i = 0; i < bytes; ++i)
    out.push_back(std::uint8_t(v >> (8 * i)));
}

}  // namespace detail

/// @brief Decodes a PLY file held in memory.
/// @param limits ReadLimits::max_points bounds the vertices and the triangles (peak memory:
/// the input and the mesh).
/// @throws IoError naming `source` and the problem (also for a non-finite vertex or normal,
/// in Scalar, and a size beyond `limits`).
template <class Scalar>
Mesh<Scalar> decode_ply(const std::uint8_t* data, std::size_t size,
                        const std::string& source = "<ply>", const ReadLimits& limits = {}) {
  return detail::ply_decode<Scalar>(data, size, source, limits);
}

/// @brief Reads a PLY file (points or a mesh); see decode_ply.
/// @throws IoError naming the file and the problem.
template <class Scalar>
Mesh<Scalar> read_ply(const std::string& path, const ReadLimits& limits = {}) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path, limits.max_bytes);
  return detail::ply_decode<Scalar>(bytes.data(), bytes.size(), path, limits);
}

/// @brief Encodes a mesh (or a point set, without triangles) as PLY.
/// @throws IoError for inconsistent buffers, non-finite coordinates or big-endian output.
template <class Scalar>
std::vector<std::uint8_t> encode_ply(const Mesh<Scalar>& mesh, const PlyWriteOptions& options = {},
                                     const std::string& source = "<ply>") {
  mesh.check(source);
  if (options.format == PlyFormat::binary_big_endian)
    throw IoError(source, "writing binary_big_endian PLY is not supported");
  const bool ascii = options.format == PlyFormat::ascii;
  const bool dbl = options.double_precision;
  const Index nv = mesh.vertices.cols();
  const bool colour = !mesh.rgba.empty();
  const bool normals = mesh.normals.cols() == nv && nv > 0;
  std::string h = "ply\nformat ";
  h += ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  h += "comment written by abcm\nelement vertex " + std::to_string(nv) + "\n";
  const char* ft = dbl ? "double" : "float";
  for (const char* p : {"x", "y", "z"})
    h += std::string("property ") + ft + " " + p + "\n";
  if (normals)
    for (const char* p : {"nx", "ny", "nz"})
      h += std::string("property ") + ft + " " + p + "\n";
  if (colour)
    h += "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
  if (!mesh.triangles.empty())
    h += "element face " + std::to_string(mesh.triangles.size()) +
         "\nproperty list uchar int vertex_indices\n";
  h += "end_header\n";
  std::vector<std::uint8_t> out(h.begin(), h.end());
  out.reserve(out.size() + std::size_t(nv) * 32 + mesh.triangles.size() * 16);
  for (Index i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double v = double(mesh.vertices(k, i));
      if (!std::isfinite(v))
        throw IoError(source, "vertex " + std::to_string(i) +
                                  " has a non-finite coordinate (PLY has no missing points)");
      if (ascii && k > 0) out.push_back(' ');
      detail::ply_append(out, v, dbl, ascii);
    }
    if (normals)
      for (int k = 0; k < 3; ++k) {
        if (ascii) out.push_back(' ');
        detail::ply_append(out, double(mesh.normals(k, i)), dbl, ascii);
      }
    if (colour)
      for (int k = 0; k < 4; ++k) {
        if (ascii) out.push_back(' ');
        detail::ply_append_int(out, mesh.rgba[std::size_t(4 * i + k)], 1, ascii);
      }
    if (ascii) out.push_back('\n');
  }
  for (const auto& t : mesh.triangles) {
    detail::ply_append_int(out, 3, 1, ascii);
    for (const Index v : t) {
      if (ascii) out.push_back(' ');
      detail::ply_append_int(out, std::uint64_t(std::uint32_t(std::int32_t(v))), 4, ascii);
    }
    if (ascii) out.push_back('\n');
  }
  return out;
}

/// @brief Writes a mesh (or a point set) as a PLY file.
/// @throws IoError naming the file for inconsistent buffers or a write error.
template <class Scalar>
void write_ply(const std::string& path, const Mesh<Scalar>& mesh,
               const PlyWriteOptions& options = {}) {
  const std::vector<std::uint8_t> bytes = encode_ply(mesh, options, path);
  detail::write_file_bytes(path, bytes.data(), bytes.size());
}

/// @brief The valid points (three finite coordinates) of a cloud, with their colour, as
/// a point set for PLY (PLY has no organized layout and no missing points).
template <class Scalar>
Mesh<Scalar> points_of(const PointCloud<Scalar>& cloud) {
  Mesh<Scalar> m;
  Index n = 0;
  for (Index i = 0; i < cloud.xyz.cols(); ++i)
    n += cloud.is_valid(i) ? 1 : 0;
  m.vertices.resize(3, n);
  if (cloud.has_colour()) m.rgba.resize(std::size_t(4 * n));
  Index k = 0;
  for (Index i = 0; i < cloud.xyz.cols(); ++i) {
    if (!cloud.is_valid(i)) continue;
    m.vertices.col(k) = cloud.xyz.col(i);
    if (cloud.has_colour())
      std::copy(cloud.rgba.begin() + 4 * i, cloud.rgba.begin() + 4 * i + 4, m.rgba.begin() + 4 * k);
    ++k;
  }
  return m;
}

/// @brief Writes the valid points of a cloud (with colour) as a PLY point set.
/// @throws IoError naming the file for inconsistent buffers or a write error.
template <class Scalar>
void write_ply(const std::string& path, const PointCloud<Scalar>& cloud,
               const PlyWriteOptions& options = {}) {
  cloud.check(path);
  write_ply(path, points_of(cloud), options);
}

}  // namespace io
}  // namespace abcm
