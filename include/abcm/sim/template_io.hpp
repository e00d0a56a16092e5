// SPDX-License-Identifier: BSD-3-Clause
/// @file template_io.hpp
/// @brief Reading and writing garment templates (format "abcm-garment-template", version 1,
/// docs/simulation.md) with the abcm::io JSON parser.
///
/// Every error is an abcm::io::JsonError whose message names the file, the line and column
/// of the offending value, and the problem, e.g.
/// `abcm::io: pants_child.json:14:18: opening 'waist': vertex 12 out of range [0, 6]`.
#pragma once

#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "../io/json.hpp"
#include "garment_template.hpp"

namespace abcm::sim {

namespace detail {

inline Vec2<double> json_point2(const io::Json& j) {
  if (!j.is_array() || j.size() != 2 || !j.at(0).is_number() || !j.at(1).is_number())
    throw j.error("expected a 2D point [x, y] in metres");
  const Vec2<double> p(j.at(0).as_number(), j.at(1).as_number());
  if (!within_template_range(p))
    throw j.error("coordinate beyond " + std::to_string(int(kMaxTemplateCoordinate)) +
                  " m (a template is in metres)");
  return p;
}

inline Points2<double> json_points2(const io::Json& j, std::size_t least) {
  if (!j.is_array()) throw j.error("expected an array of 2D points [[x, y], ...]");
  if (j.size() < least || j.size() > std::size_t(kMaxTemplateVertices))
    throw j.error("expected " + std::to_string(least) + " to " +
                  std::to_string(kMaxTemplateVertices) + " points, got " +
                  std::to_string(j.size()));
  Points2<double> p(2, static_cast<Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i)
    p.col(static_cast<Index>(i)) = json_point2(j.at(i));
  return p;
}

inline const std::string& json_string(const io::Json& object, const char* key) {
  const io::Json& v = object.at(key);
  if (!v.is_string() || v.as_string().empty())
    throw v.error(std::string(key) + ": expected a non-empty string");
  return v.as_string();
}

inline io::Json point2_json(double x, double y) {
  return io::Json::array({x, y});
}

}  // namespace detail

/// @brief Parses a template from a JSON document (see docs/simulation.md for the fields).
/// @param j the parsed document; its source name and positions are used in messages.
/// @throws io::JsonError naming the source, the line and column and the problem.
template <class Scalar = double>
GarmentTemplate<Scalar> template_from_json(const io::Json& j) {
  if (!j.is_object()) throw j.error("a garment template must be a JSON object");
  const io::Json& fmt = j.at("format");
  if (!fmt.is_string() || fmt.as_string() != "abcm-garment-template")
    throw fmt.error("format must be \"abcm-garment-template\"");
  const io::Json& ver = j.at("format_version");
  const auto version = ver.as_int();
  if (version < 1 || version > kTemplateFormatVersion)
    throw ver.error("unsupported format_version " + std::to_string(version) +
                    " (this library reads 1.." + std::to_string(kTemplateFormatVersion) + ")");
  GarmentTemplate<double> t;
  t.format_version = static_cast<int>(version);
  t.category = detail::json_string(j, "category");
  t.size = detail::json_string(j, "size");
  if (const io::Json* units = j.find("units"))
    if (!units->is_string() || units->as_string() != "m") throw units->error("units must be \"m\"");
  const io::Json& outline = j.at("outline");
  t.outline = detail::json_points2(outline, 3);
  const Index n = t.outline.cols();
  {
    // geometry problems are reported at the outline
    GarmentTemplate<double> probe;
    probe.category = t.category;
    probe.outline = t.outline;
    probe.openings.push_back({"probe", 0, 1});
    probe.entry_opening = "probe";
    const std::string p = template_problem(probe);
    if (!p.empty()) throw outline.error("outline: " + p);
  }
  const io::Json& openings = j.at("openings");
  if (!openings.is_array() || openings.size() == 0)
    throw openings.error("openings: expected a non-empty array");
  // Each opening is checked alone, against the vertices the earlier ones use (the outline's
  // O(n^2) simplicity test ran once above); the whole template is checked once at the end.
  std::vector<int> used(static_cast<std::size_t>(n), 0);
  std::set<std::string> names;
  for (const io::Json& o : openings.as_array()) {
    if (!o.is_object()) throw o.error("an opening must be an object {name, from, to}");
    TemplateOpening op;
    op.name = detail::json_string(o, "name");
    for (const char* key : {"from", "to"}) {
      const io::Json& v = o.at(key);
      const auto idx = v.as_int();
      if (idx < 0 || idx >= n)
        throw v.error("opening '" + op.name + "': vertex " + std::to_string(idx) +
                      " out of range [0, " + std::to_string(n - 1) + "]");
      (std::string(key) == "from" ? op.from : op.to) = static_cast<Index>(idx);
    }
    t.openings.push_back(op);
    const std::string p = detail::opening_problem(t, t.openings.size() - 1, used);
    if (!p.empty()) throw o.error(p);
    if (!names.insert(op.name).second) throw o.error("duplicate opening name '" + op.name + "'");
  }
  const auto known = [&](const std::string& name) { return names.count(name) > 0; };
  const io::Json& entry = j.at("entry_opening");
  t.entry_opening = detail::json_string(j, "entry_opening");
  if (!known(t.entry_opening))
    throw entry.error("entry_opening '" + t.entry_opening + "' is not one of the openings");
  const io::Json& sk = j.at("skeleton");
  if (!sk.is_object()) throw sk.error("skeleton must be an object {center, branches}");
  t.skeleton_center = detail::json_point2(sk.at("center"));
  const io::Json& branches = sk.at("branches");
  if (!branches.is_array()) throw branches.error("branches: expected an array");
  std::set<std::string> branch_names;
  for (const io::Json& b : branches.as_array()) {
    if (!b.is_object()) throw b.error("a branch must be an object {opening, points}");
    TemplateBranch<double> br;
    br.opening = detail::json_string(b, "opening");
    if (!known(br.opening))
      throw b.at("opening").error("branch refers to unknown opening '" + br.opening + "'");
    if (!branch_names.insert(br.opening).second)
      throw b.at("opening").error("second branch for opening '" + br.opening + "'");
    br.points = detail::json_points2(b.at("points"), 1);
    t.branches.push_back(br);
  }
  const std::string p = template_problem(t);
  if (!p.empty()) throw j.error(p);
  GarmentTemplate<Scalar> out = t.template cast<Scalar>();
  if constexpr (!std::is_same_v<Scalar, double>) {
    // Rounding to Scalar can make vertices coincide or the outline touch itself.
    const std::string q = template_problem(out);
    if (!q.empty())
      throw j.error("in " + std::string(sizeof(Scalar) == 4 ? "float" : "Scalar") +
                    " precision: " + q);
  }
  return out;
}

/// @brief Reads a template file. @throws io::IoError / io::JsonError naming the file, line and
/// problem.
template <class Scalar = double>
GarmentTemplate<Scalar> load_template(const std::string& path, const io::ReadLimits& limits = {}) {
  return template_from_json<Scalar>(io::read_json(path, limits));
}

/// @brief Reads the shipped template `<category>_<size>.json` from template_directory()
/// (or from `directory` when given).
template <class Scalar = double>
GarmentTemplate<Scalar> load_shipped_template(const std::string& category,
                                              const std::string& size = "child",
                                              const std::string& directory = {}) {
  const std::string dir = directory.empty() ? template_directory() : directory;
  return load_template<Scalar>(dir + "/" + template_file_name(category, size));
}

/// @brief A template as a JSON document of the current format version.
template <class Scalar>
io::Json template_to_json(const GarmentTemplate<Scalar>& t) {
  validate_template(t);
  io::Json j = io::Json::object();
  j.set("format", "abcm-garment-template");
  j.set("format_version", kTemplateFormatVersion);
  j.set("category", t.category);
  j.set("size", t.size);
  j.set("units", "m");
  io::Json outline = io::Json::array();
  for (Index i = 0; i < t.outline.cols(); ++i)
    outline.push_back(detail::point2_json(double(t.outline(0, i)), double(t.outline(1, i))));
  j.set("outline", outline);
  io::Json openings = io::Json::array();
  for (const auto& o : t.openings)
    openings.push_back(io::Json::object({{"name", o.name}, {"from", o.from}, {"to", o.to}}));
  j.set("openings", openings);
  j.set("entry_opening", t.entry_opening);
  io::Json branches = io::Json::array();
  for (const auto& b : t.branches) {
    io::Json pts = io::Json::array();
    for (Index i = 0; i < b.points.cols(); ++i)
      pts.push_back(detail::point2_json(double(b.points(0, i)), double(b.points(1, i))));
    branches.push_back(io::Json::object({{"opening", b.opening}, {"points", pts}}));
  }
  j.set("skeleton",
        io::Json::object({{"center", detail::point2_json(double(t.skeleton_center.x()),
                                                         double(t.skeleton_center.y()))},
                          {"branches", branches}}));
  return j;
}

}  // namespace abcm::sim
