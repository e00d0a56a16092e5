// SPDX-License-Identifier: BSD-3-Clause
// Regression tests of issue 15: hostile inputs that once escaped as other exceptions, ran
// out of stack, took quadratic time or unbounded memory. Each input is generated here; each
// test asserts the abcm::io error (or the correct result) and that the ReadLimits hold.
#include <abcm/io.hpp>
#include <abcm/sim/template_io.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "png_chunks.hpp"
#include "temp_path.hpp"

using abcm::Index;
using abcm::io::IoError;
using abcm::io::Json;
using abcm::io::JsonError;
using abcm::io::ReadLimits;
using abcm::test::Bytes;
using abcm::test::temp_path;

namespace {

Bytes bytes_of(const std::string& s) {
  return Bytes(s.begin(), s.end());
}

// A garment template document: a counter-clockwise regular n-gon of radius r (metres),
// one opening per edge from 0 to `openings` - 1, no branches.
Json template_doc(int n, double r, int openings) {
  Json outline = Json::array();
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.141592653589793 * i / n;
    outline.push_back(Json::array({r * std::cos(a), r * std::sin(a)}));
  }
  Json ops = Json::array();
  for (int k = 0; k < openings; ++k)
    ops.push_back(Json::object({{"name", "o" + std::to_string(k)}, {"from", k}, {"to", k + 1}}));
  return Json::object({{"format", "abcm-garment-template"},
                       {"format_version", 1},
                       {"category", "skirt"},
                       {"size", "child"},
                       {"outline", outline},
                       {"openings", ops},
                       {"entry_opening", "o0"},
                       {"skeleton", Json::object({{"center", Json::array({0.0, 0.0})},
                                                  {"branches", Json::array()}})}});
}

}  // namespace

TEST_CASE("hostile yaml: a non-string flow-mapping key is an abcm::io error or a name",
          "[io][yaml][hostile]") {
  // .inf, .nan and numbers are keys by their text (they once escaped as invalid_argument).
  const Json v = abcm::io::parse_yaml("a: {.inf: 1, .nan: 2, 1e400: 3, true: 4}", "k.yaml");
  CHECK(v.at("a").at(".inf").as_number() == 1);
  CHECK(v.at("a").at(".nan").as_number() == 2);
  CHECK(v.at("a").at("1e400").as_number() == 3);
  CHECK(v.at("a").at("true").as_number() == 4);
  // Collections and null are not keys.
  for (const char* doc : {"a: {[1, 2]: 1}", "a: {{b: 1}: 2}", "a: {~: 1}", "a: {: 1}"}) {
    INFO(doc);
    CHECK_THROWS_AS(abcm::io::parse_yaml(doc, "k.yaml"), JsonError);
    CHECK_THROWS_WITH(abcm::io::parse_yaml(doc, "k.yaml"),
                      Catch::StartsWith("abcm::io: k.yaml:1:") &&
                          Catch::Contains("mapping keys must be scalars"));
  }
  CHECK_THROWS_WITH(abcm::io::parse_yaml("a: {.inf: 1, .inf: 2}", "k.yaml"),
                    Catch::Contains("k.yaml:1:14: duplicate key \".inf\""));
}

TEST_CASE("hostile yaml: deep block and flow nesting stops at max_depth", "[io][yaml][hostile]") {
  // 60 KB of "- - - ..." on one line (once: > 5 s, then a stack overflow).
  std::string line;
  while (line.size() < 60000)
    line += "- ";
  line += "x";
  CHECK_THROWS_WITH(
      abcm::io::parse_yaml(line, "deep.yaml"),
      Catch::StartsWith("abcm::io: deep.yaml:1:") && Catch::Contains("nesting deeper than 512"));
  // The same nesting as indented lines, as flow collections, and mixed.
  std::string lines;
  for (int d = 0; d < 30000; ++d)
    lines += std::string(std::size_t(d), ' ') + "-\n";
  CHECK_THROWS_WITH(abcm::io::parse_yaml(lines, "deep.yaml"), Catch::Contains("nesting deeper"));
  CHECK_THROWS_WITH(abcm::io::parse_yaml("a: " + std::string(30000, '['), "deep.yaml"),
                    Catch::Contains("nesting deeper"));
  // The limit is the caller's: depth d passes with max_depth d and fails with d - 1.
  std::string ten;
  for (int d = 0; d < 10; ++d)
    ten += "- ";
  ten += "x";
  ReadLimits limits;
  limits.max_depth = 10;
  Json v = abcm::io::parse_yaml(ten, "ten.yaml", limits);
  for (int d = 0; d < 10; ++d)
    v = Json(v.at(0));
  CHECK(v.as_string() == "x");
  limits.max_depth = 9;
  CHECK_THROWS_WITH(abcm::io::parse_yaml(ten, "ten.yaml", limits),
                    Catch::Contains("nesting deeper than 9"));
  CHECK_THROWS_WITH(abcm::io::parse_json("[[[[[[[[[[1]]]]]]]]]]", "ten.json", limits),
                    Catch::Contains("ten.json:1:10: nesting deeper than 9"));
}

