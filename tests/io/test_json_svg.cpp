// SPDX-License-Identifier: BSD-3-Clause
// Tests of the text formats of abcm::io: JSON (parser, writer, positions, errors), the YAML
// subset, and SVG.
#include <abcm/io/json.hpp>
#include <abcm/io/svg.hpp>
#include <abcm/io/yaml.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "temp_path.hpp"

using abcm::io::IoError;
using abcm::io::Json;
using abcm::io::JsonError;
using abcm::io::parse_json;
using abcm::test::temp_path;

namespace {

// Parses text expecting a JsonError; returns it.
JsonError parse_error(const std::string& text, const std::string& source = "doc.json") {
  try {
    parse_json(text, source);
  } catch (const JsonError& e) {
    return e;
  }
  FAIL("no JsonError for: " << text);
  return JsonError("", 0, 0, "");
}

}  // namespace

TEST_CASE("json: values, insertion order, compact and pretty round trips", "[io][json]") {
  Json doc = Json::object({{"zeta", 1}, {"alpha", "x"}, {"mid", Json::array({1, 2.5, -3})}});
  doc["nested"]["flag"] = true;
  doc["nested"]["none"] = nullptr;
  doc["list"].push_back(Json::object({{"k", "v"}}));
  doc["list"].push_back(Json::array());
  doc.set("zeta", 7);  // replaces in place, keeps the position

  REQUIRE(doc.is_object());
  REQUIRE(doc.size() == 5);
  std::vector<std::string> keys;
  for (const auto& m : doc.as_object())
    keys.push_back(m.first);
  CHECK(keys == std::vector<std::string>{"zeta", "alpha", "mid", "nested", "list"});
  CHECK(doc.at("zeta").as_number() == 7.0);
  CHECK(doc.at("mid").at(1).as_number() == 2.5);
  CHECK(doc.at("nested").at("flag").as_bool());
  CHECK(doc.at("nested").at("none").is_null());

  const std::string compact = doc.dump();
  CHECK(compact ==
        "{\"zeta\":7,\"alpha\":\"x\",\"mid\":[1,2.5,-3],\"nested\":{\"flag\":true,\"none\":null},"
        "\"list\":[{\"k\":\"v\"},[]]}");
  const std::string pretty = doc.dump(2);
  CHECK(pretty.find("\n  \"mid\": [1, 2.5, -3],\n") != std::string::npos);
  CHECK(pretty.find("\n    \"flag\": true,\n") != std::string::npos);

  for (const std::string& text : {compact, pretty}) {
    const Json back = parse_json(text);
    CHECK(back == doc);
    std::vector<std::string> back_keys;
    for (const auto& m : back.as_object())
      back_keys.push_back(m.first);
    CHECK(back_keys == keys);
    CHECK(back.dump() == compact);
  }
  // Object equality ignores member order, array equality does not.
  CHECK(parse_json("{\"a\":1,\"b\":2}") == parse_json("{\"b\":2,\"a\":1}"));
  CHECK(parse_json("[1,2]") != parse_json("[2,1]"));
  CHECK(parse_json("{\"a\":1}") != parse_json("{\"a\":1,\"b\":2}"));
}

TEST_CASE("json: numbers round trip exactly and are written locale-free", "[io][json]") {
  const std::vector<double> values = {0.0,
                                      -0.0,
                                      0.1,
                                      1.0 / 3.0,
                                      -2.5e-300,
                                      6.02214076e23,
                                      9007199254740993.0,
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::denorm_min(),
                                      0.0005};
  for (const double v : values) {
    const std::string text = Json(v).dump();
    const double back = parse_json(text).as_number();
    CHECK(back == v);
    CHECK(std::signbit(back) == std::signbit(v));
  }
  CHECK(Json(3).dump() == "3");
  CHECK(Json(-12.0).dump() == "-12");
  CHECK(Json(0.5f).dump() == "0.5");
  CHECK(parse_json("1E2").as_number() == 100.0);
  CHECK(parse_json("-0.25e+1").as_number() == -2.5);
  CHECK(parse_json("1e-400").as_number() == 0.0);  // underflow is harmless
  CHECK(parse_json("42").as_int() == 42);
  CHECK_THROWS_WITH(parse_json("4.5", "n.json").as_int(),
                    Catch::Contains("n.json:1:1") && Catch::Contains("expected an integer"));
  CHECK_THROWS_AS(Json(std::nan("")).dump(), std::invalid_argument);
  CHECK_THROWS_AS(Json(std::numeric_limits<double>::infinity()).dump(), std::invalid_argument);
}

