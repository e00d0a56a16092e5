// SPDX-License-Identifier: BSD-3-Clause
// Tests of the binary formats of abcm::io: PNG, PCD, PLY (round trips, real files,
// malformed input).
#include <zlib.h>

#include <abcm/io/pcd.hpp>
#include <abcm/io/ply.hpp>
#include <abcm/io/png.hpp>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "png_chunks.hpp"
#include "temp_path.hpp"

using abcm::Index;
using abcm::io::Image;
using abcm::io::Image16;
using abcm::io::Image8;
using abcm::io::IoError;
using abcm::test::temp_path;

namespace {

using abcm::test::add_chunk;
using abcm::test::Bytes;
using abcm::test::ihdr_body;
using abcm::test::put32;
using abcm::test::zlib_compress;

// The folder with the real recordings, or "" (with a warning) if absent.
std::string data_dir(const std::string& sub) {
  const char* env = std::getenv("ABCM_DATA_DIR");
  const std::string dir = std::string(env && *env ? env : ABCM_TEST_DATA_DIR) + "/" + sub;
  if (!std::filesystem::is_directory(dir)) {
    WARN("real data folder " << dir << " is absent: skipping the real-file checks");
    return "";
  }
  return dir;
}

// ---------------------------------------------------------------------------
// An independent, test-only PNG builder: packs samples at any bit depth,
// interlaces with Adam7, applies one chosen filter type to every row and
// wraps the result in chunks (with correct or deliberately wrong CRCs).
// ---------------------------------------------------------------------------
int channels_of(int color_type) {
  return color_type == 2 ? 3 : color_type == 4 ? 2 : color_type == 6 ? 4 : 1;
}

int ref_paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
}

// Filtered scanlines of a w x h (sub-)image, sample(x, y, c) giving raw values.
Bytes scanlines(int w, int h, int bit_depth, int channels, int filter,
                const std::function<int(int, int, int)>& sample) {
  const int bits = bit_depth * channels;
  const int row_bytes = (w * bits + 7) / 8;
  const int bpp = std::max(1, bits / 8);
  Bytes out, prev(std::size_t(row_bytes), 0);
  for (int y = 0; y < h; ++y) {
    Bytes row(std::size_t(row_bytes), 0);
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const int v = sample(x, y, c);
        const int s = x * channels + c;
        if (bit_depth == 16) {
          row[std::size_t(2 * s)] = std::uint8_t(v >> 8);
          row[std::size_t(2 * s + 1)] = std::uint8_t(v);
        } else if (bit_depth == 8) {
          row[std::size_t(s)] = std::uint8_t(v);
        } else {
          const int bit = s * bit_depth;
          row[std::size_t(bit / 8)] |= std::uint8_t(v << (8 - bit_depth - bit % 8));
        }
      }
    out.push_back(std::uint8_t(filter));
    for (int i = 0; i < row_bytes; ++i) {
      const int a = i >= bpp ? row[std::size_t(i - bpp)] : 0;
      const int b = prev[std::size_t(i)];
      const int c = i >= bpp ? prev[std::size_t(i - bpp)] : 0;
      const int pred = filter == 1   ? a
                       : filter == 2 ? b
                       : filter == 3 ? (a + b) / 2
                       : filter == 4 ? ref_paeth(a, b, c)
                                     : 0;
      out.push_back(std::uint8_t(row[std::size_t(i)] - pred));
    }
    prev = row;
  }
  return out;
}

struct PngSpec {
  int w = 5, h = 4, bit_depth = 8, color_type = 2, interlace = 0, filter = 0;
  Bytes palette;  // PLTE body
  Bytes trns;     // tRNS body
};

Bytes build_png(const PngSpec& s, const std::function<int(int, int, int)>& sample,
                Bytes* raw_out = nullptr) {
  const int ch = channels_of(s.color_type);
  Bytes raw;
  if (s.interlace == 0) {
    raw = scanlines(s.w, s.h, s.bit_depth, ch, s.filter, sample);
  } else {
    const int p[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                         {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
    for (const auto& q : p) {
      const int pw = s.w > q[0] ? (s.w - q[0] + q[2] - 1) / q[2] : 0;
      const int ph = s.h > q[1] ? (s.h - q[1] + q[3] - 1) / q[3] : 0;
      if (pw == 0 || ph == 0) continue;
      const Bytes r = scanlines(pw, ph, s.bit_depth, ch, s.filter, [&](int x, int y, int c) {
        return sample(q[0] + x * q[2], q[1] + y * q[3], c);
      });
      raw.insert(raw.end(), r.begin(), r.end());
    }
  }
  if (raw_out) *raw_out = raw;
  Bytes png = {137, 80, 78, 71, 13, 10, 26, 10};
  add_chunk(
      png, "IHDR",
      ihdr_body(std::uint32_t(s.w), std::uint32_t(s.h), s.bit_depth, s.color_type, s.interlace));
  add_chunk(png, "gAMA", Bytes{0, 0, 0xb1, 0x8f});  // ancillary: skipped
  if (!s.palette.empty()) add_chunk(png, "PLTE", s.palette);
  if (!s.trns.empty()) add_chunk(png, "tRNS", s.trns);
  const Bytes z = zlib_compress(raw);
  const std::size_t half = z.size() / 2;  // two IDAT chunks
  add_chunk(png, "IDAT", Bytes(z.begin(), z.begin() + long(half)));
  add_chunk(png, "IDAT", Bytes(z.begin() + long(half), z.end()));
  add_chunk(png, "tEXt", Bytes{'a', 0, 'b'});
  add_chunk(png, "IEND", Bytes{});
  return png;
}

Image16 decode16(const Bytes& b, int channels = 0) {
  return abcm::io::decode_png16(b.data(), b.size(), "mem.png", channels);
}
Image8 decode8(const Bytes& b, int channels = 0) {
  return abcm::io::decode_png8(b.data(), b.size(), "mem.png", channels);
}

template <class T>
Image<T> random_image(Index w, Index h, int c, std::uint32_t seed) {
  std::mt19937 rng(seed);
  Image<T> img(w, h, c);
  // Smooth ramps plus noise, so every filter type wins somewhere.
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k)
        img(x, y, k) = T((std::uint32_t(x * 37 + y * 11 * (k + 1)) + (rng() % 7)) &
                         std::uint32_t(std::numeric_limits<T>::max()));
  return img;
}

}  // namespace

// ===========================================================================
// PNG
// ===========================================================================

TEST_CASE("png: 8- and 16-bit round trips for 1-4 channels", "[io][png]") {
  for (int c = 1; c <= 4; ++c) {
    INFO("channels " << c);
    const Image8 a = random_image<std::uint8_t>(33, 17, c, std::uint32_t(c));
    const Bytes ba = abcm::io::encode_png(a, 6);
    const Image8 a2 = decode8(ba);
    CHECK(a2.width == 33);
    CHECK(a2.height == 17);
    CHECK(a2.channels == c);
    CHECK(a2.data == a.data);
    // 8-bit decoded at 16 bits: v * 257.
    const Image16 a16 = decode16(ba);
    bool scaled = true;
    for (std::size_t i = 0; i < a.data.size(); ++i)
      scaled = scaled && a16.data[i] == a.data[i] * 257;
    CHECK(scaled);

    const Image16 b = random_image<std::uint16_t>(20, 9, c, 100u + std::uint32_t(c));
    const Bytes bb = abcm::io::encode_png(b, 1);
    CHECK(bb[24] == 16);  // bit depth in IHDR
    const Image16 b2 = decode16(bb);
    CHECK(b2.channels == c);
    CHECK(b2.data == b.data);
    // 16-bit decoded at 8 bits: rounded.
    const Image8 b8 = decode8(bb);
    bool rounded = true;
    for (std::size_t i = 0; i < b.data.size(); ++i)
      rounded = rounded && b8.data[i] == std::uint8_t((b.data[i] * 255u + 32767u) / 65535u);
    CHECK(rounded);
  }
  // Files and the header reader; a 1 x 1 image.
  const std::string path = temp_path("one.png");
  Image16 one(1, 1, 1, 4321);
  abcm::io::write_png(path, one);
  const abcm::io::PngHeader h = abcm::io::read_png_header(path);
  CHECK(h.width == 1);
  CHECK(h.bit_depth == 16);
  CHECK(h.color_type == 0);
  CHECK(abcm::io::read_png16(path).data == one.data);
  std::remove(path.c_str());
}