TEST_CASE("hostile json and yaml: 70,000 keys parse; a duplicate is found at its position",
          "[io][json][yaml][hostile]") {
  constexpr int n = 70000;
  std::string json = "{";
  std::string yaml;
  for (int i = 0; i < n; ++i) {
    json += (i ? ",\n\"k" : "\n\"k") + std::to_string(i) + "\": " + std::to_string(i);
    yaml += "k" + std::to_string(i) + ": " + std::to_string(i) + "\n";
  }
  const Json j = abcm::io::parse_json(json + "}", "keys.json");
  REQUIRE(j.size() == std::size_t(n));
  CHECK(j.as_object().back().second.as_number() == n - 1);
  const Json y = abcm::io::parse_yaml(yaml, "keys.yaml");
  REQUIRE(y.size() == std::size_t(n));
  // A repeat of key 123 as the last member: reported where the repeat is.
  CHECK_THROWS_WITH(abcm::io::parse_json(json + ",\n\"k123\": 0}", "keys.json"),
                    Catch::Equals("abcm::io: keys.json:70002:1: duplicate key \"k123\""));
  CHECK_THROWS_WITH(abcm::io::parse_yaml(yaml + "k123: 0\n", "keys.yaml"),
                    Catch::Equals("abcm::io: keys.yaml:70001:1: duplicate key \"k123\""));
  // The first repeat in document order is the one reported.
  CHECK_THROWS_WITH(abcm::io::parse_json(R"({"b":1,"a":2,"c":3,"d":4,"e":5,"f":6,"g":7,"h":8,)"
                                         R"("i":9,"c":0,"a":0})",
                                         "d.json"),
                    Catch::Contains("duplicate key \"c\""));
}

TEST_CASE("hostile json and yaml: max_values and max_bytes bound the document",
          "[io][json][yaml][hostile]") {
  ReadLimits limits;
  limits.max_values = 1000;
  std::string arr = "[0";
  for (int i = 1; i < 999; ++i)
    arr += ",0";
  CHECK(abcm::io::parse_json(arr + "]", "v.json", limits).size() == 999);  // 1000 values
  CHECK_THROWS_WITH(abcm::io::parse_json(arr + ",0]", "v.json", limits),
                    Catch::Contains("more than 1000 values (ReadLimits::max_values)"));
  CHECK_THROWS_WITH(abcm::io::parse_yaml("a: [" + arr.substr(1) + ",0,0]", "v.yaml", limits),
                    Catch::Contains("ReadLimits::max_values"));
  const std::string path = temp_path("big.json");
  {
    std::ofstream out(path);
    out << arr << "]";
  }
  limits.max_bytes = 100;
  CHECK_THROWS_WITH(abcm::io::read_json(path, limits),
                    Catch::Contains("exceeds the limit 100 (ReadLimits::max_bytes)"));
  CHECK_THROWS_AS(abcm::io::read_yaml(path, limits), IoError);
  limits = ReadLimits{};
  CHECK(abcm::io::read_json(path, limits).size() == 999);
  std::filesystem::remove(path);
}