TEST_CASE("json: strings, escapes and UTF-8", "[io][json]") {
  CHECK(parse_json(R"("a\"b\\c\/d\b\f\n\r\t")").as_string() == "a\"b\\c/d\b\f\n\r\t");
  CHECK(parse_json(R"("\u00e9\u20AC")").as_string() == "\xc3\xa9\xe2\x82\xac");
  CHECK(parse_json(R"("\ud83d\ude00")").as_string() == "\xf0\x9f\x98\x80");
  CHECK(parse_json("\"\xc3\xa9\xf0\x9f\x98\x80\"").as_string() == "\xc3\xa9\xf0\x9f\x98\x80");
  const std::string tricky = std::string("tab\there \"q\" \\ nl\n ctl\x01 end \xc3\xa9");
  const std::string text = Json(tricky).dump();
  CHECK(text == "\"tab\\there \\\"q\\\" \\\\ nl\\n ctl\\u0001 end \xc3\xa9\"");
  CHECK(parse_json(text).as_string() == tricky);
  CHECK(parse_json("  \n\t [ ] \r\n").as_array().empty());
}

TEST_CASE("json: malformed documents give source, line, column and the problem", "[io][json]") {
  struct Case {
    std::string text;
    int line;
    int column;
    std::string problem;
  };
  const std::vector<Case> cases = {
      {"", 1, 1, "empty document"},
      {"   ", 1, 4, "empty document"},
      {"{", 1, 2, "expected a member name"},
      {"[1,]", 1, 4, "expected a JSON value"},
      {"[1 2]", 1, 4, "expected ',' or ']'"},
      {"{\"a\":1,}", 1, 8, "expected a member name"},
      {"{\"a\" 1}", 1, 6, "expected ':'"},
      {"{\"a\":1 \"b\":2}", 1, 8, "expected ',' or '}'"},
      {"{'a':1}", 1, 2, "double quotes"},
      {"01", 1, 2, "leading zero"},
      {"1.", 1, 3, "after '.'"},
      {"-", 1, 2, "expected a digit"},
      {"1e", 1, 3, "exponent"},
      {"1e999", 1, 1, "out of range"},
      {"tru", 1, 1, "expected a JSON value"},
      {"nul", 1, 1, "expected a JSON value"},
      {"[1] x", 1, 5, "after the JSON value"},
      {"\"abc", 1, 5, "unterminated string"},
      {"\"a\\x\"", 1, 3, "invalid escape sequence '\\x'"},
      {"\"\\u12G4\"", 1, 6, "invalid hex digit"},
      {"\"\\ud800\"", 1, 8, "unpaired high surrogate"},
      {"\"\\udc00\"", 1, 8, "unpaired low surrogate"},
      {"\"a\nb\"", 1, 3, "control character"},
      {"\"\xff\"", 1, 2, "invalid UTF-8"},
      {"\"\xc3\"", 1, 2, "invalid UTF-8"},
      {"\"\xed\xa0\x80\"", 1, 2, "invalid UTF-8"},  // encoded surrogate
      {"{\"k\":1,\"k\":2}", 1, 8, "duplicate key \"k\""},
      {"{\n  \"a\": [1, 2,\n   x]\n}", 3, 4, "expected a JSON value"},
      {"[\r\n\r\n  }", 3, 3, "expected a JSON value"},
      {std::string(600, '['), 1, 513, "nesting deeper than 512"},
  };
  for (const Case& c : cases) {
    INFO("document: " << c.text);
    const JsonError e = parse_error(c.text);
    CHECK(e.source() == "doc.json");
    CHECK(e.line() == c.line);
    CHECK(e.column() == c.column);
    CHECK_THAT(e.problem(), Catch::Contains(c.problem));
    CHECK_THAT(std::string(e.what()),
               Catch::StartsWith("abcm::io: doc.json:" + std::to_string(c.line) + ":" +
                                 std::to_string(c.column) + ": "));
  }
  // A NUL byte inside the text is data, not the end.
  const std::string with_nul("[1]\0", 4);
  CHECK_THROWS_AS(parse_json(with_nul), JsonError);
}

