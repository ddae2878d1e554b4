#pragma once
/// \file io/options_doc.hpp
/// The docs' option table of a declared options struct (common/options.hpp), generated from
/// its `fields` and its default-constructed values: one Markdown row per key with the default,
/// what is allowed, the unit and the doc line. docs/options.md is made of these tables, and a
/// test fails when the file and the declarations disagree.

#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "wristlab/common/options.hpp"

namespace wristlab {

/// One documented key.
struct OptionRow {
  std::string key;      ///< dotted below the table, e.g. "simulator.method"
  std::string value;    ///< the default, in TOML spelling
  std::string allowed;  ///< "[0.01, 10]", "`grid`, `zip`", "true, false", "file", "text"
  std::string unit;
  std::string doc;
};

/// The shortest decimal text of a number that reads back as the same double.
std::string option_number_text(double x);
/// "[min, max]".
std::string range_text(Range range);

/// Collects the rows of a struct's fields (the visitor of common/options.hpp). The text is
/// made out of line (option_doc.cpp): the templates only gather the pieces.
class OptionDocWriter {
 public:
  explicit OptionDocWriter(std::vector<OptionRow>& rows, std::string prefix = "")
      : rows_(rows), prefix_(std::move(prefix)) {}

  void operator()(std::string_view key, bool& value, std::string_view doc) {
    add(key, {value ? "true" : "false"}, Kind::kBool, {}, Range{}, "", doc);
  }
  template <class N>
    requires(std::is_arithmetic_v<N> && !std::is_same_v<N, bool>)
  void operator()(std::string_view key, N& value, Range range, std::string_view unit, std::string_view doc) {
    add(key, {number(value)}, Kind::kNumber, {}, range, unit, doc);
  }
  template <class N>
  void operator()(std::string_view key, std::vector<N>& value, Range range, std::string_view unit,
                  std::string_view doc) {
    std::vector<std::string> values;
    for (N v : value) values.push_back(number(v));
    add(key, values, Kind::kNumberList, {}, range, unit, doc);
  }
  template <SpelledEnum E>
  void operator()(std::string_view key, E& value, std::string_view doc) {
    add(key, {std::string(spelling(value))}, Kind::kWord, names<E>(), Range{}, "", doc);
  }
  void operator()(std::string_view key, std::string& value, std::string_view doc) {
    add(key, {value}, Kind::kText, {}, Range{}, "", doc);
  }
  template <class W>
    requires(std::is_same_v<W, std::string> || SpelledEnum<W>)
  void operator()(std::string_view key, std::vector<W>& value, std::string_view doc) {
    std::vector<std::string> values;
    for (const W& w : value) {
      if constexpr (SpelledEnum<W>) values.emplace_back(spelling(w));
      else values.push_back(w);
    }
    if constexpr (SpelledEnum<W>) add(key, values, Kind::kWordList, names<W>(), Range{}, "", doc);
    else add(key, values, Kind::kTextList, {}, Range{}, "", doc);
  }
  template <DeclaresOptions S>
  void operator()(std::string_view key, S& value, std::string_view /*doc*/) {
    OptionDocWriter sub(rows_, sub_prefix(key));
    value.fields(sub);
  }
  void path(std::string_view key, std::string& value, std::string_view doc) {
    add(key, {value}, Kind::kPath, {}, Range{}, "", doc);
  }

 private:
  enum class Kind { kBool, kNumber, kNumberList, kWord, kWordList, kText, kTextList, kPath };
  template <class N>
  static std::string number(N v) {
    if constexpr (std::is_floating_point_v<N>) return option_number_text(static_cast<double>(v));
    else return std::to_string(v);
  }
  template <class E>
  static std::vector<std::string> names() {
    std::vector<std::string> out;
    for (const auto& s : option_spellings(E{})) out.emplace_back(s.name);
    return out;
  }
  void add(std::string_view key, const std::vector<std::string>& values, Kind kind,
           const std::vector<std::string>& words, Range range, std::string_view unit, std::string_view doc);
  std::string sub_prefix(std::string_view key) const;
  std::vector<OptionRow>& rows_;
  std::string prefix_;
};

/// The rows of a struct with the values of `defaults`.
template <DeclaresOptions T>
std::vector<OptionRow> option_rows(const T& defaults) {
  std::vector<OptionRow> rows;
  OptionDocWriter writer(rows);
  // The writer only reads the members; `fields` is one function for reading and writing.
  const_cast<T&>(defaults).fields(writer);
  return rows;
}

/// The rows of `T`'s own defaults.
template <DeclaresOptions T>
std::vector<OptionRow> option_rows() {
  static const T defaults;
  return option_rows(defaults);
}

/// A Markdown table of rows: | key | default | allowed | unit | meaning |.
std::string options_markdown(const std::vector<OptionRow>& rows);

}  // namespace wristlab
