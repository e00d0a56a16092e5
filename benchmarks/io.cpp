// SPDX-License-Identifier: BSD-3-Clause
// Benchmarks of abcm::io: encoding and decoding one 640 x 480 Kinect frame as PCD (all
// encodings) and PNG (8-bit RGB colour, 16-bit depth), in memory (no disk time).
#include <benchmark/benchmark.h>

#include <abcm/io.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

// The real mug-on-a-table Kinect frame if present, else a synthetic 640 x 480 scene
// (a tilted plane with a hole pattern and a colour ramp).
const abcm::io::PointCloudf& kinect_frame() {
  static const abcm::io::PointCloudf cloud = [] {
    const char* env = std::getenv("ABCM_DATA_DIR");
    const std::string path = std::string(env && *env ? env : ABCM_TEST_DATA_DIR) +
                             "/kinect/table_scene_mug_stereo_textured.pcd";
    if (std::filesystem::exists(path)) return abcm::io::read_pcd<float>(path);
    abcm::io::PointCloudf c(640, 480, true);
    for (abcm::Index v = 0; v < 480; ++v)
      for (abcm::Index u = 0; u < 640; ++u) {
        const abcm::Index i = c.index(u, v);
        if ((u / 40 + v / 40) % 7 == 0) continue;  // missing
        const float z = 1.0f + 0.001f * float(v);
        c.xyz.col(i) << (float(u) - 319.5f) * z / 525.0f, (float(v) - 239.5f) * z / 525.0f, z;
        c.rgba[std::size_t(4 * i)] = std::uint8_t(u / 3);
        c.rgba[std::size_t(4 * i + 1)] = std::uint8_t(v / 2);
        c.rgba[std::size_t(4 * i + 2)] = std::uint8_t((u + v) / 5);
      }
    return c;
  }();
  return cloud;
}

abcm::io::Image8 colour_image() {
  const auto& c = kinect_frame();
  abcm::io::Image8 img(c.width, c.height, 3);
  for (abcm::Index i = 0; i < c.size(); ++i)
    for (int k = 0; k < 3; ++k)
      img.data[std::size_t(3 * i + k)] = c.rgba[std::size_t(4 * i + k)];
  return img;
}

abcm::io::Image16 depth_image() {
  const auto& c = kinect_frame();
  abcm::io::DepthImage<float> z(c.height, c.width);
  for (abcm::Index v = 0; v < c.height; ++v)
    for (abcm::Index u = 0; u < c.width; ++u)
      z(v, u) = c.xyz(2, c.index(u, v));
  return abcm::io::depth_to_image(z);
}

void BM_EncodePcd(benchmark::State& state) {
  const auto enc = static_cast<abcm::io::PcdEncoding>(state.range(0));
  const auto& c = kinect_frame();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<std::uint8_t> b = abcm::io::encode_pcd(c, enc);
    bytes = b.size();
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["file_bytes"] = double(bytes);
  state.SetItemsProcessed(state.iterations() * c.size());
}
BENCHMARK(BM_EncodePcd)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("ascii0_binary1_compressed2")
    ->Unit(benchmark::kMillisecond);

void BM_DecodePcd(benchmark::State& state) {
  const auto enc = static_cast<abcm::io::PcdEncoding>(state.range(0));
  const std::vector<std::uint8_t> b = abcm::io::encode_pcd(kinect_frame(), enc);
  for (auto _ : state) {
    const abcm::io::PointCloudf c = abcm::io::decode_pcd<float>(b.data(), b.size());
    benchmark::DoNotOptimize(c.xyz.data());
  }
  state.SetItemsProcessed(state.iterations() * kinect_frame().size());
}
BENCHMARK(BM_DecodePcd)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("ascii0_binary1_compressed2")
    ->Unit(benchmark::kMillisecond);

void BM_EncodePngColour(benchmark::State& state) {
  const abcm::io::Image8 img = colour_image();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<std::uint8_t> b = abcm::io::encode_png(img, int(state.range(0)));
    bytes = b.size();
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["file_bytes"] = double(bytes);
  state.SetItemsProcessed(state.iterations() * img.width * img.height);
}
BENCHMARK(BM_EncodePngColour)->Arg(1)->Arg(6)->ArgName("level")->Unit(benchmark::kMillisecond);

void BM_EncodePngDepth(benchmark::State& state) {
  const abcm::io::Image16 img = depth_image();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<std::uint8_t> b = abcm::io::encode_png(img, int(state.range(0)));
    bytes = b.size();
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["file_bytes"] = double(bytes);
  state.SetItemsProcessed(state.iterations() * img.width * img.height);
}
BENCHMARK(BM_EncodePngDepth)->Arg(1)->Arg(6)->ArgName("level")->Unit(benchmark::kMillisecond);

void BM_DecodePng(benchmark::State& state) {
  const bool depth = state.range(0) == 1;
  const std::vector<std::uint8_t> b =
      depth ? abcm::io::encode_png(depth_image()) : abcm::io::encode_png(colour_image());
  for (auto _ : state) {
    if (depth) {
      const abcm::io::Image16 img = abcm::io::decode_png16(b.data(), b.size(), "bench");
      benchmark::DoNotOptimize(img.data.data());
    } else {
      const abcm::io::Image8 img = abcm::io::decode_png8(b.data(), b.size(), "bench");
      benchmark::DoNotOptimize(img.data.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_DecodePng)->Arg(0)->Arg(1)->ArgName("colour0_depth1")->Unit(benchmark::kMillisecond);

}  // namespace
