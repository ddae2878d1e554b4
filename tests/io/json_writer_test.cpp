// The streaming JSON writer against nlohmann's dump of the same tree, byte for byte: the two
// formulations of one text must agree exactly (summary.json's content depends on it).
#include "wristlab/io/json_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

namespace wristlab {
namespace {

using nlohmann::json;

// Writes a tree value by value with the writer (objects in nlohmann's key order), never through
// value(const json&), so that the comparison with dump() tests the writer's own layout.
void stream(JsonWriter& w, const json& j) {
  switch (j.type()) {
    case json::value_t::object:
      w.begin_object();
      for (const auto& [k, v] : j.items()) {
        w.key(k);
        stream(w, v);
      }
      w.end_object();
      break;
    case json::value_t::array:
      w.begin_array();
      for (const json& v : j) stream(w, v);
      w.end_array();
      break;
    case json::value_t::string: w.value(j.get_ref<const std::string&>()); break;
    case json::value_t::boolean: w.value(j.get<bool>()); break;
    case json::value_t::number_integer: w.value(j.get<std::int64_t>()); break;
    case json::value_t::number_unsigned: w.value(j.get<std::uint64_t>()); break;
    case json::value_t::number_float: w.value(j.get<double>()); break;
    default: w.null(); break;
  }
}

std::string streamed(const json& j, int indent) {
  std::string out;
  JsonWriter w(out, indent);
  stream(w, j);
  return out;
}

// Doubles of every kind: random bit patterns (all exponents, subnormals), integral values,
// signed zeros, the extremes, and numbers near the switch between fixed and exponent notation.
std::vector<double> test_doubles() {
  std::vector<double> v = {0.0, -0.0, 1.0, -1.0, 0.1, 1e-5, 1e-4, 123456789012345.0, 1e15, 1e16, 1e17,
                           5e-324, std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                           1.0 / 3.0, 2.5e-7, 72.0, 180.0 / 3.14159};
  std::mt19937_64 rng(14);
  while (v.size() < 3000) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) v.push_back(d);
  }
  std::uniform_real_distribution<double> deg(-360.0, 360.0);
  for (int i = 0; i < 1000; ++i) v.push_back(deg(rng));
  return v;
}

TEST(JsonWriter, LayoutAndNumbersAreThoseOfNlohmannsDump) {
  json j;
  j["numbers"] = test_doubles();
  j["integers"] = {0, -1, 42, std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()};
  j["unsigned"] = std::numeric_limits<std::uint64_t>::max();
  j["empty_object"] = json::object();
  j["empty_array"] = json::array();
  j["flags"] = {true, false, nullptr};
  j["strings"] = {"", "plain", "quote \" and backslash \\", "line\nbreak\ttab\r\b\f", std::string("nul\0x", 5),
                  "\x01\x1f\x7f", "UTF-8: \xc3\xa9 \xe2\x86\x92"};
  j["nested"] = {{"a", {{"b", json::array({json::object(), json::array({1, 2}), {{"c", 3.5}}})}}}, {"z", "last"}};
  for (int indent : {0, 1, 2, 4}) EXPECT_EQ(streamed(j, indent), j.dump(indent)) << "indent " << indent;
  // Scalars and empty containers at the top level.
  for (const json& v : {json(1.5), json("s"), json(nullptr), json::array(), json::object()})
    EXPECT_EQ(streamed(v, 1), v.dump(1));
}

TEST(JsonWriter, NumbersThatAreNotFiniteAreNull) {
  const json j = {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  EXPECT_EQ(streamed(j, 1), "[\n null,\n null,\n null\n]");
  EXPECT_EQ(j.dump(1), "[\n null,\n null,\n null\n]");  // nlohmann writes the same
}

TEST(JsonWriter, TreesWrittenIntoTheStreamAreIndentedToTheirDepth) {
  const json inner = {{"k", {1, 2}}, {"s", "a\nb"}};  // an escaped line break must stay escaped
  const json whole = {{"outer", {inner, inner}}};
  std::string out;
  JsonWriter w(out, 2);
  w.begin_object().key("outer").begin_array().value(inner);
  w.value(inner).end_array().end_object();
  EXPECT_EQ(out, whole.dump(2));
}

TEST(JsonWriter, InvalidUtf8IsRefusedAsNlohmannRefusesIt) {
  std::string out;
  JsonWriter w(out, 1);
  EXPECT_THROW(w.value(std::string("\xff\xfe")), json::type_error);
}

TEST(JsonWriter, MisuseIsALogicError) {
  std::string out;
  JsonWriter w(out, 1);
  w.begin_object();
  EXPECT_THROW(w.value(1.0), std::logic_error);  // no key
  EXPECT_THROW(w.end_array(), std::logic_error);
  w.key("a");
  EXPECT_THROW(w.key("b"), std::logic_error);  // a key after a key
  EXPECT_THROW(w.end_object(), std::logic_error);
  w.value(1.0).end_object();
  EXPECT_EQ(out, "{\n \"a\": 1.0\n}");
}

}  // namespace
}  // namespace wristlab
