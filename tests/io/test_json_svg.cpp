// SPDX-License-Identifier: BSD-3-Clause
// Tests of the text formats of abcm::io: JSON (parser, writer, positions, errors).
#include <abcm/io/json.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

using abcm::io::IoError;
using abcm::io::Json;
using abcm::io::JsonError;
using abcm::io::parse_json;

namespace {

std::string temp_path(const std::string& name) {
  static const std::string tag = std::to_string(std::random_device{}());
  return (std::filesystem::temp_directory_path() / ("abcm_io_test_" + tag + "_" + name)).string();
}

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