TEST_CASE("hostile templates: large templates validate once; out-of-range coordinates fail",
          "[io][sim][hostile]") {
  // 4096 vertices with 4000 openings (once: one O(n^2) check per opening, 15 s for 64 KB).
  const Json big = template_doc(int(abcm::sim::kMaxTemplateVertices), 0.5, 4000);
  const auto t = abcm::sim::template_from_json<double>(abcm::io::parse_json(big.dump(), "b.json"));
  CHECK(t.openings.size() == 4000);
  const auto tf = abcm::sim::template_from_json<float>(abcm::io::parse_json(big.dump(), "b.json"));
  CHECK(tf.outline.allFinite());
  // One vertex more than supported: rejected at the outline.
  const Json too_many = template_doc(int(abcm::sim::kMaxTemplateVertices) + 1, 0.5, 1);
  CHECK_THROWS_WITH(
      abcm::sim::template_from_json<double>(abcm::io::parse_json(too_many.dump(), "m.json")),
      Catch::Contains("m.json:") && Catch::Contains("to 4096 points"));
  // 1e39 is a double but not a float (once: Inf from template_from_json<float>); 1e30 is
  // a float but not a garment.
  for (const char* big_number : {"1e39", "1e30", "-1e39"}) {
    std::string doc = template_doc(4, 0.3, 1).dump();
    const std::string first = std::to_string(0.3);
    doc.replace(doc.find("0.3"), 3, big_number);
    INFO(doc);
    const Json j = abcm::io::parse_json(doc, "far.json");
    CHECK_THROWS_AS(abcm::sim::template_from_json<float>(j), JsonError);
    CHECK_THROWS_WITH(abcm::sim::template_from_json<double>(j),
                      Catch::Contains("far.json:1:") && Catch::Contains("beyond 1000 m"));
  }
  // Duplicate opening names and second branches: found in O(k log k), at the opening.
  Json dup = template_doc(8, 0.3, 3);
  dup.at("openings").at(2).set("name", "o0");
  CHECK_THROWS_WITH(
      abcm::sim::template_from_json<double>(abcm::io::parse_json(dup.dump(2), "dup.json")),
      Catch::Contains("duplicate opening name 'o0'"));
}

TEST_CASE("hostile png: the pixel limit holds before any allocation; low bit depths stream",
          "[io][png][hostile]") {
  using abcm::test::ihdr_body;
  using abcm::test::png_of_chunks;
  using abcm::test::zlib_compress;
  // 16384 x 16383 RGBA (once: > 3 GB); a few bytes of data.
  const Bytes small_idat = zlib_compress(Bytes(64, 0));
  const Bytes huge = png_of_chunks(
      {{"IHDR", ihdr_body(16384, 16383, 8, 6, 0)}, {"IDAT", small_idat}, {"IEND", {}}});
  CHECK_THROWS_WITH(abcm::io::decode_png8(huge.data(), huge.size(), "huge.png"),
                    Catch::StartsWith("abcm::io: huge.png: PNG image of 16384 x 16383") &&
                        Catch::Contains("ReadLimits::max_pixels"));
  CHECK_THROWS_AS(abcm::io::decode_png16(huge.data(), huge.size(), "huge.png"), IoError);
  CHECK_THROWS_AS(abcm::io::decode_depth_png<float>(huge.data(), huge.size(), "huge.png"), IoError);
  // A real 1-bit 4096 x 2048 image (a few KB compressed) decodes, scanline by scanline.
  const int w = 4096, h = 2048;
  Bytes raw;
  raw.reserve(std::size_t(h) * (w / 8 + 1));
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter: none
    for (int x = 0; x < w / 8; ++x)
      raw.push_back(y % 2 ? 0xAA : 0x00);  // odd rows alternate white and black
  }
  const Bytes one_bit = png_of_chunks(
      {{"IHDR", ihdr_body(w, h, 1, 0, 0)}, {"IDAT", zlib_compress(raw)}, {"IEND", {}}});
  CHECK(one_bit.size() < 100000);
  const auto img = abcm::io::decode_png8(one_bit.data(), one_bit.size(), "bits.png");
  REQUIRE(img.width == w);
  REQUIRE(img.height == h);
  CHECK(img(0, 0) == 0);
  CHECK(img(0, 1) == 255);
  CHECK(img(1, 1) == 0);
  CHECK(img(w - 2, h - 1) == 255);
  // The same file under a caller's pixel limit.
  ReadLimits limits;
  limits.max_pixels = std::uint64_t(w) * h - 1;
  CHECK_THROWS_WITH(abcm::io::decode_png8(one_bit.data(), one_bit.size(), "bits.png", 0, limits),
                    Catch::Contains("exceeds the limit 8388607 (ReadLimits::max_pixels)"));
  // Data beyond the image, and data that stops early.
  raw.push_back(0);
  const Bytes longer = png_of_chunks(
      {{"IHDR", ihdr_body(w, h, 1, 0, 0)}, {"IDAT", zlib_compress(raw)}, {"IEND", {}}});
  CHECK_THROWS_WITH(abcm::io::decode_png8(longer.data(), longer.size(), "bits.png"),
                    Catch::Contains("PNG: IDAT: Too much image data"));
  raw.resize(raw.size() / 2);
  const Bytes shorter = png_of_chunks(
      {{"IHDR", ihdr_body(w, h, 1, 0, 0)}, {"IDAT", zlib_compress(raw)}, {"IEND", {}}});
  CHECK_THROWS_WITH(abcm::io::decode_png8(shorter.data(), shorter.size(), "bits.png"),
                    Catch::Contains("PNG: Not enough image data"));
}

