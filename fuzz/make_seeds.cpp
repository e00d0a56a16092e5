// SPDX-License-Identifier: BSD-3-Clause
/// @file make_seeds.cpp
/// @brief Writes the seed corpora of the fuzz targets (run by the build, nothing committed):
/// `abcm_fuzz_make_seeds OUT_DIR TEMPLATE_DIR` fills OUT_DIR/<target>/ with small valid files
/// of every encoding the readers support, made with abcm::io's writers and, for the PNG
/// variants the writer does not produce (palette, 1-bit, interlaced), by hand.
#include <abcm/io.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "../tests/support/png_chunks.hpp"

namespace {

namespace fs = std::filesystem;
using abcm::test::Bytes;

void put(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  abcm::io::detail::write_file_bytes((dir / name).string(), text.data(), text.size());
}

void put(const fs::path& dir, const std::string& name, const Bytes& bytes) {
  fs::create_directories(dir);
  abcm::io::detail::write_file_bytes((dir / name).string(), bytes.data(), bytes.size());
}

void png_seeds(const fs::path& dir) {
  abcm::io::Image8 rgb(5, 4, 3), gray(3, 3, 1), ga(2, 3, 2), rgba(4, 2, 4);
  for (std::size_t i = 0; i < rgb.data.size(); ++i)
    rgb.data[i] = std::uint8_t(i * 37);
  for (std::size_t i = 0; i < gray.data.size(); ++i)
    gray.data[i] = std::uint8_t(i * 29);
  put(dir, "rgb8.png", abcm::io::encode_png(rgb));
  put(dir, "gray8.png", abcm::io::encode_png(gray));
  put(dir, "ga8.png", abcm::io::encode_png(ga));
  put(dir, "rgba8.png", abcm::io::encode_png(rgba));
  abcm::io::Image16 depth(4, 3, 1), rgb16(2, 2, 3);
  for (std::size_t i = 0; i < depth.data.size(); ++i)
    depth.data[i] = std::uint16_t(i * 1000);
  put(dir, "depth16.png", abcm::io::encode_png(depth));
  put(dir, "rgb16.png", abcm::io::encode_png(rgb16));
  using abcm::test::ihdr_body;
  using abcm::test::png_of_chunks;
  using abcm::test::zlib_compress;
  // Palette (2 bits) with tRNS, 1-bit gray, and Adam7-interlaced 8-bit gray.
  put(dir, "palette2.png",
      png_of_chunks({{"IHDR", ihdr_body(4, 2, 2, 3, 0)},
                     {"PLTE", Bytes{255, 0, 0, 0, 255, 0, 0, 0, 255}},
                     {"tRNS", Bytes{128}},
                     {"IDAT", zlib_compress(Bytes{0, 0x1B, 1, 0x24})},
                     {"IEND", {}}}));
  put(dir, "gray1.png",
      png_of_chunks({{"IHDR", ihdr_body(9, 2, 1, 0, 0)},
                     {"IDAT", zlib_compress(Bytes{0, 0xA5, 0x80, 2, 0x0F, 0x00})},
                     {"IEND", {}}}));
  Bytes interlaced;  // 3 x 3 gray: passes 1 (1x1), 4 (1x1 at x=2), 5 (2x1 at y=2), 6 (1x2), 7
  for (const Bytes& row : {Bytes{0, 10}, Bytes{0, 20}, Bytes{4, 30, 40}, Bytes{1, 50}, Bytes{0, 60},
                           Bytes{2, 70, 80, 90}})
    interlaced.insert(interlaced.end(), row.begin(), row.end());
  put(dir, "adam7.png",
      png_of_chunks(
          {{"IHDR", ihdr_body(3, 3, 8, 0, 1)}, {"IDAT", zlib_compress(interlaced)}, {"IEND", {}}}));
}

void cloud_seeds(const fs::path& pcd, const fs::path& ply) {
  abcm::io::PointCloudf cloud(3, 2, true);
  for (abcm::Index i = 0; i < cloud.size(); ++i) {
    cloud.xyz.col(i) << float(i) * 0.1f, -float(i), 1.5f;
    cloud.rgba[std::size_t(4 * i)] = std::uint8_t(40 * i);
  }
  cloud.xyz.col(2).setConstant(std::numeric_limits<float>::quiet_NaN());
  abcm::io::PointCloudf plain(4, 1);
  plain.xyz.setRandom();
  using abcm::io::PcdEncoding;
  for (const auto& [name, enc] :
       {std::pair{"ascii", PcdEncoding::ascii}, std::pair{"binary", PcdEncoding::binary},
        std::pair{"compressed", PcdEncoding::binary_compressed}}) {
    put(pcd, std::string("colour_") + name + ".pcd", abcm::io::encode_pcd(cloud, enc));
    abcm::io::PcdWriteOptions o;
    o.colour_field = abcm::io::PcdColourField::rgba;
    o.double_precision = true;
    put(pcd, std::string("rgba_double_") + name + ".pcd", abcm::io::encode_pcd(cloud, enc, o));
    put(pcd, std::string("plain_") + name + ".pcd", abcm::io::encode_pcd(plain, enc));
  }
  abcm::io::Meshf mesh;
  mesh.vertices.resize(3, 4);
  mesh.vertices << 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0.5f;
  mesh.normals = Eigen::Matrix<float, 3, Eigen::Dynamic>::Zero(3, 4);
  mesh.normals.row(2).setOnes();
  mesh.rgba.assign(16, 200);
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}};
  abcm::io::PlyWriteOptions o;
  put(ply, "mesh_binary.ply", abcm::io::encode_ply(mesh, o));
  o.format = abcm::io::PlyFormat::ascii;
  put(ply, "mesh_ascii.ply", abcm::io::encode_ply(mesh, o));
  o.double_precision = true;
  put(ply, "mesh_ascii_double.ply", abcm::io::encode_ply(mesh, o));
  put(ply, "quad_big_endian.ply",
      std::string(
          "ply\nformat ascii 1.0\ncomment hand-made\nelement vertex 4\n"
          "property float x\nproperty float y\nproperty float z\n"
          "property uchar red\nproperty uchar green\nproperty uchar blue\n"
          "element face 1\nproperty list uchar int vertex_indices\n"
          "element extra 1\nproperty list uchar float values\nend_header\n"
          "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 9 9 9\n4 0 1 2 3\n2 0.5 1\n"));
}

