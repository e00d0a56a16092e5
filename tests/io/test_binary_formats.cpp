// SPDX-License-Identifier: BSD-3-Clause
// Tests of the binary formats of abcm::io: PNG, PCD, PLY (round trips, real files,
// malformed input).
#include <zlib.h>

#include <abcm/io/png.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

using abcm::Index;
using abcm::io::Image;
using abcm::io::Image16;
using abcm::io::Image8;
using abcm::io::IoError;

namespace {

using Bytes = std::vector<std::uint8_t>;

std::string temp_path(const std::string& name) {
  static const std::string tag = std::to_string(std::random_device{}());
  return (std::filesystem::temp_directory_path() / ("abcm_io_test_" + tag + "_" + name)).string();
}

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
void put32(Bytes& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8)
    b.push_back(std::uint8_t(v >> s));
}

void add_chunk(Bytes& png, const std::string& type, const Bytes& body, bool good_crc = true) {
  put32(png, std::uint32_t(body.size()));
  Bytes tb(type.begin(), type.end());
  tb.insert(tb.end(), body.begin(), body.end());
  png.insert(png.end(), tb.begin(), tb.end());
  std::uint32_t crc = std::uint32_t(crc32(0, tb.data(), uInt(tb.size())));
  put32(png, good_crc ? crc : crc ^ 1u);
}

Bytes ihdr_body(std::uint32_t w, std::uint32_t h, int bit_depth, int color_type, int interlace) {
  Bytes b;
  put32(b, w);
  put32(b, h);
  b.push_back(std::uint8_t(bit_depth));
  b.push_back(std::uint8_t(color_type));
  b.push_back(0);
  b.push_back(0);
  b.push_back(std::uint8_t(interlace));
  return b;
}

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

Bytes zlib_compress(const Bytes& raw) {
  uLongf n = compressBound(uLong(raw.size()));
  Bytes z(n);
  REQUIRE(compress(z.data(), &n, raw.data(), uLong(raw.size())) == Z_OK);
  z.resize(n);
  return z;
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
  expect(Bytes(good.begin(), good.begin() + 16), "truncated PNG chunk");
  expect(Bytes(good.begin(), good.begin() + 24), "runs past the end of the file");
  expect(Bytes(good.begin(), good.end() - 12), "no IEND");
  {
    Bytes bad = good;
    bad[30] ^= 0xff;  // inside IHDR data
    expect(bad, "CRC mismatch in PNG chunk IHDR");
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
  expect(with_chunks({{"IDAT", idat}, {"IEND", {}}}), "does not start with IHDR");
  expect(with_chunks({{"IHDR", ihdr_body(6, 5, 3, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "invalid PNG colour type 2 with bit depth 3");
  expect(with_chunks({{"IHDR", ihdr_body(6, 5, 8, 5, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "invalid PNG colour type 5");
  expect(with_chunks({{"IHDR", ihdr_body(0, 5, 8, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "invalid PNG size 0 x 5");
  expect(with_chunks({{"IHDR", ihdr_body(100000, 100000, 16, 6, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "too large");
  expect(with_chunks({{"IHDR", ihdr_body(6, 5, 8, 2, 2)}, {"IDAT", idat}, {"IEND", {}}}),
         "interlace method 2");
  expect(with_chunks({{"IHDR", Bytes(12, 1)}, {"IDAT", idat}, {"IEND", {}}}), "length 12");
  expect(with_chunks({{"IHDR", ihdr}, {"IHDR", ihdr}, {"IDAT", idat}, {"IEND", {}}}),
         "duplicate IHDR");
  expect(with_chunks({{"IHDR", ihdr}, {"IEND", {}}}), "no IDAT");
  expect(with_chunks({{"IHDR", ihdr}, {"ABCD", {1}}, {"IDAT", idat}, {"IEND", {}}}),
         "unsupported critical PNG chunk ABCD");
  expect(
      with_chunks({{"IHDR", ihdr}, {"IDAT", idat}, {"tEXt", {'a'}}, {"IDAT", idat}, {"IEND", {}}}),
      "not consecutive");
  expect(with_chunks({{"IHDR", ihdr_body(6, 6, 8, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "has 95 bytes after decompression, expected 114");
  expect(with_chunks({{"IHDR", ihdr_body(6, 4, 8, 2, 0)}, {"IDAT", idat}, {"IEND", {}}}),
         "longer than 76 bytes");
  expect(with_chunks({{"IHDR", ihdr}, {"IDAT", Bytes(idat.begin(), idat.end() - 6)}, {"IEND", {}}}),
         "truncated PNG image data");
  {
    Bytes garbage(40);
    for (std::size_t i = 0; i < garbage.size(); ++i)
      garbage[i] = std::uint8_t(i * 97 + 13);
    expect(with_chunks({{"IHDR", ihdr}, {"IDAT", garbage}, {"IEND", {}}}),
           "corrupt PNG image data");
  }
  {
    Bytes bad_raw = raw;
    bad_raw[0] = 7;
    expect(with_chunks({{"IHDR", ihdr}, {"IDAT", zlib_compress(bad_raw)}, {"IEND", {}}}),
           "invalid PNG filter type 7 in row 0");
  }
  {
    const Bytes pal_ihdr = ihdr_body(2, 1, 8, 3, 0);
    const Bytes pal_idat = zlib_compress(Bytes{0, 0, 2});
    expect(with_chunks({{"IHDR", pal_ihdr}, {"IDAT", pal_idat}, {"IEND", {}}}), "without PLTE");
    expect(
        with_chunks({{"IHDR", pal_ihdr}, {"PLTE", Bytes(6, 9)}, {"IDAT", pal_idat}, {"IEND", {}}}),
        "palette index 2 out of range (palette has 2 entries)");
    expect(
        with_chunks({{"IHDR", pal_ihdr}, {"PLTE", Bytes(7, 9)}, {"IDAT", pal_idat}, {"IEND", {}}}),
        "invalid PLTE chunk length 7");
    expect(with_chunks({{"IHDR", pal_ihdr},
                        {"PLTE", Bytes(6, 9)},
                        {"tRNS", Bytes(3, 1)},
                        {"IDAT", pal_idat},
                        {"IEND", {}}}),
           "tRNS chunk longer than the palette");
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