TEST_CASE("json: values remember where they are, for semantic errors", "[io][json]") {
  const Json doc = parse_json("{\n  \"width\": -3,\n  \"name\": \"pants\"\n}", "pants.json");
  const Json& width = doc.at("width");
  CHECK(width.source() == "pants.json");
  CHECK(width.line() == 2);
  CHECK(width.column() == 12);
  CHECK_THROWS_WITH(throw width.error("negative width"),
                    "abcm::io: pants.json:2:12: negative width");
  CHECK_THROWS_WITH(doc.at("name").as_number(),
                    "abcm::io: pants.json:3:11: expected a number, got a string");
  CHECK_THROWS_WITH(doc.at("height"), "abcm::io: pants.json:1:1: missing key \"height\"");
  CHECK_THROWS_WITH(doc.at("name").at(0), Catch::Contains("expected an array, got a string"));
  CHECK_THROWS_WITH(parse_json("[1]", "a.json").at(3), Catch::Contains("index 3 out of range"));
  CHECK(doc.find("nope") == nullptr);
  CHECK(doc.contains("name"));
  CHECK_FALSE(doc.at("name").contains("x"));
  // Constructed values have no position and say so.
  CHECK_THROWS_WITH(Json(1).as_string(), "abcm::io: <json>: expected a string, got a number");
  Json s("text");
  CHECK_THROWS_AS(s["key"], JsonError);
  CHECK_THROWS_AS(s.push_back(1), JsonError);
}

TEMPLATE_TEST_CASE("json: matrices as arrays of rows", "[io][json]", float, double) {
  Eigen::Matrix<TestType, 3, Eigen::Dynamic> loop(3, 4);
  loop << TestType(0.1), TestType(0.2), TestType(0.3), TestType(0.4),  //
      TestType(-1), TestType(-2), TestType(-3), TestType(-4),          //
      TestType(1e-3), TestType(2e-3), TestType(3e-3), TestType(4e-3);
  const Json j = abcm::io::matrix_to_json(loop);
  REQUIRE(j.size() == 3);
  CHECK(j.at(1).at(2).as_number() == double(TestType(-3)));
  const auto back = abcm::io::json_to_matrix<TestType>(parse_json(j.dump(2)), 3, -1);
  CHECK(back == loop);
  const Eigen::Matrix<TestType, 3, 1> v(TestType(1), TestType(2), TestType(3));
  CHECK(abcm::io::matrix_to_json(v).dump() == "[1,2,3]");
  CHECK(abcm::io::json_to_matrix<TestType>(abcm::io::matrix_to_json(v), 3, 1) == v);
  // A dynamic 3 x N matrix stays an array of rows for N = 1 and N = 0.
  const Eigen::Matrix<TestType, 3, Eigen::Dynamic> one = loop.leftCols(1);
  CHECK(abcm::io::matrix_to_json(one).dump() ==
        "[[" + Json(double(one(0, 0))).dump() + "],[-1],[" + Json(double(one(2, 0))).dump() + "]]");
  CHECK(abcm::io::json_to_matrix<TestType>(abcm::io::matrix_to_json(one), 3, 1) == one);
  const Eigen::Matrix<TestType, 3, Eigen::Dynamic> none(3, 0);
  CHECK(abcm::io::matrix_to_json(none).dump() == "[[],[],[]]");
  CHECK(abcm::io::json_to_matrix<TestType>(parse_json("[[],[],[]]"), 3, 0).cols() == 0);

  CHECK_THROWS_WITH(abcm::io::json_to_matrix<TestType>(parse_json("[[1,2],[3]]", "m.json")),
                    Catch::Contains("m.json:1:8") && Catch::Contains("row 1 has 1 entries"));
  CHECK_THROWS_WITH(abcm::io::json_to_matrix<TestType>(parse_json("[[1,2],[3,4]]", "m.json"), 3),
                    Catch::Contains("expected a 3 x N matrix, got 2 x 2"));
  CHECK_THROWS_WITH(abcm::io::json_to_matrix<TestType>(parse_json("[[1,\"a\"]]", "m.json")),
                    Catch::Contains("expected a number, got a string"));
}