TEST_CASE("hostile pcd: announced points obey max_points; infinite coordinates fail",
          "[io][pcd][hostile]") {
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 1 1 1\nTYPE U U U\nCOUNT 1 1 1\n";
  // 2^28 points of 3 bytes: 805 MB of LZF data from 9 MB (once: 3.9 GB, no caller limit).
  const Bytes big = bytes_of(head + "WIDTH 16384\nHEIGHT 16384\nDATA binary_compressed\n" +
                             std::string(16, '\0'));
  CHECK_THROWS_WITH(abcm::io::decode_pcd<float>(big.data(), big.size(), "big.pcd"),
                    Catch::Equals("abcm::io: big.pcd: PCD header: POINTS 268435456 exceeds the "
                                  "limit 4194304 (ReadLimits::max_points)"));
  // A caller's limits: points and decompressed bytes.
  abcm::io::PointCloudf cloud(10, 10);
  cloud.xyz.setZero();
  const Bytes packed = abcm::io::encode_pcd(cloud, abcm::io::PcdEncoding::binary_compressed);
  ReadLimits limits;
  limits.max_points = 100;
  CHECK(abcm::io::decode_pcd<float>(packed.data(), packed.size(), "c.pcd", limits).size() == 100);
  limits.max_points = 99;
  CHECK_THROWS_WITH(abcm::io::decode_pcd<float>(packed.data(), packed.size(), "c.pcd", limits),
                    Catch::Contains("POINTS 100 exceeds the limit 99"));
  limits = ReadLimits{};
  limits.max_bytes = 1199;  // 100 points x 12 bytes
  CHECK_THROWS_WITH(abcm::io::decode_pcd<float>(packed.data(), packed.size(), "c.pcd", limits),
                    Catch::Contains("uncompressed size 1200 exceeds the limit 1199"));
  // 1e39 is a double, not a float; "inf" is neither a point nor missing (NaN is missing).
  const std::string ascii =
      "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 2\nHEIGHT 1\nDATA ascii\n0 0 0\n1e39 0 nan\n";
  const Bytes a = bytes_of(ascii);
  const auto d = abcm::io::decode_pcd<double>(a.data(), a.size(), "a.pcd");
  CHECK(d.xyz(0, 1) == 1e39);
  CHECK(std::isnan(d.xyz(2, 1)));
  CHECK_THROWS_WITH(abcm::io::decode_pcd<float>(a.data(), a.size(), "a.pcd"),
                    Catch::Equals("abcm::io: a.pcd: PCD point 1: coordinate x is infinite or "
                                  "out of range for float"));
  std::string inf = ascii;
  inf.replace(inf.find("1e39"), 4, "inf");
  const Bytes b = bytes_of(inf);
  CHECK_THROWS_AS(abcm::io::decode_pcd<double>(b.data(), b.size(), "a.pcd"), IoError);
}

