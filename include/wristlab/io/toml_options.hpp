#pragma once
/// \file io/toml_options.hpp
/// Strict reading of one TOML table of options: each key is read once with its type and range,
/// and finish() refuses any key that was not read. Errors name file:line:column and the full
/// dotted key, e.g. "study.toml:12:3: key 'hypotheses.work.starts' must be an integer >= 1".

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <toml++/toml.h>

namespace wristlab {

class TomlOptions {
 public:
  /// `table` may be null (no options given: every getter returns its default).
  TomlOptions(const toml::table* table, std::string source, std::string key_path);

  /// A number in [min, max] (integers are accepted as numbers).
  double number(const std::string& key, double default_value, double min, double max);
  /// An integer in [min, max].
  long integer(const std::string& key, long default_value, long min, long max);
  bool boolean(const std::string& key, bool default_value);
  /// A string; when `choices` is not empty it must be one of them.
  std::string string(const std::string& key, const std::string& default_value,
                     const std::vector<std::string>& choices = {});
  /// A required, non-empty string that `taken` does not already hold (e.g. a subject's name).
  std::string unique_name(const std::string& key, const std::function<bool(const std::string&)>& taken);
  /// A sub-table (null when absent); the key counts as read.
  const toml::table* table(const std::string& key);
  /// The raw node (null when absent); the key counts as read.
  const toml::node* node(const std::string& key);
  /// Whether a key is present (does not count as read).
  bool has(const std::string& key) const;

  /// Throws InputError for the first key that no getter read.
  void finish() const;

  /// "file:line:col: key 'a.b'" for a key of this table (position of the table if absent).
  std::string where(const std::string& key) const;
  /// "file:line:col" of the table itself (the file name alone when it has no position).
  std::string location() const;
  const std::string& source() const { return source_; }
  /// Whether the table was given at all, and the table itself (null when not).
  bool present() const { return table_ != nullptr; }
  const toml::table* raw() const { return table_; }
  /// The dotted path of this table ("" at the top).
  const std::string& key_path() const { return key_path_; }
  std::string full_key(const std::string& key) const;

 private:
  const toml::node* get(const std::string& key);
  const toml::table* table_;
  std::string source_, key_path_;
  std::set<std::string> read_;
};

}  // namespace wristlab