TEST_CASE("json: files", "[io][json]") {
  const std::string path = temp_path("doc.json");
  Json doc;
  doc["camera"]["fx"] = 525.0;
  doc["camera"]["size"] = Json::array({640, 480});
  abcm::io::write_json(path, doc);
  const Json back = abcm::io::read_json(path);
  CHECK(back == doc);
  CHECK(back.at("camera").at("fx").source() == path);
  std::remove(path.c_str());
  CHECK_THROWS_WITH(abcm::io::read_json(path),
                    Catch::Contains(path) && Catch::Contains("cannot open"));
  CHECK_THROWS_AS(abcm::io::write_json("/nonexistent-dir/x.json", doc), IoError);
}

// ===========================================================================
// SVG
// ===========================================================================
namespace {

// A small XML well-formedness check: balanced tags, quoted attributes, only the five
// predefined entities, no raw '<' or '&' in text. Returns "" or the problem.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> open;
  std::size_t i = 0;
  if (s.rfind("<?xml", 0) == 0) i = s.find("?>") + 2;
  while (i < s.size()) {
    if (s[i] == '&') {
      bool ok = false;
      for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
        ok = ok || s.compare(i, std::strlen(e), e) == 0;
      if (!ok) return "bad entity at " + std::to_string(i);
      ++i;
      continue;
    }
    if (s[i] != '<') {
      ++i;
      continue;
    }
    const std::size_t end = s.find('>', i);
    if (end == std::string::npos) return "unterminated tag";
    std::string tag = s.substr(i + 1, end - i - 1);
    i = end + 1;
    // Attribute values must be quoted and free of '<'.
    int quotes = 0;
    for (const char c : tag) {
      if (c == '"') ++quotes;
      if (c == '<') return "'<' inside a tag";
    }
    if (quotes % 2 != 0) return "unbalanced quotes in <" + tag + ">";
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) return "mismatched </" + name + ">";
      open.pop_back();
    } else if (!tag.empty() && tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find(' ')));
    }
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1))
    ++n;
  return n;
}

