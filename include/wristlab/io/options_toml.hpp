#pragma once
/// \file io/options_toml.hpp
/// The strict reader and the resolved writer of a declared options struct
/// (common/options.hpp), both derived from its `fields` alone. The reader refuses unknown keys,
/// wrong types, out-of-range values and misspelt enum words with file:line:column and the full
/// key path, then runs the struct's `validate()`; the writer gives every field with its value,
/// defaults included, so that reading the written table gives the same struct.

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>
#include <toml++/toml.h>

#include "wristlab/common/error.hpp"
#include "wristlab/common/options.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"

namespace wristlab {

/// An integer or floating-point option type (bool is not a number here).
template <class T>
concept OptionNumber = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;

/// "'monte-carlo' is not one of grid, zip, monte_carlo or files (spelled 'monte_carlo')".
std::string enum_refusal(std::string_view given, const std::vector<std::string_view>& names);

/// Runs the struct's cross-field rules, `options.validate()` or `validate(options)`, when it has
/// them; a problem becomes an InputError at the table: "file:line:col: [fit] ...".
template <class T>
void check_options(const T& options, const TomlOptions& table) {
  std::string problem;
  if constexpr (requires { { options.validate() } -> std::convertible_to<std::string>; })
    problem = options.validate();
  else if constexpr (requires { { validate(options) } -> std::convertible_to<std::string>; })
    problem = validate(options);
  if (!problem.empty())
    throw InputError(table.location() + ": " + (table.key_path().empty() ? "" : "[" + table.key_path() + "] ") +
                     problem);
}

/// Reads the fields of a struct from one table (the visitor of common/options.hpp).
class OptionReader {
 public:
  /// `base_dir`: the folder paths are relative to (the config's).
  OptionReader(TomlOptions& table, std::string base_dir) : t_(table), base_dir_(std::move(base_dir)) {}

  void operator()(std::string_view key, bool& value, std::string_view /*doc*/) {
    value = t_.boolean(std::string(key), value);
  }

  template <OptionNumber N>
  void operator()(std::string_view key, N& value, Range range, std::string_view /*unit*/,
                  std::string_view /*doc*/) {
    if constexpr (std::is_floating_point_v<N>) {
      value = static_cast<N>(t_.number(std::string(key), value, range.min, range.max));
    } else {
      value = static_cast<N>(t_.integer(std::string(key), static_cast<long>(value),
                                        static_cast<long>(range.min), static_cast<long>(range.max)));
    }
  }

  template <OptionNumber N>
  void operator()(std::string_view key, std::vector<N>& value, Range range, std::string_view /*unit*/,
                  std::string_view /*doc*/) {
    const std::string k(key);
    const toml::node* node = t_.node(k);
    if (!node) return;
    const toml::array* list = node->as_array();
    std::vector<N> out;
    if (list)
      for (const toml::node& v : *list) {
        double x = NAN;
        if (const auto* i = v.as_integer()) x = static_cast<double>(i->get());
        else if (const auto* d = v.as_floating_point(); d && std::is_floating_point_v<N>) x = d->get();
        if (!std::isfinite(x) || x < range.min || x > range.max) {
          list = nullptr;
          break;
        }
        out.push_back(static_cast<N>(x));
      }
    if (!list || out.empty())
      throw InputError(t_.where(k) + " must be a non-empty array of " +
                       (std::is_floating_point_v<N> ? "numbers" : "integers") + " in [" +
                       number_text(range.min) + ", " + number_text(range.max) + "]");
    value = std::move(out);
  }

  template <SpelledEnum E>
  void operator()(std::string_view key, E& value, std::string_view /*doc*/) {
    const std::string k(key);
    const toml::node* node = t_.node(k);
    if (!node) return;
    std::vector<std::string_view> names;
    for (const auto& s : option_spellings(E{})) names.push_back(s.name);
    const auto* word = node->as_string();
    if (!word) throw InputError(t_.where(k) + " must be a string: " + enum_refusal("", names));
    const auto v = from_spelling<E>(word->get());
    if (!v) throw InputError(t_.where(k) + ": " + enum_refusal(word->get(), names));
    value = *v;
  }

  void operator()(std::string_view key, std::string& value, std::string_view /*doc*/) {
    value = t_.string(std::string(key), value);
  }