void text_seeds(const fs::path& json, const fs::path& yaml, const fs::path& templates,
                const fs::path& shipped) {
  put(json, "values.json",
      std::string(R"({"a": [1, -2.5e-3, 1e300, true, false, null], "s": "x\u00e9\ud83d\ude00\n",)"
                  R"( "o": {"nested": [[[]], {}]}})"));
  put(json, "matrix.json", std::string("[[1, 2, 3], [4, 5, 6], [7, 8, 9]]\n"));
  put(yaml, "annotation.yaml",
      std::string("---\n# a CloPeMa-like annotation\nimage: cloA001.png\nsize: [640, 480]\n"
                  "corners:\n  - [10, 20]\n  - {x: 1.5, y: .inf}\n  - - 1\n    - 2\n"
                  "name: 'it''s'\ntext: \"tab\\there \\u00e9\"\nflags: {a: true, b: ~, c: -1e3}\n"
                  "list:\n- key: value\n  other: 2\n- plain scalar\n...\n"));
  put(yaml, "flow.yaml", std::string("[1, [2, {a: [3, 4]}], 'q', \"r\"]\n"));
  for (const auto& e : fs::directory_iterator(shipped))
    if (e.path().extension() == ".json") {
      fs::create_directories(templates);
      fs::copy_file(e.path(), templates / e.path().filename(),
                    fs::copy_options::overwrite_existing);
      fs::copy_file(e.path(), json / e.path().filename(), fs::copy_options::overwrite_existing);
    }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: abcm_fuzz_make_seeds OUT_DIR TEMPLATE_DIR\n";
    return 2;
  }
  try {
    const fs::path out = argv[1];
    png_seeds(out / "png");
    cloud_seeds(out / "pcd", out / "ply");
    text_seeds(out / "json", out / "yaml", out / "template", argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "abcm_fuzz_make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
