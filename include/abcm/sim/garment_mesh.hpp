// SPDX-License-Identifier: BSD-3-Clause
/// @file garment_mesh.hpp
/// @brief Two-panel garment meshes: front and back panels triangulated from a template and
/// joined along every non-opening edge, so each opening is a closed loop of mesh vertices.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "detail/delaunay.hpp"
#include "garment_template.hpp"

namespace abcm::sim {

/// @brief Options of make_garment_mesh().
template <class Scalar>
struct MeshOptions {
  Scalar resolution = Scalar(0.02);  ///< target edge length in metres
  Scalar thickness = Scalar(0.004);  ///< rest distance between front and back panel, metres
  int min_opening_points = 8;        ///< least number of segments along an opening on one panel
};

/// @brief A closed triangle mesh of a garment (two panels) with its openings as vertex loops.
///
/// Rest coordinates: the template plane is the x-y plane, the back panel at z = 0, the front
/// panel at z = `thickness` and the seam (shared) vertices in between. Each opening loop runs
/// along the front panel from the template's t_a to t_b and back along the back panel, so its
/// shoelace normal (Eq. 14) points into the garment.
template <class Scalar>
struct GarmentMesh {
  Points3<Scalar> rest;                         ///< 3 x V rest positions
  Points2<Scalar> uv;                           ///< 2 x V template (flat) coordinates
  std::vector<std::array<Index, 3>> triangles;  ///< outward-facing index triples
  std::vector<char> is_front;                   ///< per vertex: 1 front panel or seam, 0 back only
  std::vector<char> is_seam;                    ///< per vertex: 1 shared by both panels
  std::vector<std::vector<Index>> opening_loops;   ///< per template opening: vertex loop
  std::vector<std::array<Index, 2>> opening_ends;  ///< per opening: vertices of t_a and t_b
  std::vector<std::array<Index, 2>> edges;         ///< unique mesh edges
  /// per interior edge: the two vertices opposite it (for bending constraints)
  std::vector<std::array<Index, 2>> bend_pairs;

  /// Number of vertices.
  Index vertex_count() const { return rest.cols(); }
};

namespace detail {

/// Unique edges and the opposite-vertex pairs of the edges shared by two triangles.
inline void build_edges(const std::vector<std::array<Index, 3>>& tris, Index nv,
                        std::vector<std::array<Index, 2>>& edges,
                        std::vector<std::array<Index, 2>>& bend) {
  struct E {
    Index a, b, opp;
  };
  std::vector<E> all;
  all.reserve(tris.size() * 3);
  for (const auto& t : tris)
    for (int e = 0; e < 3; ++e) {
      Index a = t[e], b = t[(e + 1) % 3];
      if (a > b) std::swap(a, b);
      all.push_back({a, b, t[(e + 2) % 3]});
    }
  std::sort(all.begin(), all.end(),
            [nv](const E& x, const E& y) { return x.a * nv + x.b < y.a * nv + y.b; });
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].a == all[i].a && all[j].b == all[i].b)
      ++j;
    edges.push_back({all[i].a, all[i].b});
    if (j - i == 2 && all[i].opp != all[i + 1].opp) bend.push_back({all[i].opp, all[i + 1].opp});
    i = j;
  }
}

}  // namespace detail

