// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_convert.cpp
/// @brief `abcm convert`: converts point clouds and meshes between PCD encodings and PLY,
/// and turns a depth PNG (millimetres) into an organized cloud with pinhole intrinsics.
#include <abcm/io.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"

namespace {

const char* kConvertFooter =
    "  IN   a .pcd or .ply cloud/mesh, or a 16-bit depth .png (needs --intrinsics)\n"
    "  OUT  a .pcd (organized when IN is organized; --encoding, default binary) or a .ply\n"
    "       (valid points with colour, or the mesh; --encoding ascii|binary)\n"
    "Prints what was read and written.\n";

/// What `abcm convert`'s options write to.
struct ConvertState {
  std::vector<std::string> files;
  std::string encoding = "binary", color;
  std::vector<double> intrinsics;
  double unit = 0.001;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A depth PNG back-projected with pinhole intrinsics: an organized cloud in metres.
abcm::io::PointCloudf cloud_from_depth(const std::string& path, const std::vector<double>& k,
                                       const std::string& color_path, double unit) {
  const auto depth = abcm::io::read_depth_png<float>(path, float(unit));
  abcm::io::PointCloudf c(depth.cols(), depth.rows(), !color_path.empty());
  for (abcm::Index v = 0; v < depth.rows(); ++v)
    for (abcm::Index u = 0; u < depth.cols(); ++u) {
      const float z = depth(v, u);
      if (!std::isfinite(z)) continue;
      c.xyz.col(c.index(u, v)) << float((double(u) - k[2]) * double(z) / k[0]),
          float((double(v) - k[3]) * double(z) / k[1]), z;
    }
  if (!color_path.empty()) {
    const abcm::io::Image8 rgb = abcm::io::read_png8(color_path, 3);
    if (rgb.width != c.width || rgb.height != c.height)
      throw std::runtime_error("--color: " + color_path + " is " + std::to_string(rgb.width) +
                               " x " + std::to_string(rgb.height) + ", the depth image " +
                               std::to_string(c.width) + " x " + std::to_string(c.height));
    for (abcm::Index i = 0; i < c.size(); ++i)
      for (int ch = 0; ch < 3; ++ch)
        c.rgba[std::size_t(4 * i + ch)] = rgb.data[std::size_t(3 * i + ch)];
  }
  return c;
}

int run_convert(ConvertState& state, const abcm::cli::Options& parser) {
  const std::vector<std::string>& files = state.files;
  const std::string &encoding = state.encoding, &color = state.color;
  const std::vector<double>& intrinsics = state.intrinsics;
  const double unit = state.unit;
  abcm::cli::require(unit > 0, "--depth-unit must be positive");
  abcm::cli::require(!parser.given("--intrinsics") ||
                         (intrinsics.size() == 4 && intrinsics[0] > 0 && intrinsics[1] > 0),
                     "--intrinsics needs fx,fy,cx,cy with positive focal lengths");
  abcm::cli::require_one_of("--encoding", encoding, {"ascii", "binary", "binary_compressed"});
  if (files.size() != 2) {
    std::fprintf(stderr, "abcm convert: IN and OUT are needed\n%s", parser.help("abcm").c_str());
    return 2;
  }
  const std::string& in = files[0];
  const std::string& out = files[1];
  abcm::cli::require(ends_with(out, ".pcd") || ends_with(out, ".ply"),
                     out + ": unknown output type (.pcd or .ply)");
  abcm::cli::require(!ends_with(out, ".ply") || encoding != "binary_compressed",
                     "--encoding for PLY: ascii or binary");

  // Read.
  abcm::io::PointCloudf cloud;
  abcm::io::Meshf mesh;
  bool is_mesh = false;
  if (ends_with(in, ".pcd")) {
    cloud = abcm::io::read_pcd<float>(in);
  } else if (ends_with(in, ".ply")) {
    mesh = abcm::io::read_ply<float>(in);
    is_mesh = true;
  } else if (ends_with(in, ".png")) {
    abcm::cli::require(!intrinsics.empty(), "a depth PNG needs --intrinsics fx,fy,cx,cy");
    cloud = cloud_from_depth(in, intrinsics, color, unit);
  } else {
    throw abcm::cli::UsageError(in + ": unknown input type (.pcd, .ply or .png)");
  }
  if (is_mesh)
    std::printf("read %s: %ld vertices, %zu triangles%s\n", in.c_str(), long(mesh.vertex_count()),
                mesh.triangles.size(), mesh.rgba.empty() ? "" : ", colour");
  else
    std::printf("read %s: %ld x %ld points, %ld missing%s\n", in.c_str(), long(cloud.width),
                long(cloud.height), long(cloud.missing_count()),
                cloud.has_colour() ? ", colour" : "");

  // Write.
  if (ends_with(out, ".pcd")) {
    if (is_mesh) {
      cloud = abcm::io::PointCloudf(mesh.vertex_count(), 1);
      cloud.xyz = mesh.vertices;
      cloud.rgba = mesh.rgba;
    }
    abcm::io::PcdEncoding enc = abcm::io::PcdEncoding::binary;
    if (encoding == "ascii") {
      enc = abcm::io::PcdEncoding::ascii;
    } else if (encoding == "binary_compressed") {
      enc = abcm::io::PcdEncoding::binary_compressed;
    } else if (encoding != "binary") {
      throw abcm::cli::UsageError("--encoding for PCD: ascii, binary or binary_compressed");
    }
    abcm::io::write_pcd(out, cloud, enc);
    std::printf("wrote %s: PCD %s, %ld x %ld\n", out.c_str(), encoding.c_str(), long(cloud.width),
                long(cloud.height));
  } else if (ends_with(out, ".ply")) {
    abcm::io::PlyWriteOptions opt;
    if (encoding == "ascii") {
      opt.format = abcm::io::PlyFormat::ascii;
    } else if (encoding != "binary") {
      throw abcm::cli::UsageError("--encoding for PLY: ascii or binary");
    }
    if (!is_mesh) mesh = abcm::io::points_of(cloud);
    abcm::io::write_ply(out, mesh, opt);
    std::printf("wrote %s: PLY %s, %ld vertices, %zu triangles\n", out.c_str(),
                opt.format == abcm::io::PlyFormat::ascii ? "ascii" : "binary_little_endian",
                long(mesh.vertex_count()), mesh.triangles.size());
  } else {
    throw abcm::cli::UsageError(out + ": unknown output type (.pcd or .ply)");
  }
  return 0;
}

abcm::cli::RunFn setup_convert(CLI::App& app) {
  auto state = std::make_shared<ConvertState>();
  abcm::cli::Options p(app);
  p.footer(kConvertFooter);
  p.positional("FILES", state->files, "IN OUT (below)");
  p.value("--encoding", state->encoding,
          "ascii | binary | binary_compressed (PCD); ascii | binary (PLY)");
  p.value("--intrinsics", state->intrinsics, "fx,fy,cx,cy of a depth PNG (pixels)");
  p.value("--color", state->color, "colour PNG registered with the depth image (same size)");
  p.value("--depth-unit", state->unit, "metres per depth count");
  return [state, p] { return run_convert(*state, p); };
}

const abcm::cli::Registration kConvert(
    "convert", "convert clouds and meshes between PCD encodings and PLY; depth PNG to a cloud",
    setup_convert);

}  // namespace