TEST_CASE("png: every filter, bit depth, colour type and Adam7 interlacing decode", "[io][png]") {
  struct Combo {
    int bit_depth, color_type;
  };
  const std::vector<Combo> combos = {{1, 0},  {2, 0},  {4, 0}, {8, 0},  {16, 0},
                                     {8, 2},  {16, 2}, {8, 4}, {16, 4}, {8, 6},
                                     {16, 6}, {1, 3},  {2, 3}, {4, 3},  {8, 3}};
  for (const Combo& cb : combos)
    for (int interlace = 0; interlace <= 1; ++interlace)
      for (int filter = 0; filter <= 4; ++filter)
        for (const int w : {1, 3, 13}) {
          PngSpec s;
          s.w = w;
          s.h = w == 1 ? 1 : 11;
          s.bit_depth = cb.bit_depth;
          s.color_type = cb.color_type;
          s.interlace = interlace;
          s.filter = filter;
          const int max = (1 << cb.bit_depth) - 1;
          const int n_palette = cb.color_type == 3 ? std::min(max + 1, 7) : 0;
          for (int i = 0; i < n_palette; ++i)
            s.palette.insert(s.palette.end(),
                             {std::uint8_t(10 * i), std::uint8_t(200 - i), std::uint8_t(i * i)});
          if (cb.color_type == 3 && cb.bit_depth == 4) s.trns = {0, 128, 255};
          auto sample = [&](int x, int y, int c) {
            const int v = (x * 7 + y * 13 + c * 5 + x * y) % (max + 1);
            return cb.color_type == 3 ? v % n_palette : v;
          };
          const Bytes png = build_png(s, sample);
          INFO("bit depth " << cb.bit_depth << " colour type " << cb.color_type << " interlace "
                            << interlace << " filter " << filter << " width " << w);
          const Image16 img = decode16(png);
          REQUIRE(img.width == s.w);
          REQUIRE(img.height == s.h);
          bool same = true;
          for (int y = 0; y < s.h; ++y)
            for (int x = 0; x < s.w; ++x) {
              if (cb.color_type == 3) {
                const int idx = sample(x, y, 0);
                REQUIRE(img.channels == (s.trns.empty() ? 3 : 4));
                for (int c = 0; c < 3; ++c)
                  same = same && img(x, y, c) == s.palette[std::size_t(3 * idx + c)] * 257;
                if (!s.trns.empty())
                  same = same && img(x, y, 3) == (idx < 3 ? s.trns[std::size_t(idx)] : 255) * 257;
              } else {
                REQUIRE(img.channels == channels_of(cb.color_type));
                for (int c = 0; c < img.channels; ++c)
                  same = same && img(x, y, c) == std::uint16_t(sample(x, y, c) * 65535 / max);
              }
            }
          CHECK(same);
        }
}

TEST_CASE("png: channel conversions", "[io][png]") {
  Image8 rgba(2, 1, 4);
  rgba.data = {200, 100, 50, 128, 0, 255, 0, 255};
  const Bytes b = abcm::io::encode_png(rgba);
  const Image8 gray = decode8(b, 1);
  REQUIRE(gray.channels == 1);
  CHECK(gray.data[0] == (299 * 200 + 587 * 100 + 114 * 50 + 500) / 1000);
  CHECK(gray.data[1] == (587 * 255 + 500) / 1000);
  const Image8 ga = decode8(b, 2);
  CHECK(ga.data[1] == 128);
  const Image8 rgb = decode8(b, 3);
  CHECK(rgb.data == std::vector<std::uint8_t>{200, 100, 50, 0, 255, 0});
  Image8 g(2, 1, 1);
  g.data = {7, 250};
  const Image8 g4 = decode8(abcm::io::encode_png(g), 4);
  CHECK(g4.data == std::vector<std::uint8_t>{7, 7, 7, 255, 250, 250, 250, 255});
  CHECK_THROWS_WITH(decode8(b, 5), Catch::Contains("5 channels"));
}

TEMPLATE_TEST_CASE("png: depth in millimetres round trips, NaN as 0", "[io][png]", float, double) {
  abcm::io::DepthImage<TestType> depth(3, 4);
  const TestType nan = std::numeric_limits<TestType>::quiet_NaN();
  depth << TestType(0.5), TestType(1.2345), nan, TestType(65.535),  //
      TestType(-1), TestType(0), TestType(70), TestType(0.0004),    //
      TestType(0.0006), TestType(2), TestType(3.0004), TestType(0.001);
  const std::string path = temp_path("depth.png");
  abcm::io::write_depth_png(path, depth);
  const Image16 raw = abcm::io::read_png16(path);
  REQUIRE(raw.channels == 1);
  CHECK(raw.data == std::vector<std::uint16_t>{500, 1235, 0, 65535, 0, 0, 0, 0, 1, 2000, 3000, 1});
  const auto back = abcm::io::read_depth_png<TestType>(path);
  REQUIRE(back.rows() == 3);
  REQUIRE(back.cols() == 4);
  CHECK(back(0, 0) == Approx(0.5));
  CHECK(back(0, 1) == Approx(1.235));
  CHECK(std::isnan(back(0, 2)));
  CHECK(std::isnan(back(1, 0)));
  CHECK(std::isnan(back(1, 2)));
  CHECK(back(2, 3) == Approx(0.001));
  // A colour PNG is not a depth image.
  abcm::io::write_png(path, Image8(2, 2, 3));
  CHECK_THROWS_WITH(abcm::io::read_depth_png<TestType>(path),
                    Catch::Contains(path) && Catch::Contains("16-bit gray"));
  std::remove(path.c_str());
}

TEST_CASE("png: the real CloPeMa colour and depth images", "[io][png][data]") {
  const std::string dir = data_dir("clopema");
  if (dir.empty()) return;
  // Expected values were computed independently with a separate Python (zlib) decoder.
  const Image8 color = abcm::io::read_png8(dir + "/cloC00023.png");
  REQUIRE(color.width == 1280);
  REQUIRE(color.height == 1024);
  REQUIRE(color.channels == 3);
  std::uint64_t sums[3] = {0, 0, 0};
  for (std::size_t i = 0; i < color.data.size(); ++i)
    sums[i % 3] += color.data[i];
  CHECK(sums[0] == 163601943u);
  CHECK(sums[1] == 165918412u);
  CHECK(sums[2] == 159002368u);
  CHECK(int(color(640, 512, 0)) == 250);
  CHECK(int(color(640, 512, 1)) == 240);
  CHECK(int(color(640, 512, 2)) == 225);

  const Image16 depth = abcm::io::read_png16(dir + "/cloD00023.png");
  REQUIRE(depth.width == 640);
  REQUIRE(depth.height == 480);
  REQUIRE(depth.channels == 1);
  std::uint64_t zeros = 0, sum = 0;
  for (const std::uint16_t v : depth.data) {
    zeros += v == 0;
    sum += v;
  }
  CHECK(zeros == 37573u);
  CHECK(sum == 320858055u);
  CHECK(depth(320, 240) == 1189);
  const auto metres = abcm::io::read_depth_png<float>(dir + "/cloD00023.png");
  CHECK(metres(240, 320) == Approx(1.189f));
  CHECK(std::isnan(metres(0, 0)));
  // Our writer re-encodes it losslessly.
  const Image16 again = decode16(abcm::io::encode_png(depth));
  CHECK(again.data == depth.data);
}