/// @brief Builds the two-panel mesh of a template.
/// @throws std::invalid_argument for an invalid template or resolution.
template <class Scalar>
GarmentMesh<Scalar> make_garment_mesh(const GarmentTemplate<Scalar>& t,
                                      const MeshOptions<Scalar>& options = {}) {
  validate_template(t);
  if (!(options.resolution > Scalar(0.002)))
    throw std::invalid_argument("abcm::sim::make_garment_mesh: resolution must exceed 2 mm");
  std::vector<detail::P2> outline;
  for (Index i = 0; i < t.outline.cols(); ++i)
    outline.emplace_back(double(t.outline(0, i)), double(t.outline(1, i)));
  // every opening gets at least `min_opening_points` vertices per panel
  std::vector<int> min_segments(outline.size(), 1);
  for (std::size_t k = 0; k < t.openings.size(); ++k) {
    const auto path = t.opening_path(k);
    const int per_edge = (options.min_opening_points + static_cast<int>(path.size()) - 2) /
                         std::max(1, static_cast<int>(path.size()) - 1);
    for (std::size_t e = 0; e + 1 < path.size(); ++e)
      min_segments[static_cast<std::size_t>(path[e])] = std::max(1, per_edge);
  }
  const auto tri = detail::triangulate_polygon(outline, double(options.resolution), min_segments);
  const int nb = tri.boundary_count;
  const Index np = static_cast<Index>(tri.points.size());

  // boundary point index of every outline corner
  std::vector<int> corner_point(static_cast<std::size_t>(t.outline.cols()), -1);
  for (int i = 0; i < nb; ++i)
    if (tri.corner_of[static_cast<std::size_t>(i)] >= 0)
      corner_point[static_cast<std::size_t>(tri.corner_of[static_cast<std::size_t>(i)])] = i;

  // boundary points strictly inside an opening path are not seams: they get a back copy
  std::vector<char> open_point(static_cast<std::size_t>(np), 0);
  std::vector<std::vector<int>> paths;  // boundary point indices of each opening, t_a .. t_b
  for (const auto& o : t.openings) {
    std::vector<int> path;
    const int a = corner_point[static_cast<std::size_t>(o.from)];
    const int b = corner_point[static_cast<std::size_t>(o.to)];
    for (int i = a;; i = (i + 1) % nb) {
      path.push_back(i);
      if (i == b) break;
    }
    for (std::size_t k = 1; k + 1 < path.size(); ++k)
      open_point[static_cast<std::size_t>(path[k])] = 1;
    paths.push_back(path);
  }
  std::vector<Index> back(static_cast<std::size_t>(np));
  Index nv = np;
  GarmentMesh<Scalar> mesh;
  std::vector<char> seam(static_cast<std::size_t>(np), 0);
  for (Index i = 0; i < np; ++i) {
    const bool is_seam = i < nb && !open_point[static_cast<std::size_t>(i)];
    seam[static_cast<std::size_t>(i)] = is_seam;
    back[static_cast<std::size_t>(i)] = is_seam ? i : nv++;
  }
  mesh.rest.resize(3, nv);
  mesh.uv.resize(2, nv);
  mesh.is_front.assign(static_cast<std::size_t>(nv), 0);
  mesh.is_seam.assign(static_cast<std::size_t>(nv), 0);
  const Scalar th = options.thickness;
  for (Index i = 0; i < np; ++i) {
    const auto& q = tri.points[static_cast<std::size_t>(i)];
    const Index b = back[static_cast<std::size_t>(i)];
    const bool s = seam[static_cast<std::size_t>(i)];
    mesh.uv.col(i) << Scalar(q.x()), Scalar(q.y());
    mesh.rest.col(i) << Scalar(q.x()), Scalar(q.y()), s ? Scalar(0.5) * th : th;
    mesh.is_front[static_cast<std::size_t>(i)] = 1;
    mesh.is_seam[static_cast<std::size_t>(i)] = s;
    if (b != i) {
      mesh.uv.col(b) = mesh.uv.col(i);
      mesh.rest.col(b) << Scalar(q.x()), Scalar(q.y()), Scalar(0);
    }
  }
  for (const auto& tr : tri.triangles) {
    mesh.triangles.push_back({Index(tr[0]), Index(tr[1]), Index(tr[2])});  // front faces +z
    mesh.triangles.push_back({back[static_cast<std::size_t>(tr[0])],
                              back[static_cast<std::size_t>(tr[2])],
                              back[static_cast<std::size_t>(tr[1])]});  // back faces -z
  }
  for (const auto& path : paths) {
    std::vector<Index> loop;
    for (int p : path)
      loop.push_back(Index(p));
    for (std::size_t k = path.size() - 2; k >= 1; --k)
      loop.push_back(back[static_cast<std::size_t>(path[k])]);
    mesh.opening_loops.push_back(loop);
    mesh.opening_ends.push_back({Index(path.front()), Index(path.back())});
  }
  detail::build_edges(mesh.triangles, nv, mesh.edges, mesh.bend_pairs);
  return mesh;
}

}  // namespace abcm::sim