  /// A list of words: free text, or enum spellings; each at most once.
  template <class W>
    requires(std::is_same_v<W, std::string> || SpelledEnum<W>)
  void operator()(std::string_view key, std::vector<W>& value, std::string_view /*doc*/) {
    const std::string k(key);
    const toml::node* node = t_.node(k);
    if (!node) return;
    const toml::array* list = node->as_array();
    std::vector<std::string_view> names;
    if constexpr (SpelledEnum<W>)
      for (const auto& s : option_spellings(W{})) names.push_back(s.name);
    const std::string kind = names.empty() ? "strings" : "words (" + enum_refusal("", names) + ")";
    if (!list) throw InputError(t_.where(k) + " must be an array of " + kind);
    std::vector<W> out;
    for (const toml::node& v : *list) {
      const std::string at = toml_location(t_.source(), v) + ": key '" + t_.full_key(k) + "'";
      const auto* word = v.as_string();
      if (!word) throw InputError(at + ": every entry must be one of the " + kind);
      W w{};
      if constexpr (SpelledEnum<W>) {
        const auto e = from_spelling<W>(word->get());
        if (!e) throw InputError(at + ": " + enum_refusal(word->get(), names));
        w = *e;
      } else {
        w = word->get();
      }
      for (const W& prev : out)
        if (prev == w) throw InputError(at + ": '" + word->get() + "' is listed twice");
      out.push_back(w);
    }
    value = std::move(out);
  }

  /// A sub-table; an empty key reads the struct's fields from this table itself.
  template <DeclaresOptions S>
  void operator()(std::string_view key, S& value, std::string_view /*doc*/) {
    if (key.empty()) {
      value.fields(*this);
      check_options(value, t_);
      return;
    }
    const std::string k(key);
    TomlOptions sub(t_.table(k), t_.source(), t_.full_key(k));
    OptionReader reader(sub, base_dir_);
    value.fields(reader);
    sub.finish();
    check_options(value, sub);
  }

  /// A file path, relative to the config's folder ("" stays "").
  void path(std::string_view key, std::string& value, std::string_view /*doc*/) {
    const std::string k(key);
    if (!t_.has(k)) return void(t_.node(k));
    const std::string given = t_.string(k, value);
    value = given.empty() ? given : resolve_config_path(given, base_dir_);
  }

  TomlOptions& table() { return t_; }

 private:
  static std::string number_text(double x);
  TomlOptions& t_;
  std::string base_dir_;
};

/// Reads `options` (starting from its current values, normally the defaults) from the table
/// `t`, refuses the keys it does not declare, and validates it.
template <DeclaresOptions T>
void read_options(TomlOptions& t, T& options, const std::string& base_dir = "") {
  OptionReader reader(t, base_dir);
  options.fields(reader);
  t.finish();
  check_options(options, t);
}

/// A declared struct read from a TOML table at `key_path` of `source` (null: all defaults).
template <DeclaresOptions T>
T read_options(const toml::table* table, const std::string& source, const std::string& key_path,
               const std::string& base_dir = "") {
  TomlOptions t(table, source, key_path);
  T options;
  read_options(t, options, base_dir);
  return options;
}

/// Writes the fields of a struct into a table: every field, with its value.
class OptionWriter {
 public:
  explicit OptionWriter(toml::table& out) : out_(out) {}

  void operator()(std::string_view key, bool& value, std::string_view) { out_.insert_or_assign(key, value); }

  template <OptionNumber N>
  void operator()(std::string_view key, N& value, Range, std::string_view, std::string_view) {
    out_.insert_or_assign(key, toml_value(value));
  }

  template <OptionNumber N>
  void operator()(std::string_view key, std::vector<N>& value, Range, std::string_view, std::string_view) {
    toml::array list;
    for (N v : value) list.push_back(toml_value(v));
    out_.insert_or_assign(key, std::move(list));
  }

  template <SpelledEnum E>
  void operator()(std::string_view key, E& value, std::string_view) {
    out_.insert_or_assign(key, std::string(spelling(value)));
  }

  void operator()(std::string_view key, std::string& value, std::string_view) { out_.insert_or_assign(key, value); }

  template <class W>
    requires(std::is_same_v<W, std::string> || SpelledEnum<W>)
  void operator()(std::string_view key, std::vector<W>& value, std::string_view) {
    toml::array list;
    for (const W& w : value) {
      if constexpr (SpelledEnum<W>) list.push_back(std::string(spelling(w)));
      else list.push_back(w);
    }
    out_.insert_or_assign(key, std::move(list));
  }

  template <DeclaresOptions S>
  void operator()(std::string_view key, S& value, std::string_view) {
    if (key.empty()) {
      value.fields(*this);
      return;
    }
    toml::table sub;
    OptionWriter writer(sub);
    value.fields(writer);
    out_.insert_or_assign(key, std::move(sub));
  }

  /// Paths are written absolute, so that the written config runs from any folder.
  void path(std::string_view key, std::string& value, std::string_view);

 private:
  template <OptionNumber N>
  static auto toml_value(N v) {
    if constexpr (std::is_floating_point_v<N>) return static_cast<double>(v);
    else return static_cast<std::int64_t>(v);
  }
  toml::table& out_;
};

/// Every field of `options` with its value, as a table (the resolved config's part).
template <DeclaresOptions T>
toml::table options_table(const T& options) {
  toml::table out;
  OptionWriter writer(out);
  // The writer only reads the members; `fields` is one function for reading and writing.
  const_cast<T&>(options).fields(writer);
  return out;
}

}  // namespace wristlab