std::vector<std::uint8_t> base64_decode(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : s) {
    int v;
    if (c >= 'A' && c <= 'Z') {
      v = c - 'A';
    } else if (c >= 'a' && c <= 'z') {
      v = c - 'a' + 26;
    } else if (c >= '0' && c <= '9') {
      v = c - '0' + 52;
    } else if (c == '+') {
      v = 62;
    } else if (c == '/') {
      v = 63;
    } else {
      break;  // '=' padding
    }
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(std::uint8_t(acc >> bits));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("svg: shapes, escaping, gaps and embedded images", "[io][svg]") {
  abcm::io::Svg svg(200, 100, "white");
  abcm::io::SvgStyle red;
  red.stroke = "red";
  red.stroke_width = 2.5;
  red.dash = "4 2";
  Eigen::Matrix2Xd pts(2, 5);
  pts << 0, 10, std::nan(""), 30, 40,  //
      0, 5.5, 1, 7, 1e-12;
  svg.polyline(pts, red);
  Eigen::Matrix2Xf tri(2, 3);
  tri << 1, 2, 3, 4, 5, 6;
  abcm::io::SvgStyle filled;
  filled.fill = "#00ff00";
  filled.opacity = 0.5;
  svg.polygon(tri, filled);
  svg.circle(50, 50, 3);
  svg.line(0, 0, 200, 100);
  svg.text(10, 20, "a < b & \"c\" > 'd'");
  abcm::io::Image8 img(3, 2, 3);
  for (std::size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = std::uint8_t(40 * i);
  svg.image(0, 0, 30, 20, img);
  const std::string s = svg.str();

  CHECK(xml_problem(s).empty());
  INFO(s);
  CHECK_THAT(s, Catch::StartsWith("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns="));
  CHECK(s.find("width=\"200\" height=\"100\" viewBox=\"0 0 200 100\"") != std::string::npos);
  // The NaN splits the polyline in two; tiny values are written as 0.
  CHECK(count(s, "<polyline") == 2);
  CHECK(s.find("points=\"0,0 10,5.5\"") != std::string::npos);
  CHECK(s.find("points=\"30,7 40,0\"") != std::string::npos);
  CHECK(s.find("stroke=\"red\" stroke-width=\"2.5\"") != std::string::npos);
  CHECK(s.find("stroke-dasharray=\"4 2\"") != std::string::npos);
  CHECK(s.find("<polygon points=\"1,4 2,5 3,6\"") != std::string::npos);
  CHECK(s.find("opacity=\"0.5\"") != std::string::npos);
  CHECK(s.find("<circle cx=\"50\" cy=\"50\" r=\"3\"") != std::string::npos);
  CHECK(s.find(">a &lt; b &amp; &quot;c&quot; &gt; &apos;d&apos;</text>") != std::string::npos);
  // The embedded PNG decodes to the same pixels.
  const std::string marker = "data:image/png;base64,";
  const std::size_t at = s.find(marker);
  REQUIRE(at != std::string::npos);
  const std::vector<std::uint8_t> png =
      base64_decode(s.substr(at + marker.size(), s.find('"', at) - at - marker.size()));
  const abcm::io::Image8 back = abcm::io::decode_png8(png.data(), png.size(), "embedded");
  CHECK(back.data == img.data);

  CHECK_THROWS_AS(svg.circle(0, 0, -1), std::invalid_argument);
  CHECK_THROWS_AS(svg.line(0, std::nan(""), 1, 1), std::invalid_argument);
  Eigen::Matrix2Xd bad(2, 2);
  bad << 0, std::nan(""), 0, 0;
  CHECK_THROWS_AS(svg.polygon(bad), std::invalid_argument);
  CHECK_THROWS_AS(svg.polyline(Eigen::Matrix3Xd(3, 2)), std::invalid_argument);
  CHECK_THROWS_AS(abcm::io::Svg(0, 10), std::invalid_argument);

  const std::string path = temp_path("shapes.svg");
  svg.save(path);
  const std::vector<std::uint8_t> saved = abcm::io::detail::read_file_bytes(path);
  CHECK(std::string(saved.begin(), saved.end()) == s);
  std::remove(path.c_str());
  CHECK_THROWS_AS(svg.save("/nonexistent/x.svg"), IoError);
}

TEST_CASE("svg: line plots with nice ticks, gaps, reference lines and a legend", "[io][svg]") {
  abcm::io::PlotSeries a;
  a.label = "S <waist>";
  for (int i = 0; i < 10; ++i) {
    a.x.push_back(i);
    a.y.push_back(0.13 + 0.74 * i / 9.0);
  }
  abcm::io::PlotSeries b;
  b.label = "gap";
  b.x = {0, 1, 2, 3};
  b.y = {0.5, std::nan(""), 0.6, 0.7};
  b.markers = true;
  abcm::io::PlotOptions opt;
  opt.title = "opening size";
  opt.x_label = "frame";
  opt.y_label = "S";
  opt.y_lines = {0.5};

  const abcm::io::PlotFrame f = abcm::io::plot_frame({a, b}, opt);
  CHECK(f.x_ticks == std::vector<double>{0, 2, 4, 6, 8, 10});
  REQUIRE(f.y_ticks.size() == 6);
  CHECK(f.y_ticks.front() == 0.0);
  CHECK(f.y_ticks.back() == Approx(1.0));
  CHECK(f.y_ticks[1] == Approx(0.2));
  CHECK(f.px(f.x0) == f.left);
  CHECK(f.px(f.x1) == f.right);
  CHECK(f.py(f.y0) == f.bottom);
  CHECK(f.py(f.y1) == Approx(f.top));
  CHECK(f.py(0.9) < f.py(0.1));  // up is up

  const std::string s = abcm::io::line_plot({a, b}, opt).str();
  CHECK(xml_problem(s).empty());
  // Series a: one polyline starting at its first sample; b: two pieces around the NaN.
  const std::string first =
      abcm::io::detail::svg_number(f.px(0)) + "," + abcm::io::detail::svg_number(f.py(0.13));
  CHECK(s.find("points=\"" + first + " ") != std::string::npos);
  CHECK(count(s, "<polyline") == 2);  // b's first piece has a single point: no polyline
  CHECK(count(s, "<circle") == 3);    // b's markers at its finite samples
  CHECK(s.find(">S &lt;waist&gt;</text>") != std::string::npos);
  CHECK(s.find(">opening size</text>") != std::string::npos);
  CHECK(s.find("rotate(-90") != std::string::npos);
  CHECK(s.find(">0.4</text>") != std::string::npos);  // a y tick label
  const std::string ref_y = abcm::io::detail::svg_number(f.py(0.5));
  CHECK(s.find("y1=\"" + ref_y + "\" x2=\"" + abcm::io::detail::svg_number(f.right) + "\" y2=\"" +
               ref_y + "\" stroke=\"#555555\"") != std::string::npos);

  // Degenerate data still gives a valid picture; inconsistent series are rejected.
  abcm::io::PlotSeries flat;
  flat.x = {1, 1};
  flat.y = {2, 2};
  CHECK(xml_problem(abcm::io::line_plot({flat}).str()).empty());
  CHECK(xml_problem(abcm::io::line_plot({}).str()).empty());
  abcm::io::PlotSeries odd;
  odd.x = {1, 2};
  odd.y = {1};
  CHECK_THROWS_AS(abcm::io::line_plot({odd}), std::invalid_argument);
}

// ===========================================================================
// YAML subset
// ===========================================================================
TEST_CASE("yaml: the annotation subset parses into Json", "[io][yaml]") {
  const std::string doc =
      "---\n"
      "# a comment\n"
      "path_c: cloC00023.png   # trailing comment\n"
      "type: pants\n"
      "count: 7\n"
      "ratio: -0.25e1\n"
      "flags: [true, False, ~, null, 'it''s', \"a\\tb # not a comment\"]\n"
      "empty:\n"
      "moves: []\n"
      "node_names:\n"
      "- [left-leg-outer]\n"
      "-   [crotch]\n"
      "poly_c:\n"
      "  - [788.92, 65.95]\n"
      "  - [1.5e2, -3]\n"
      "nested:\n"
      "  inner:\n"
      "    deep: 1\n"
      "  list:\n"
      "    - name: waist\n"
      "      size: 0.5\n"
      "    - name: leg\n"
      "      points: {u: 1, v: [2, 3]}\n"
      "    -\n"
      "      - 1\n"
      "      - 2\n"
      "    - - 3\n"
      "      - 4\n"
      "\"quoted key\": 'x: y'\n"
      "url: http://example.org/a#b\n"
      "version: 1.2.3\n"
      "...\n"
      "ignored: after the end\n";
  const Json y = abcm::io::parse_yaml(doc, "ann.yaml");
  CHECK(y.at("path_c").as_string() == "cloC00023.png");
  CHECK(y.at("type").as_string() == "pants");
  CHECK(y.at("count").as_int() == 7);
  CHECK(y.at("ratio").as_number() == -2.5);
  const Json& f = y.at("flags");
  REQUIRE(f.size() == 6);
  CHECK(f.at(0).as_bool());
  CHECK_FALSE(f.at(1).as_bool());
  CHECK(f.at(2).is_null());
  CHECK(f.at(3).is_null());
  CHECK(f.at(4).as_string() == "it's");
  CHECK(f.at(5).as_string() == "a\tb # not a comment");
  CHECK(y.at("empty").is_null());
  CHECK(y.at("moves").is_array());
  CHECK(y.at("moves").size() == 0);
  REQUIRE(y.at("node_names").size() == 2);
  CHECK(y.at("node_names").at(1).at(0).as_string() == "crotch");
  const auto poly = abcm::io::json_to_matrix<double>(y.at("poly_c"), 2, 2);
  CHECK(poly(0, 0) == 788.92);
  CHECK(poly(1, 0) == 150.0);
  CHECK(poly(1, 1) == -3.0);
  CHECK(y.at("nested").at("inner").at("deep").as_int() == 1);
  const Json& list = y.at("nested").at("list");
  REQUIRE(list.size() == 4);
  CHECK(list.at(0).at("name").as_string() == "waist");
  CHECK(list.at(0).at("size").as_number() == 0.5);
  CHECK(list.at(1).at("points").at("v").at(1).as_number() == 3.0);
  CHECK(list.at(2).at(1).as_number() == 2.0);
  CHECK(list.at(3).at(0).as_number() == 3.0);
  CHECK(list.at(3).at(1).as_number() == 4.0);
  CHECK(y.at("quoted key").as_string() == "x: y");
  CHECK(y.at("url").as_string() == "http://example.org/a#b");
  CHECK(y.at("version").as_string() == "1.2.3");
  CHECK_FALSE(y.contains("ignored"));
  // Keys keep the document order; values know where they are.
  CHECK(y.as_object().front().first == "path_c");
  CHECK(y.at("type").line() == 4);
  CHECK(y.at("type").column() == 7);
  CHECK_THROWS_WITH(y.at("type").as_number(),
                    "abcm::io: ann.yaml:4:7: expected a number, got a string");
  CHECK(abcm::io::parse_yaml("").is_null());
  CHECK(abcm::io::parse_yaml("# only a comment\n\n").is_null());
  CHECK(abcm::io::parse_yaml("- 1\n- x\n").at(1).as_string() == "x");
}

TEST_CASE("yaml: the real CloPeMa annotation", "[io][yaml][data]") {
  const char* env = std::getenv("ABCM_DATA_DIR");
  const std::string path =
      std::string(env && *env ? env : ABCM_TEST_DATA_DIR) + "/clopema/cloA00023.yaml";
  if (!std::filesystem::exists(path)) {
    WARN(path << " is absent: skipping");
    return;
  }
  const Json a = abcm::io::read_yaml(path);
  CHECK(a.at("type").as_string() == "pants");
  CHECK(a.at("shape").as_string() == "flat");
  CHECK(a.at("path_c").as_string() == "cloC00023.png");
  const Json& names = a.at("node_names");
  REQUIRE(names.size() == 7);
  CHECK(names.at(0).at(0).as_string() == "left-leg-outer");
  CHECK(names.at(6).at(0).as_string() == "top-left");
  const auto poly = abcm::io::json_to_matrix<double>(a.at("poly_c"), 7, 2);
  // Landmarks lie inside the 1280 x 1024 colour image.
  CHECK(poly.col(0).minCoeff() > 0.0);
  CHECK(poly.col(0).maxCoeff() < 1280.0);
  CHECK(poly.col(1).minCoeff() > 0.0);
  CHECK(poly.col(1).maxCoeff() < 1024.0);
  CHECK(a.at("moves").size() == 0);
}

TEST_CASE("yaml: unsupported or malformed documents give line, column and problem", "[io][yaml]") {
  struct Case {
    std::string text;
    int line, column;
    std::string problem;
  };
  const std::vector<Case> cases = {
      {"a: 1\n\tb: 2\n", 2, 1, "tab in indentation"},
      {"a: 1\n  b: 2\n", 2, 3, "multi-line plain scalars are not supported"},
      {"a:\n    b: 1\n  c: 2\n", 3, 3, "unexpected indentation"},
      {"a: 1\nb\n", 2, 1, "expected 'key: value'"},
      {"a: 1\na: 2\n", 2, 1, "duplicate key \"a\""},
      {"a: &x 1\n", 1, 4, "anchors and aliases are not supported"},
      {"a: *x\n", 1, 4, "anchors and aliases"},
      {"a: !!str 1\n", 1, 4, "tags are not supported"},
      {"a: |\n  text\n", 1, 4, "block scalars"},
      {"a: [1, 2\n", 1, 4, "unterminated flow sequence"},
      {"a: {b 1}\n", 1, 8, "expected ':' in a flow mapping"},
      {"a: [1, [2}\n", 1, 10, "expected ',' or ']'"},
      {"a: [1] x\n", 1, 8, "unexpected text after the value"},
      {"a: 'open\n", 1, 9, "unterminated quoted string"},
      {"a: \"\\q\"\n", 1, 5, "unsupported escape '\\q'"},
      {"- 1\nb: 2\n", 2, 1, "expected a sequence item"},
      {"a: 1\n- 2\n", 2, 1, "a sequence item where a mapping key was expected"},
      {"---\na: 1\n---\nb: 2\n", 3, 1, "several YAML documents"},
      {"%YAML 1.2\n---\na: 1\n", 1, 1, "directives are not supported"},
      {"a: 1\x01\n", 1, 1, "control character"},
  };
  for (const Case& c : cases) {
    INFO("document: " << c.text);
    try {
      abcm::io::parse_yaml(c.text, "bad.yaml");
      FAIL("no error");
    } catch (const JsonError& e) {
      CHECK(e.line() == c.line);
      CHECK(e.column() == c.column);
      CHECK_THAT(e.problem(), Catch::Contains(c.problem));
      CHECK_THAT(std::string(e.what()), Catch::StartsWith("abcm::io: bad.yaml:"));
    }
  }
  CHECK_THROWS_WITH(abcm::io::read_yaml("/nonexistent/a.yaml"), Catch::Contains("cannot open"));
}