TEST_CASE("hostile ply: long headers check duplicates fast; counts obey max_points",
          "[io][ply][hostile]") {
  // 40,000 properties (once: a quadratic duplicate scan over the header).
  std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
      "property float x\nproperty float y\nproperty float z\n";
  constexpr int extra = 40000;
  for (int i = 0; i < extra; ++i)
    head += "property uchar p" + std::to_string(i) + "\n";
  Bytes ok = bytes_of(head + "end_header\n");
  ok.resize(ok.size() + 12 + extra, 0);
  const auto mesh = abcm::io::decode_ply<float>(ok.data(), ok.size(), "p.ply");
  CHECK(mesh.vertex_count() == 1);
  Bytes dup = bytes_of(head + "property uchar p7\nend_header\n");
  CHECK_THROWS_WITH(abcm::io::decode_ply<float>(dup.data(), dup.size(), "p.ply"),
                    Catch::Contains("duplicate property p7"));
  std::string elements = "ply\nformat ascii 1.0\n";
  for (int i = 0; i < 40000; ++i)
    elements += "element e" + std::to_string(i) + " 0\n";
  const Bytes many = bytes_of(elements + "element e17 0\nend_header\n");
  CHECK_THROWS_WITH(abcm::io::decode_ply<float>(many.data(), many.size(), "e.ply"),
                    Catch::Contains("duplicate element e17"));
  // Triangles: a fan of 255 corners makes 253 triangles from 256 bytes.
  std::string fan =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar uchar vertex_indices\nend_header\n";
  Bytes f = bytes_of(fan);
  f.resize(f.size() + 36, 0);
  for (int face = 0; face < 2; ++face) {
    f.push_back(255);
    for (int k = 0; k < 255; ++k)
      f.push_back(std::uint8_t(k % 3));
  }
  ReadLimits limits;
  CHECK(abcm::io::decode_ply<float>(f.data(), f.size(), "f.ply", limits).triangles.size() == 506);
  limits.max_points = 505;
  CHECK_THROWS_WITH(abcm::io::decode_ply<float>(f.data(), f.size(), "f.ply", limits),
                    Catch::Contains("face 1: triangles so far 506 exceeds the limit 505"));
  limits.max_points = 2;
  CHECK_THROWS_WITH(abcm::io::decode_ply<float>(f.data(), f.size(), "f.ply", limits),
                    Catch::Contains("element vertex: count 3 exceeds the limit 2"));
  // A double vertex beyond float's range, and NaN: non-finite results are refused.
  const std::string one =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\n"
      "property double y\nproperty double z\nend_header\n";
  const Bytes far = bytes_of(one + "1e39 0 0\n");
  CHECK(abcm::io::decode_ply<double>(far.data(), far.size(), "v.ply").vertices(0, 0) == 1e39);
  CHECK_THROWS_WITH(abcm::io::decode_ply<float>(far.data(), far.size(), "v.ply"),
                    Catch::Contains("PLY vertex 0: non-finite coordinate"));
  const Bytes nan = bytes_of(one + "0 nan 0\n");
  CHECK_THROWS_AS(abcm::io::decode_ply<double>(nan.data(), nan.size(), "v.ply"), IoError);
}

TEST_CASE("hostile files: unreadable paths and atomic writes", "[io][hostile]") {
  const std::string dir = temp_path("dir");
  std::filesystem::create_directories(dir);
  // A directory where a file is expected.
  CHECK_THROWS_AS(abcm::io::read_json(dir), IoError);
  CHECK_THROWS_AS(abcm::io::read_png8(dir), IoError);
  CHECK_THROWS_AS(abcm::io::read_pcd<float>(dir), IoError);
  // A write goes to a temporary name and is renamed at the end: no partial file, no leftover.
  const std::string path = dir + "/out.json";
  abcm::io::write_json(path, Json::object({{"a", 1}}));
  CHECK(abcm::io::read_json(path).at("a").as_number() == 1);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  // A failing write (a non-finite number) leaves the old file as it was.
  CHECK_THROWS_AS(abcm::io::write_json(path, Json::object({{"a", std::nan("")}})),
                  std::invalid_argument);
  CHECK(abcm::io::read_json(path).at("a").as_number() == 1);
  // No folder: an error, and nothing created.
  CHECK_THROWS_AS(abcm::io::write_json(dir + "/missing/x.json", Json()), IoError);
  CHECK_FALSE(std::filesystem::exists(dir + "/missing"));
  std::filesystem::remove_all(dir);
}
