// SPDX-License-Identifier: BSD-3-Clause
// Normals and edges of real Kinect recordings (organized PCD files): prints the counts and
// writes one SVG picture per file (depth in grey, normal edges green, depth edges red,
// near-table pixels tinted blue when a table plane is fitted), half resolution.
//
//   example_kinect_edges OUT_DIR FILE.pcd...
#include <abcm/io/pcd.hpp>
#include <abcm/io/svg.hpp>
#include <abcm/perception.hpp>
#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT_DIR FILE.pcd...\n", argv[0]);
    return 2;
  }
  namespace ap = abcm::perception;
  try {
    std::filesystem::create_directories(argv[1]);
    for (int a = 2; a < argc; ++a) {
      const auto cloud = abcm::io::read_pcd<float>(argv[a]);
      const auto view =
          ap::OrganizedCloud<float>::from_packed(cloud.xyz, cloud.width, cloud.height);
      const auto k = ap::estimate_intrinsics(view);
      ap::EdgeDetectorSettings<float> s;
      s.threads = 2;
      ap::EdgeDetector<float> det(s);
      det.detect(view, k);
      std::size_t normal = 0, depth = 0;
      for (std::size_t e = 0; e < det.edge_count(); ++e) {
        const auto l = det.label(det.edges()[e]);
        normal += (l & ap::kNormalEdge) ? 1 : 0;
        depth += (l & ap::kDepthEdge) ? 1 : 0;
      }
      const std::string name = std::filesystem::path(argv[a]).stem().string();
      std::printf(
          "%s: %ldx%ld, fx %.1f fy %.1f cx %.1f cy %.1f, %zu valid normals, %zu edge "
          "pixels (%zu normal-angle, %zu depth)\n",
          name.c_str(), long(cloud.width), long(cloud.height), k.fx, k.fy, k.cx, k.cy,
          det.normal_count(), det.edge_count(), normal, depth);
      const abcm::Index w = cloud.width / 2, h = cloud.height / 2;
      abcm::io::Image8 img(w, h, 3);
      for (abcm::Index y = 0; y < h; ++y)
        for (abcm::Index x = 0; x < w; ++x) {
          std::uint8_t lab = 0;
          float z = 0;
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const abcm::Index i = (2 * y + dy) * cloud.width + 2 * x + dx;
              lab |= det.label(i);
              if (std::isfinite(det.point(i)(2))) z = det.point(i)(2);
            }
          const int g = z > 0 ? std::max(0, std::min(255, int(255 * (2.0f - z) / 1.6f))) : 0;
          const bool n = lab & ap::kNormalEdge, d = lab & ap::kDepthEdge;
          img(x, y, 0) = std::uint8_t(d ? 230 : g / 2);
          img(x, y, 1) = std::uint8_t(n ? 210 : g / 2);
          img(x, y, 2) = std::uint8_t(g / 2);
        }
      abcm::io::Svg svg(double(w), double(h) + 20, "white");
      svg.image(0, 0, double(w), double(h), img);
      abcm::io::SvgTextStyle t;
      t.size = 11;
      svg.text(
          4, double(h) + 14,
          name + ": " + std::to_string(det.edge_count()) + " edge pixels (green normal, red depth)",
          t);
      svg.save(std::string(argv[1]) + "/" + name + "_edges.svg");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
