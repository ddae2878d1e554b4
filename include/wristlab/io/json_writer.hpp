#pragma once
/// \file io/json_writer.hpp
/// JSON written as it goes into a string, for outputs too large to build as a tree first (a
/// study's summary.json holds every target of every sweep point). The text is laid out exactly as
/// nlohmann::json::dump(indent) lays out the same tree, numbers included (its shortest
/// round-trip digits, `null` for a number that is not finite): an object's keys appear in the
/// order they are written, so write them sorted to match a dump of nlohmann's (std::map)
/// objects. A tree built with nlohmann can be written into the stream (value(const json&)).

#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>
#include <nlohmann/json.hpp>

namespace wristlab {

class JsonWriter {
 public:
  /// Appends to `out`; `indent` spaces per level (nlohmann's dump(indent), >= 0).
  explicit JsonWriter(std::string& out, int indent = 1);

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  /// The key of the next value, inside an object.
  JsonWriter& key(std::string_view k);

  /// A number; `null` when it is not finite (as nlohmann dumps NaN and infinities).
  JsonWriter& value(double v);
  template <std::integral T>
    requires(!std::same_as<T, bool>)
  JsonWriter& value(T v) {
    if constexpr (std::is_signed_v<T>) return integer(static_cast<long long>(v));
    else return unsigned_integer(static_cast<unsigned long long>(v));
  }
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  /// A tree, laid out as its dump(indent) at this depth.
  JsonWriter& value(const nlohmann::json& j);
  JsonWriter& null();

  /// key(k).value(v).
  template <class T>
  JsonWriter& field(std::string_view k, const T& v) {
    key(k);
    return value(v);
  }

 private:
  JsonWriter& integer(long long v);
  JsonWriter& unsigned_integer(unsigned long long v);
  // The separator, new line and indentation before a value (or a key) in the open container.
  void element();
  void newline(std::size_t depth);
  // A string in quotes, escaped as nlohmann escapes it.
  void quoted(std::string_view s);

  struct Level {
    bool object = false;
    std::size_t count = 0;  // elements written so far
  };
  std::string& out_;
  std::size_t indent_;
  std::vector<Level> stack_;
  bool after_key_ = false;
};

}  // namespace wristlab