TEST_CASE("png: malformed files are rejected with a clear error", "[io][png]") {
  PngSpec spec;
  spec.w = 6;
  spec.h = 5;
  const auto sample = [](int x, int y, int c) { return (x * 40 + y * 20 + c * 70) % 256; };
  const Bytes good = build_png(spec, sample);
  REQUIRE_NOTHROW(decode8(good));

  auto expect = [](const Bytes& b, const std::string& problem) {
    INFO("expected problem: " << problem);
    CHECK_THROWS_WITH(decode8(b),
                      Catch::StartsWith("abcm::io: mem.png: ") && Catch::Contains(problem));
  };
  // Every truncation and every single-byte corruption is detected.
  for (std::size_t n = 0; n < good.size(); ++n) {
    INFO("truncated to " << n << " bytes");
    CHECK_THROWS_AS(decode8(Bytes(good.begin(), good.begin() + long(n))), IoError);
  }
  for (std::size_t i = 0; i < good.size(); ++i) {
    Bytes bad = good;
    bad[i] ^= 0x10;
    INFO("byte " << i << " corrupted");
    CHECK_THROWS_AS(decode8(bad), IoError);
  }
  expect(Bytes{'G', 'I', 'F', '8', '9', 'a', 0, 0, 0, 0}, "bad signature");
  expect(Bytes(good.begin(), good.begin() + 16),
         "PNG: truncated file (13 bytes wanted at byte 16 of 16)");
  expect(Bytes(good.begin(), good.begin() + 24),
         "PNG: truncated file (13 bytes wanted at byte 16 of 24)");
  expect(Bytes(good.begin(), good.end() - 12), "PNG: truncated file");
  {
    Bytes bad = good;
    bad[30] ^= 0xff;  // inside IHDR data
    expect(bad, "PNG: IHDR: CRC error");
  }
  const Bytes sig = {137, 80, 78, 71, 13, 10, 26, 10};
  auto with_chunks = [&](const std::vector<std::pair<std::string, Bytes>>& chunks) {
    Bytes b = sig;
    for (const auto& c : chunks)
      add_chunk(b, c.first, c.second);
    return b;
  };
  Bytes raw;
  build_png(spec, sample, &raw);
  const Bytes idat = zlib_compress(raw);
  const Bytes ihdr = ihdr_body(6, 5, 8, 2, 0);
  expect(with_chunks({{"IDAT", idat}, {"IEND", {}}}), "Missing IHDR before IDAT");
  expect(with_chunks({{"IHDR", ihdr_body(6, 5, 3, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "Invalid IHDR data (libpng warned: Invalid color type/bit depth combination");
  expect(with_chunks({{"IHDR", ihdr_body(6, 5, 8, 5, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "Invalid IHDR data (libpng warned: Invalid color type in IHDR)");
  expect(with_chunks({{"IHDR", ihdr_body(0, 5, 8, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "Image width is zero in IHDR");
  expect(with_chunks({{"IHDR", ihdr_body(100000, 100000, 16, 6, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "exceeds the limit 8388608 (ReadLimits::max_pixels)");
  // A size that needs 24 MB of scanlines, with a few bytes of data: refused before allocating.
  expect(with_chunks({{"IHDR", ihdr_body(2800, 2800, 8, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "compressed bytes cannot hold");
  expect(with_chunks({{"IHDR", ihdr_body(6, 5, 8, 2, 2)}, {"IDAT", idat}, {"IEND", {}}}),
         "Unknown interlace method in IHDR");
  expect(with_chunks({{"IHDR", Bytes(12, 1)}, {"IDAT", idat}, {"IEND", {}}}), "PNG: IHDR: invalid");
  expect(with_chunks({{"IHDR", ihdr}, {"IHDR", ihdr}, {"IDAT", idat}, {"IEND", {}}}),
         "PNG: IHDR: out of place");
  expect(with_chunks({{"IHDR", ihdr}, {"IEND", {}}}), "PNG: IEND: out of place");
  expect(with_chunks({{"IHDR", ihdr}, {"ABCD", {1}}, {"IDAT", idat}, {"IEND", {}}}),
         "PNG: ABCD: unhandled critical chunk");
  {
    // The image data split by another chunk: the zlib stream stops short.
    const Bytes first(idat.begin(), idat.begin() + long(idat.size() / 2));
    const Bytes second(idat.begin() + long(idat.size() / 2), idat.end());
    expect(with_chunks(
               {{"IHDR", ihdr}, {"IDAT", first}, {"tEXt", {'a'}}, {"IDAT", second}, {"IEND", {}}}),
           "PNG: Not enough image data");
    // IDAT chunks after the complete stream are ignored (libpng), the image is unchanged.
    const Bytes trailing = with_chunks(
        {{"IHDR", ihdr}, {"IDAT", idat}, {"tEXt", {'a'}}, {"IDAT", idat}, {"IEND", {}}});
    CHECK(decode8(trailing).data ==
          decode8(with_chunks({{"IHDR", ihdr}, {"IDAT", idat}, {"IEND", {}}})).data);
  }
  expect(with_chunks({{"IHDR", ihdr_body(6, 6, 8, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "PNG: Not enough image data");
  expect(with_chunks({{"IHDR", ihdr_body(6, 4, 8, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "PNG: IDAT: Too much image data");
  expect(with_chunks({{"IHDR", ihdr}, {"IDAT", Bytes(idat.begin(), idat.end() - 6)}, {"IEND", {}}}),
         "PNG: Not enough image data");
  {
    Bytes garbage(40);
    for (std::size_t i = 0; i < garbage.size(); ++i)
      garbage[i] = std::uint8_t(i * 97 + 13);
    expect(with_chunks({{"IHDR", ihdr}, {"IDAT", garbage}, {"IEND", {}}}),
           "PNG: IDAT: incorrect header check");
  }
  {
    Bytes bad_raw = raw;
    bad_raw[0] = 7;
    expect(with_chunks({{"IHDR", ihdr}, {"IDAT", zlib_compress(bad_raw)}, {"IEND", {}}}),
           "PNG: bad adaptive filter value");
  }
  {
    const Bytes pal_ihdr = ihdr_body(2, 1, 8, 3, 0);
    const Bytes pal_idat = zlib_compress(Bytes{0, 0, 2});
    expect(with_chunks({{"IHDR", pal_ihdr}, {"IDAT", pal_idat}, {"IEND", {}}}),
           "PNG: IDAT: Missing PLTE before IDAT");
    expect(
        with_chunks({{"IHDR", pal_ihdr}, {"PLTE", Bytes(6, 9)}, {"IDAT", pal_idat}, {"IEND", {}}}),
        "palette index 2 at pixel (1, 0) out of range (palette has 2 entries)");
    expect(
        with_chunks({{"IHDR", pal_ihdr}, {"PLTE", Bytes(7, 9)}, {"IDAT", pal_idat}, {"IEND", {}}}),
        "PNG: PLTE: invalid");
    expect(with_chunks({{"IHDR", pal_ihdr},
                        {"PLTE", Bytes(6, 9)},
                        {"tRNS", Bytes(3, 1)},
                        {"IDAT", pal_idat},
                        {"IEND", {}}}),
           "PNG: tRNS: invalid");
  }
  // Missing file, bad writer input.
  CHECK_THROWS_WITH(abcm::io::read_png8("/nonexistent/x.png"),
                    Catch::Contains("/nonexistent/x.png") && Catch::Contains("cannot open"));
  Image8 inconsistent(4, 4, 3);
  inconsistent.data.resize(5);
  CHECK_THROWS_WITH(abcm::io::encode_png(inconsistent), Catch::Contains("expected width"));
  CHECK_THROWS_AS(abcm::io::encode_png(Image8(0, 4, 3)), IoError);
  CHECK_THROWS_AS(abcm::io::encode_png(Image8(2, 2, 5)), IoError);
}

// ===========================================================================
// PCD
// ===========================================================================
namespace {

// Independent, test-only LZF decoder (the reference is liblzf's lzf_d.c semantics).
Bytes test_lzf_decode(const std::uint8_t* in, std::size_t n) {
  Bytes out;
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = in[i++];
    if (c < 32) {
      out.insert(out.end(), in + i, in + i + c + 1);
      i += c + 1;
    } else {
      std::size_t len = c >> 5;
      if (len == 7) len += in[i++];
      const std::size_t back = ((c & 31u) << 8) + in[i++] + 1;
      REQUIRE(back <= out.size());
      const std::size_t from = out.size() - back;
      for (std::size_t k = 0; k < len + 2; ++k)
        out.push_back(out[from + k]);
    }
  }
  return out;
}

// Test-only LZF encoder that emits literal runs only (a valid, trivially simple stream).
Bytes test_lzf_literals(const Bytes& in) {
  Bytes out;
  for (std::size_t i = 0; i < in.size(); i += 32) {
    const std::size_t k = std::min<std::size_t>(32, in.size() - i);
    out.push_back(std::uint8_t(k - 1));
    out.insert(out.end(), in.begin() + long(i), in.begin() + long(i + k));
  }
  return out;
}

void put_le(Bytes& b, std::uint64_t v, int size) {
  for (int i = 0; i < size; ++i)
    b.push_back(std::uint8_t(v >> (8 * i)));
}

template <class Scalar>
abcm::io::PointCloud<Scalar> random_cloud(Index w, Index h, bool colour, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  abcm::io::PointCloud<Scalar> c(w, h, colour);
  for (Index i = 0; i < c.size(); ++i) {
    if (rng() % 5 == 0) continue;  // missing: NaN
    c.xyz.col(i) << Scalar(uni(rng)), Scalar(uni(rng)), Scalar(1 + uni(rng) * 0.25);
  }
  for (auto& b : c.rgba)
    b = std::uint8_t(rng());
  c.viewpoint = {0.5, -1, 2, 1, 0, 0, 0};
  return c;
}

template <class Scalar>
bool same_points(const abcm::io::PointCloud<Scalar>& a, const abcm::io::PointCloud<Scalar>& b) {
  if (a.width != b.width || a.height != b.height || a.xyz.cols() != b.xyz.cols()) return false;
  for (Index i = 0; i < a.xyz.cols(); ++i)
    for (int k = 0; k < 3; ++k) {
      const Scalar x = a.xyz(k, i), y = b.xyz(k, i);
      if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
    }
  return true;
}

abcm::io::PointCloudf decode_pcd(const Bytes& b) {
  return abcm::io::decode_pcd<float>(b.data(), b.size(), "mem.pcd");
}

Bytes text_bytes(const std::string& s) {
  return Bytes(s.begin(), s.end());
}

}  // namespace

TEST_CASE("pcd: LZF compressor output decodes with an independent decoder", "[io][pcd]") {
  std::mt19937 rng(7);
  std::vector<Bytes> inputs = {Bytes{}, Bytes{42}, Bytes(5000, 0), Bytes(100000, 0)};
  Bytes mixed;
  for (int i = 0; i < 200000; ++i)
    mixed.push_back(std::uint8_t(i % 3000 < 1500 ? (i / 7) % 13 : rng() % 256));
  inputs.push_back(mixed);
  Bytes noise(70000);
  for (auto& b : noise)
    b = std::uint8_t(rng());
  inputs.push_back(noise);
  for (const Bytes& in : inputs) {
    const Bytes z = abcm::io::detail::lzf_compress(in.data(), in.size());
    CHECK(test_lzf_decode(z.data(), z.size()) == in);
    Bytes back(in.size());
    CHECK(abcm::io::detail::lzf_decompress(z.data(), z.size(), back.data(), back.size()).empty());
    CHECK(back == in);
    const Bytes lit = test_lzf_literals(in);
    CHECK(
        abcm::io::detail::lzf_decompress(lit.data(), lit.size(), back.data(), back.size()).empty());
    CHECK(back == in);
  }
  CHECK(abcm::io::detail::lzf_compress(inputs[3].data(), inputs[3].size()).size() < 2000);
  // Corrupt streams.
  Bytes out(10);
  const Bytes before_start = {0x20, 0x05};
  CHECK_THAT(abcm::io::detail::lzf_decompress(before_start.data(), 2, out.data(), 10),
             Catch::Contains("before the start"));
  const Bytes short_literal = {5, 1, 2};
  CHECK_THAT(abcm::io::detail::lzf_decompress(short_literal.data(), 3, out.data(), 10),
             Catch::Contains("truncated literal"));
  const Bytes too_long = {11, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  CHECK_THAT(abcm::io::detail::lzf_decompress(too_long.data(), too_long.size(), out.data(), 10),
             Catch::Contains("longer than 10"));
  const Bytes too_short = {1, 7, 7};
  CHECK_THAT(abcm::io::detail::lzf_decompress(too_short.data(), 3, out.data(), 10),
             Catch::Contains("has 2 bytes, expected 10"));
  const Bytes cut_ref = {0, 1, 0xe0};
  CHECK_THAT(abcm::io::detail::lzf_decompress(cut_ref.data(), 3, out.data(), 10),
             Catch::Contains("truncated back reference"));
}

TEMPLATE_TEST_CASE("pcd: round trips in every encoding, colour field and precision", "[io][pcd]",
                   float, double) {
  using Cloud = abcm::io::PointCloud<TestType>;
  using abcm::io::PcdEncoding;
  for (const PcdEncoding enc :
       {PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed})
    for (int colour = 0; colour < 3; ++colour)
      for (const bool dbl : {false, true}) {
        INFO("encoding " << int(enc) << " colour " << colour << " double " << dbl);
        Cloud c = random_cloud<TestType>(17, 5, colour > 0, 11u + std::uint32_t(colour));
        if (!dbl)  // stored as float: make the reference exactly representable
          c.xyz = c.xyz.template cast<float>().template cast<TestType>();
        abcm::io::PcdWriteOptions opt;
        opt.colour_field =
            colour == 2 ? abcm::io::PcdColourField::rgba : abcm::io::PcdColourField::rgb;
        opt.double_precision = dbl;
        const std::string path = temp_path("cloud.pcd");
        abcm::io::write_pcd(path, c, enc, opt);
        const Cloud back = abcm::io::read_pcd<TestType>(path);
        std::remove(path.c_str());
        CHECK(back.width == 17);
        CHECK(back.height == 5);
        CHECK(back.is_organized());
        CHECK(back.viewpoint == c.viewpoint);
        CHECK(same_points(back, c));
        CHECK(back.missing_count() == c.missing_count());
        CHECK(back.missing_count() > 0);
        REQUIRE(back.has_colour() == (colour > 0));
        if (colour == 2) CHECK(back.rgba == c.rgba);
        if (colour == 1) {
          bool rgb_same = true;
          for (std::size_t i = 0; i < c.rgba.size(); ++i)
            rgb_same = rgb_same && back.rgba[i] == (i % 4 == 3 ? 255 : c.rgba[i]);
          CHECK(rgb_same);
        }
      }
  // An unorganized cloud and an empty one.
  Cloud line = random_cloud<TestType>(9, 1, false, 3);
  line.xyz = line.xyz.template cast<float>().template cast<TestType>();
  const Bytes b = abcm::io::encode_pcd(line, PcdEncoding::binary_compressed);
  const auto back = abcm::io::decode_pcd<TestType>(b.data(), b.size());
  CHECK_FALSE(back.is_organized());
  CHECK(same_points(back, line));
  const Cloud empty(0, 1);
  const Bytes e = abcm::io::encode_pcd(empty, PcdEncoding::binary_compressed);
  CHECK(abcm::io::decode_pcd<TestType>(e.data(), e.size()).size() == 0);
}

TEST_CASE("pcd: the header follows PCL's layout", "[io][pcd]") {
  abcm::io::PointCloudf c(2, 2, true);
  c.xyz.setZero();
  const Bytes b = abcm::io::encode_pcd(c, abcm::io::PcdEncoding::binary);
  const std::string text(b.begin(), b.end());
  CHECK_THAT(text, Catch::StartsWith("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                                     "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                                     "WIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n"
                                     "DATA binary\n"));
  CHECK(b.size() == text.find("DATA binary\n") + 12 + 4 * 16);
  const Bytes a = abcm::io::encode_pcd(c, abcm::io::PcdEncoding::ascii);
  const std::string at(a.begin(), a.end());
  CHECK(at.find("TYPE F F F U\n") != std::string::npos);  // rgb as an integer, like PCL
  // Opaque black: alpha in the top byte, as PCL writes PointXYZRGB.
  CHECK(at.find("\n0 0 0 4278190080\n") != std::string::npos);
  const abcm::io::PcdHeader h = abcm::io::decode_pcd_header(b.data(), b.size());
  CHECK(h.fields.size() == 4);
  CHECK(h.point_size() == 16);
  CHECK(h.encoding == abcm::io::PcdEncoding::binary);
}

TEST_CASE("pcd: any field list, type and count is read", "[io][pcd]") {
  // Fields: normal_x (F 4), x (I 2), _ padding (U 1 x 3), y (F 8), z (U 1), rgb (F 4),
  // curvature (F 4 x 2).
  const std::string head_fields =
      "# written by the test\nVERSION .7\nFIELDS normal_x x _ y z rgb curvature\n"
      "SIZE 4 2 1 8 1 4 4\nTYPE F I U F U F F\nCOUNT 1 1 3 1 1 1 2\nWIDTH 3\nHEIGHT 2\n"
      "POINTS 6\n";
  const int n = 6;
  auto xv = [](int i) { return -3 + i; };
  auto yv = [](int i) { return 0.25 * i - 1; };
  auto zv = [](int i) { return 200 + i; };
  auto cv = [](int i) { return std::uint32_t(0x00102030 + 0x010101 * i); };
  // Field-major blocks (binary_compressed leaves out the "_" padding, as PCL does).
  std::vector<Bytes> blocks(7);
  Bytes records;
  std::string ascii;
  for (int i = 0; i < n; ++i) {
    Bytes rec;
    const float nx = 0.5f;
    std::uint32_t nb;
    std::memcpy(&nb, &nx, 4);
    put_le(blocks[0], nb, 4);
    put_le(rec, nb, 4);
    put_le(blocks[1], std::uint16_t(std::int16_t(xv(i))), 2);
    put_le(rec, std::uint16_t(std::int16_t(xv(i))), 2);
    put_le(rec, 0xabcdef, 3);
    const double y = yv(i);
    std::uint64_t yb;
    std::memcpy(&yb, &y, 8);
    put_le(blocks[3], yb, 8);
    put_le(rec, yb, 8);
    put_le(blocks[4], std::uint64_t(zv(i)), 1);
    put_le(rec, std::uint64_t(zv(i)), 1);
    put_le(blocks[5], cv(i), 4);
    put_le(rec, cv(i), 4);
    put_le(blocks[6], 0, 8);
    put_le(rec, 0, 8);
    records.insert(records.end(), rec.begin(), rec.end());
    ascii += "0.5 " + std::to_string(xv(i)) + " 7 8 9 " + std::to_string(yv(i)) + " " +
             std::to_string(zv(i)) + " " + std::to_string(cv(i)) + " 0 0\n";
  }
  Bytes soa;
  for (const Bytes& b : blocks)
    soa.insert(soa.end(), b.begin(), b.end());

  Bytes bin = text_bytes(head_fields + "DATA binary\n");
  bin.insert(bin.end(), records.begin(), records.end());
  Bytes comp = text_bytes(head_fields + "DATA binary_compressed\n");
  const Bytes lit = test_lzf_literals(soa);
  put_le(comp, lit.size(), 4);
  put_le(comp, soa.size(), 4);
  comp.insert(comp.end(), lit.begin(), lit.end());
  const Bytes asc = text_bytes(head_fields + "DATA ascii\n" + ascii);

  for (const Bytes* file : std::vector<const Bytes*>{&bin, &comp, &asc}) {
    const abcm::io::PointCloudd c =
        abcm::io::decode_pcd<double>(file->data(), file->size(), "f.pcd");
    REQUIRE(c.width == 3);
    REQUIRE(c.height == 2);
    REQUIRE(c.has_colour());
    for (int i = 0; i < n; ++i) {
      CHECK(c.xyz(0, i) == xv(i));
      CHECK(c.xyz(1, i) == yv(i));
      CHECK(c.xyz(2, i) == zv(i));
      CHECK(int(c.rgba[std::size_t(4 * i)]) == int((cv(i) >> 16) & 255));
      CHECK(int(c.rgba[std::size_t(4 * i + 1)]) == int((cv(i) >> 8) & 255));
      CHECK(int(c.rgba[std::size_t(4 * i + 2)]) == int(cv(i) & 255));
      CHECK(int(c.rgba[std::size_t(4 * i + 3)]) == 255);
    }
  }
  // Old-style ascii colour given as the float value of the packed bits; "nan" coordinates.
  std::uint32_t bits = 0x00ff8000;
  float as_float;
  std::memcpy(&as_float, &bits, 4);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", double(as_float));
  const std::string old =
      "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 2\nHEIGHT 1\n"
      "DATA ascii\n1 2 3 " +
      std::string(buf) + "\nnan nan nan 0\n";
  const abcm::io::PointCloudf o = decode_pcd(text_bytes(old));
  CHECK(o.rgba[0] == 255);
  CHECK(o.rgba[1] == 128);
  CHECK(o.rgba[2] == 0);
  CHECK(o.missing_count() == 1);
  CHECK(o.xyz(2, 0) == 3.0f);
}

TEST_CASE("pcd: the real Kinect clouds", "[io][pcd][data]") {
  const std::string dir = data_dir("kinect");
  if (dir.empty()) return;
  for (const char* name : {"table_scene_mug_stereo_textured.pcd", "grabber_frame_0.pcd"}) {
    const std::string path = dir + "/" + name;
    INFO(path);
    const abcm::io::PcdHeader h = abcm::io::read_pcd_header(path);
    CHECK(h.encoding == abcm::io::PcdEncoding::binary_compressed);
    const abcm::io::PointCloudf c = abcm::io::read_pcd<float>(path);
    REQUIRE(c.width == 640);
    REQUIRE(c.height == 480);
    REQUIRE(c.has_colour());

    // Independent expectation: decompress the file with the test's own LZF decoder and
    // count the points whose x, y or z is NaN in the field-major x, y, z blocks.
    std::ifstream in(path, std::ios::binary);
    const Bytes file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string marker = "DATA binary_compressed\n";
    const auto it = std::search(file.begin(), file.end(), marker.begin(), marker.end());
    REQUIRE(it != file.end());
    const std::size_t at = std::size_t(it - file.begin()) + marker.size();
    std::uint32_t csize, usize;
    std::memcpy(&csize, &file[at], 4);
    std::memcpy(&usize, &file[at + 4], 4);
    const Bytes raw = test_lzf_decode(&file[at + 8], csize);
    const std::size_t n = 640 * 480;
    REQUIRE(raw.size() == usize);
    REQUIRE(raw.size() == n * 16);
    Index nan_points = 0;
    bool same = true;
    for (std::size_t i = 0; i < n; ++i) {
      float v[3];
      bool nan = false;
      for (int k = 0; k < 3; ++k) {
        std::memcpy(&v[k], &raw[std::size_t(k) * n * 4 + i * 4], 4);
        nan = nan || std::isnan(v[k]);
        same = same &&
               (v[k] == c.xyz(k, Index(i)) || (std::isnan(v[k]) && std::isnan(c.xyz(k, Index(i)))));
      }
      std::uint32_t col;
      std::memcpy(&col, &raw[3 * n * 4 + i * 4], 4);
      same = same && c.rgba[4 * i] == ((col >> 16) & 255) && c.rgba[4 * i + 2] == (col & 255) &&
             c.rgba[4 * i + 3] == (col >> 24);
      nan_points += nan ? 1 : 0;
    }
    CHECK(same);
    CHECK(nan_points > 1000);          // a real Kinect frame has holes
    CHECK(nan_points < Index(n / 2));  // ... but is mostly valid
    CHECK(c.missing_count() == nan_points);

    // Every encoding re-reads to the same cloud (NaN positions included).
    for (const auto enc : {abcm::io::PcdEncoding::ascii, abcm::io::PcdEncoding::binary,
                           abcm::io::PcdEncoding::binary_compressed}) {
      abcm::io::PcdWriteOptions opt;
      opt.colour_field = abcm::io::PcdColourField::rgba;
      const Bytes b = abcm::io::encode_pcd(c, enc, opt);
      const abcm::io::PointCloudf back = decode_pcd(b);
      CHECK(same_points(back, c));
      CHECK(back.rgba == c.rgba);
      CHECK(back.missing_count() == nan_points);
    }
  }
}

TEST_CASE("pcd: malformed files are rejected with a clear error", "[io][pcd]") {
  auto expect = [](const Bytes& b, const std::string& problem) {
    INFO("expected problem: " << problem);
    CHECK_THROWS_WITH(decode_pcd(b),
                      Catch::StartsWith("abcm::io: mem.pcd: ") && Catch::Contains(problem));
  };
  auto expect_text = [&](const std::string& s, const std::string& problem) {
    expect(text_bytes(s), problem);
  };
  const std::string fields = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::string dims = "WIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  expect_text("", "no DATA line");
  expect_text("ply\nformat ascii 1.0\n", "unknown PCD header keyword 'ply'");
  {
    Bytes garbage(4000);
    std::mt19937 rng(5);
    for (auto& g : garbage)
      g = std::uint8_t(rng());
    CHECK_THROWS_AS(decode_pcd(garbage), IoError);
    expect(abcm::io::encode_png(Image8(2, 2, 3)), "binary garbage in the header");
  }
  expect_text(fields + dims, "no DATA line");
  expect_text("VERSION 0.9\n", "unsupported PCD version 0.9");
  expect_text(fields + "FIELDS x\n" + dims + "DATA ascii\n", "duplicate FIELDS");
  expect_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\n" + dims + "DATA ascii\n",
              "different number");
  expect_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\n" + dims + "DATA ascii\n",
              "invalid SIZE '3' of field z");
  expect_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F X\n" + dims + "DATA ascii\n",
              "invalid TYPE 'X' of field z");
  expect_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 2\nTYPE F F F\n" + dims + "DATA ascii\n",
              "TYPE F with SIZE 2");
  expect_text(
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 0\n" + dims + "DATA ascii\n",
      "invalid COUNT '0'");
  expect_text("VERSION 0.7\nFIELDS x y w\nSIZE 4 4 4\nTYPE F F F\n" + dims + "DATA ascii\n",
              "no field 'z'");
  expect_text(
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 2 1\n" + dims + "DATA ascii\n",
      "'y' must have COUNT 1");
  expect_text("VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 2\nTYPE F F F U\n" + dims + "DATA ascii\n",
              "'rgb' must be F 4 or U 4");
  expect_text("VERSION 0.7\nFIELDS x x z\nSIZE 4 4 4\nTYPE F F F\n" + dims + "DATA ascii\n",
              "duplicate field x");
  expect_text(fields + "HEIGHT 1\nPOINTS 2\nDATA ascii\n", "no WIDTH line");
  expect_text(fields + "WIDTH -2\nHEIGHT 1\nDATA ascii\n", "invalid WIDTH value '-2'");
  expect_text(fields + "WIDTH 2x\nHEIGHT 1\nDATA ascii\n", "invalid WIDTH value '2x'");
  expect_text(fields + "WIDTH 99999999999\nHEIGHT 1\nDATA ascii\n", "invalid WIDTH");
  expect_text(fields + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n",
              "POINTS 3 is not WIDTH * HEIGHT");
  expect_text(fields + "WIDTH 2\nWIDTH 2\nHEIGHT 1\nDATA ascii\n", "duplicate WIDTH");
  expect_text(fields + dims + "VIEWPOINT 0 0 0 1 0 0\nDATA ascii\n", "VIEWPOINT needs 7 values");
  expect_text(fields + dims + "VIEWPOINT 0 0 0 1 0 0 q\nDATA ascii\n",
              "invalid VIEWPOINT value 'q'");
  expect_text(fields + dims + "DATA zip\n", "unknown DATA encoding 'zip'");
  expect_text(fields + dims + "DATA ascii\n1.0 2.0 3.0\n", "ends after 1 of 2 points");
  expect_text(fields + dims + "DATA ascii\n1 2 3\n", "too few for 2 points of 3 values");
  expect_text(fields + dims + "DATA ascii\n1.0 2.0 3.0\n4.0 5.0\n",
              "point 1 has 2 values, expected 3");
  expect_text(fields + dims + "DATA ascii\n1 2 3\n4 5 six\n", "invalid number 'six' in field z");
  expect_text(fields + dims + "DATA binary\n" + std::string(23, '\0'),
              "binary data has 23 bytes, expected 24");

  // Every truncation of binary and binary_compressed files is detected.
  const abcm::io::PointCloudf cloud = random_cloud<float>(8, 6, true, 9);
  for (const auto enc : {abcm::io::PcdEncoding::binary, abcm::io::PcdEncoding::binary_compressed}) {
    const Bytes good = abcm::io::encode_pcd(cloud, enc);
    REQUIRE_NOTHROW(decode_pcd(good));
    for (std::size_t k = 0; k < good.size(); ++k) {
      INFO("encoding " << int(enc) << " truncated to " << k << " bytes");
      CHECK_THROWS_AS(decode_pcd(Bytes(good.begin(), good.begin() + long(k))), IoError);
    }
  }
  // binary_compressed size words and corrupt LZF data.
  const std::string head = fields + dims + "DATA binary_compressed\n";
  Bytes payload(24, 0);
  const Bytes lit = test_lzf_literals(payload);
  {
    Bytes b = text_bytes(head);
    put_le(b, lit.size(), 4);
    put_le(b, 20, 4);
    b.insert(b.end(), lit.begin(), lit.end());
    expect(b, "uncompressed size 20 is not points * point size = 24");
  }
  {
    Bytes b = text_bytes(head);
    put_le(b, lit.size() + 1, 4);
    put_le(b, 24, 4);
    b.insert(b.end(), lit.begin(), lit.end());
    expect(b, "exceeds the");
  }
  {
    Bytes b = text_bytes(head);
    const Bytes bad = {0x40, 0x10, 0, 0};
    put_le(b, bad.size(), 4);
    put_le(b, 24, 4);
    b.insert(b.end(), bad.begin(), bad.end());
    expect(b, "corrupt LZF data: back reference before the start");
  }
  expect(text_bytes(head + "abc"), "no size words");
  {
    // A huge announced cloud with a few bytes of data fails before allocating.
    Bytes b = text_bytes(fields + "WIDTH 16777216\nHEIGHT 16\nDATA binary_compressed\n");
    put_le(b, 4, 4);
    put_le(b, 0, 4);
    b.insert(b.end(), {0, 0, 0, 0});
    expect(b, "POINTS 268435456 exceeds the limit 4194304 (ReadLimits::max_points)");
    Bytes d = text_bytes(fields + "WIDTH 2048\nHEIGHT 2048\nDATA binary_compressed\n");
    put_le(d, 4, 4);
    put_le(d, 0, 4);
    d.insert(d.end(), {0, 0, 0, 0});
    expect(d, "uncompressed size 0 is not points * point size");
    Bytes c = text_bytes(fields + "WIDTH 1000\nHEIGHT 1000\nDATA binary_compressed\n");
    put_le(c, 4, 4);
    put_le(c, 12000000, 4);
    c.insert(c.end(), {0, 0, 0, 0});
    expect(c, "4 bytes of LZF data cannot hold 12000000 bytes");
    expect_text(fields + "WIDTH 2048\nHEIGHT 2048\nDATA binary\n", "binary data has 0 bytes");
    expect_text(fields + "WIDTH 2048\nHEIGHT 2048\nDATA ascii\n0 0 0\n", "too few for 4194304");
  }
  CHECK_THROWS_WITH(abcm::io::read_pcd<float>("/nonexistent/c.pcd"),
                    Catch::Contains("cannot open"));
  // Writer: inconsistent buffers.
  abcm::io::PointCloudf broken(4, 4, true);
  broken.rgba.resize(3);
  CHECK_THROWS_WITH(abcm::io::encode_pcd(broken), Catch::Contains("expected 4 per point"));
  broken = abcm::io::PointCloudf(4, 4);
  broken.width = 5;
  CHECK_THROWS_WITH(abcm::io::encode_pcd(broken), Catch::Contains("expected width * height = 20"));
}

// ===========================================================================
// PLY
// ===========================================================================
namespace {

void put_be(Bytes& b, std::uint64_t v, int size) {
  for (int i = size - 1; i >= 0; --i)
    b.push_back(std::uint8_t(v >> (8 * i)));
}

template <class Scalar>
abcm::io::Mesh<Scalar> test_mesh(bool colour, bool normals) {
  abcm::io::Mesh<Scalar> m;
  m.vertices.resize(3, 5);
  m.vertices << Scalar(0), Scalar(1), Scalar(1), Scalar(0), Scalar(0.5),  //
      Scalar(0), Scalar(0), Scalar(1), Scalar(1), Scalar(0.5),            //
      Scalar(0.1), Scalar(-0.2), Scalar(0.3), Scalar(1e-7), Scalar(12345.678);
  if (colour) {
    for (int i = 0; i < 20; ++i)
      m.rgba.push_back(std::uint8_t(i * 13));
  }
  if (normals) {
    m.normals.resize(3, 5);
    m.normals.setZero();
    m.normals.row(2).setConstant(Scalar(1));
    m.normals(0, 4) = Scalar(0.6);
    m.normals(2, 4) = Scalar(0.8);
  }
  m.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return m;
}

abcm::io::Meshd decode_plyd(const Bytes& b) {
  return abcm::io::decode_ply<double>(b.data(), b.size(), "mem.ply");
}

}  // namespace

TEMPLATE_TEST_CASE("ply: meshes and point sets round trip (ascii, binary)", "[io][ply]", float,
                   double) {
  using abcm::io::PlyFormat;
  for (const PlyFormat fmt : {PlyFormat::ascii, PlyFormat::binary_little_endian})
    for (const bool dbl : {false, true})
      for (int variant = 0; variant < 4; ++variant) {
        INFO("format " << int(fmt) << " double " << dbl << " variant " << variant);
        abcm::io::Mesh<TestType> m = test_mesh<TestType>(variant & 1, variant & 2);
        if (!dbl) {
          m.vertices = m.vertices.template cast<float>().template cast<TestType>();
          m.normals = m.normals.template cast<float>().template cast<TestType>();
        }
        if (variant == 3) m.triangles.clear();  // a point set
        abcm::io::PlyWriteOptions opt;
        opt.format = fmt;
        opt.double_precision = dbl;
        const std::string path = temp_path("mesh.ply");
        abcm::io::write_ply(path, m, opt);
        const abcm::io::Mesh<TestType> back = abcm::io::read_ply<TestType>(path);
        std::remove(path.c_str());
        CHECK(back.vertices == m.vertices);
        CHECK(back.rgba == m.rgba);
        CHECK(back.normals.cols() == m.normals.cols());
        if (m.normals.cols() > 0) CHECK(back.normals == m.normals);
        CHECK(back.triangles == m.triangles);
      }
  // Points of an organized cloud: the missing ones are left out.
  abcm::io::PointCloud<TestType> cloud(3, 2, true);
  cloud.xyz.col(1) << TestType(1), TestType(2), TestType(3);
  cloud.xyz.col(4) << TestType(4), TestType(5), TestType(6);
  cloud.rgba[4] = 200;
  const std::string path = temp_path("points.ply");
  abcm::io::write_ply(path, cloud);
  const abcm::io::Mesh<TestType> pts = abcm::io::read_ply<TestType>(path);
  std::remove(path.c_str());
  REQUIRE(pts.vertex_count() == 2);
  CHECK(pts.vertices(2, 1) == TestType(6));
  CHECK(int(pts.rgba[0]) == 200);
  CHECK(pts.triangles.empty());
}

TEST_CASE("ply: big-endian files, odd types, polygons and extra elements", "[io][ply]") {
  // vertex: short x, double y, float z, float confidence, float red/green/blue in [0, 1];
  // an extra element "edge" and a face list "uint count, ushort index" with a quad.
  const std::string head =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment made by the test\r\nobj_info nothing\r\n"
      "element vertex 4\r\nproperty short x\r\nproperty double y\r\nproperty float z\r\n"
      "property float confidence\r\nproperty float red\r\nproperty float green\r\n"
      "property float blue\r\nelement edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
      "element face 2\r\nproperty uchar flags\r\nproperty list uint ushort vertex_indices\r\n"
      "end_header\r\n";
  Bytes b(head.begin(), head.end());
  auto put_float = [&](float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    put_be(b, u, 4);
  };
  for (int i = 0; i < 4; ++i) {
    put_be(b, std::uint16_t(std::int16_t(-2 + i)), 2);
    const double y = 0.5 * i;
    std::uint64_t u;
    std::memcpy(&u, &y, 8);
    put_be(b, u, 8);
    put_float(float(i) * 0.25f);
    put_float(0.9f);
    put_float(1.0f);
    put_float(0.5f);
    put_float(0.0f);
  }
  put_be(b, 0, 4);
  put_be(b, 1, 4);
  b.push_back(7);
  put_be(b, 4, 4);
  for (const int v : {0, 1, 2, 3})
    put_be(b, std::uint64_t(v), 2);
  b.push_back(8);
  put_be(b, 3, 4);
  for (const int v : {3, 2, 1})
    put_be(b, std::uint64_t(v), 2);

  const abcm::io::Meshd m = decode_plyd(b);
  REQUIRE(m.vertex_count() == 4);
  CHECK(m.vertices(0, 0) == -2);
  CHECK(m.vertices(1, 3) == 1.5);
  CHECK(m.vertices(2, 2) == 0.5);
  CHECK(int(m.rgba[0]) == 255);
  CHECK(int(m.rgba[1]) == 128);
  CHECK(int(m.rgba[2]) == 0);
  CHECK(int(m.rgba[3]) == 255);
  REQUIRE(m.triangles.size() == 3);  // the quad as a fan of two, then one triangle
  CHECK(m.triangles[0] == std::array<Index, 3>{0, 1, 2});
  CHECK(m.triangles[1] == std::array<Index, 3>{0, 2, 3});
  CHECK(m.triangles[2] == std::array<Index, 3>{3, 2, 1});

  // The same content as ascii with integer colour and alpha.
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property uchar alpha\nelement face 1\nproperty list uchar int vertex_index\nend_header\n"
      "0 0 0 1 2 3 4\n1 0 0 5 6 7 8\n+0 1 -0.5e1 9 10 11 12\n3 0 1 2\n";
  const abcm::io::Meshd a = decode_plyd(text_bytes(ascii));
  CHECK(a.vertices(2, 2) == -5.0);
  CHECK(a.rgba == std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  CHECK(a.triangles.size() == 1);
}

TEST_CASE("ply: malformed files are rejected with a clear error", "[io][ply]") {
  auto expect_text = [](const std::string& s, const std::string& problem) {
    INFO("expected problem: " << problem);
    CHECK_THROWS_WITH(decode_plyd(text_bytes(s)),
                      Catch::StartsWith("abcm::io: mem.ply: ") && Catch::Contains(problem));
  };
  const std::string v3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string f1 = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string ok = "ply\nformat ascii 1.0\n" + v3 + f1 + "end_header\n";
  REQUIRE_NOTHROW(decode_plyd(text_bytes(ok + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")));
  expect_text("", "missing 'ply' magic");
  expect_text("PLY\nformat ascii 1.0\n", "missing 'ply' magic");
  expect_text("# .PCD v0.7\nVERSION 0.7\n", "missing 'ply' magic");
  expect_text("ply\nformat ascii 1.0\n" + v3, "no end_header");
  expect_text("ply\n" + v3 + "end_header\n", "no format line");
  expect_text("ply\nformat ascii 2.0\n" + v3 + "end_header\n", "expected 'format <encoding> 1.0'");
  expect_text("ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format");
  expect_text("ply\nformat ascii 1.0\nelement vertex -1\nend_header\n",
              "invalid element count '-1'");
  expect_text("ply\nformat ascii 1.0\nelement vertex three\nend_header\n", "invalid element count");
  expect_text("ply\nformat ascii 1.0\nproperty float x\nend_header\n",
              "property before any element");
  expect_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
              "unknown property type 'float128'");
  expect_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\nend_header\n",
              "invalid list count type 'float'");
  expect_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\n",
              "duplicate property x");
  expect_text(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "end_header\n0 0\n",
      "no property z");
  expect_text("ply\nformat ascii 1.0\n" + v3 +
                  "property uchar red\nend_header\n0 0 0 1\n0 0 0 1\n0 0 0 1\n",
              "needs all of red, green and blue");
  expect_text("ply\nformat ascii 1.0\n" + v3 +
                  "element face 1\nproperty int flags\nend_header\n"
                  "0 0 0\n1 0 0\n0 1 0\n5\n",
              "no vertex_indices list");
  expect_text("ply\nformat ascii 1.0\n" + f1 + v3 + "end_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n",
              "face element before the vertex element");
  expect_text("ply\nformat ascii 1.0\nwhatever\nend_header\n",
              "unknown PLY header keyword 'whatever'");
  expect_text(ok + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "vertex index 3 out of range (3 vertices)");
  expect_text(ok + "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "vertex index -1 out of range");
  expect_text(ok + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "has 2 vertices, at least 3 needed");
  expect_text(ok + "0 0 0\n1 0 0\n0 1 0\n1e300 0 1 2\n", "invalid list length 1e+300");
  expect_text(ok + "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1e300\n", "vertex index -1e+300 out of range");
  expect_text(ok + "0 0 0\n1 0 0\n0 1 0\nnan 0 1 2\n", "non-integer value");
  expect_text(ok + "0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0\n", "ends while reading z");
  expect_text(ok + "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "invalid number 'x' in y");
  expect_text(ok + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", "non-integer value");
  expect_text(
      "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n",
      "PLY data truncated: element vertex");
  expect_text("ply\nformat ascii 1.0\nelement edge 0\nproperty int a\nend_header\n",
              "no vertex element");

  // Every truncation of a binary mesh is detected.
  const abcm::io::Meshd mesh = test_mesh<double>(true, true);
  const Bytes good = abcm::io::encode_ply(mesh);
  REQUIRE_NOTHROW(decode_plyd(good));
  for (std::size_t k = 0; k < good.size(); ++k) {
    INFO("truncated to " << k << " bytes");
    CHECK_THROWS_AS(decode_plyd(Bytes(good.begin(), good.begin() + long(k))), IoError);
  }
  {
    Bytes bad = good;
    // The last index of the last face (little-endian int32) becomes 99.
    std::fill(bad.end() - 4, bad.end(), std::uint8_t(0));
    bad[bad.size() - 4] = 99;
    CHECK_THROWS_WITH(decode_plyd(bad), Catch::Contains("vertex index 99 out of range"));
  }
  {
    Bytes garbage(3000);
    std::mt19937 rng(3);
    for (auto& g : garbage)
      g = std::uint8_t(rng());
    CHECK_THROWS_AS(decode_plyd(garbage), IoError);
    const std::string head = "ply\nformat binary_little_endian 1.0\n" + v3 + f1 + "end_header\n";
    Bytes b = text_bytes(head);
    b.insert(b.end(), garbage.begin(), garbage.end());
    CHECK_THROWS_AS(decode_plyd(b), IoError);  // garbage indices or list lengths
  }
  // Writer checks.
  abcm::io::Meshd broken = mesh;
  broken.triangles.push_back({0, 1, 5});
  CHECK_THROWS_WITH(abcm::io::encode_ply(broken), Catch::Contains("triangle 4 has vertex index 5"));
  broken = mesh;
  broken.vertices(0, 0) = std::nan("");
  CHECK_THROWS_WITH(abcm::io::encode_ply(broken), Catch::Contains("non-finite"));
  broken = mesh;
  broken.rgba.pop_back();
  CHECK_THROWS_AS(abcm::io::encode_ply(broken), IoError);
  abcm::io::PlyWriteOptions be;
  be.format = abcm::io::PlyFormat::binary_big_endian;
  CHECK_THROWS_WITH(abcm::io::encode_ply(mesh, be), Catch::Contains("not supported"));
  CHECK_THROWS_WITH(abcm::io::read_ply<float>("/nonexistent/m.ply"),
                    Catch::Contains("cannot open"));
}
