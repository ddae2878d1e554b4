#pragma once
/// \file common/options.hpp
/// One declaration per option. Every options struct a user can set lists its fields once, in
/// a member template `fields`, with the key, the member, the range, the unit and a one-line doc;
/// the default is the member's own initialiser:
///
///     struct SignalOptions {
///       int filter_order = 4;
///       double cutoff_hz = 20.0;
///       template <class Fields> void fields(Fields& f) {
///         f("filter_order", filter_order, Range{2, 8}, "", "Butterworth order per pass, even");
///         f("cutoff_hz", cutoff_hz, Range{1e-6, 1e6}, "Hz", "low-pass cut-off");
///       }
///       std::string validate() const;   // the cross-field rules, once
///     };
///
/// From that list alone come the strict TOML and Python-dict reader and the writer of the
/// resolved config (io/options_toml.hpp) and the docs' option tables (io/options_doc.hpp).
/// A visitor provides:
///   f(key, bool&, doc)
///   f(key, number&, Range, unit, doc)            double, int, long, std::size_t, std::uint64_t
///   f(key, std::vector<number>&, Range, unit, doc)  a non-empty list, each value in the range
///   f(key, Enum&, doc)                           spelled as `option_spellings(Enum{})` says
///   f(key, std::string&, doc)                    free text
///   f(key, Struct&, doc)                         a sub-table: Struct has its own `fields`
///   f.path(key, std::string&, doc)               a file, relative to the config's folder
/// `fields` may branch on a field already visited (a `path` that selects which options follow):
/// readers visit in order.

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace wristlab {

/// The closed range [min, max] a numeric option must lie in.
struct Range {
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
};

/// One spelling of an enum option: the value, the word a config writes, and what it means.
template <class Enum>
struct Spelling {
  Enum value;
  std::string_view name;  ///< snake_case, the one convention of every enum option
  std::string_view doc;
};

/// The spellings of an enum, declared once beside it as
///     constexpr std::array<Spelling<E>, N> option_spellings(E) { return {{...}}; }
/// (found by argument-dependent lookup).
template <class Enum>
concept SpelledEnum = requires(Enum e) { option_spellings(e); };

/// The config word of an enum value ("" for a value without one).
template <SpelledEnum Enum>
constexpr std::string_view spelling(Enum value) {
  for (const auto& s : option_spellings(Enum{}))
    if (s.value == value) return s.name;
  return {};
}

/// The value spelled `name`, or nothing.
template <SpelledEnum Enum>
constexpr std::optional<Enum> from_spelling(std::string_view name) {
  for (const auto& s : option_spellings(Enum{}))
    if (s.name == name) return s.value;
  return std::nullopt;
}

/// "a, b or c": the spellings of an enum for messages and docs.
template <SpelledEnum Enum>
std::string spellings_list(std::string_view last_separator = " or ") {
  const auto all = option_spellings(Enum{});
  std::string out;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) out += i + 1 == all.size() ? std::string(last_separator) : std::string(", ");
    out += all[i].name;
  }
  return out;
}

/// A visitor that accepts every field form and does nothing: the probe of DeclaresOptions.
struct OptionVisitorProbe {
  template <class... A>
  void operator()(A&&...) {}
  template <class... A>
  void path(A&&...) {}
};

/// A struct that declares its options (see the file comment).
template <class T>
concept DeclaresOptions = requires(T& t, OptionVisitorProbe& probe) { t.fields(probe); };

}  // namespace wristlab
