#include "wristlab/io/toml_options.hpp"

#include <cmath>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/io/toml.hpp"

namespace wristlab {

TomlOptions::TomlOptions(const toml::table* table, std::string source, std::string key_path)
    : table_(table), source_(std::move(source)), key_path_(std::move(key_path)) {}

std::string TomlOptions::full_key(const std::string& key) const {
  return key_path_.empty() ? key : key_path_ + "." + key;
}

std::string TomlOptions::where(const std::string& key) const {
  const toml::node* n = table_ ? table_->get(key) : nullptr;
  if (n) return toml_location(source_, *n) + ": key '" + full_key(key) + "'";
  if (table_) return toml_location(source_, *table_) + ": key '" + full_key(key) + "'";
  return source_ + ": key '" + full_key(key) + "'";
}

std::string TomlOptions::location() const {
  return table_ ? toml_location(source_, *table_) : source_;
}

bool TomlOptions::has(const std::string& key) const { return table_ && table_->get(key); }

const toml::node* TomlOptions::get(const std::string& key) {
  read_.insert(key);
  return table_ ? table_->get(key) : nullptr;
}

double TomlOptions::number(const std::string& key, double default_value, double min, double max) {
  const toml::node* n = get(key);
  if (!n) return default_value;
  std::optional<double> v;
  if (auto d = n->as_floating_point()) v = d->get();
  if (auto i = n->as_integer()) v = static_cast<double>(i->get());
  std::ostringstream rule;
  rule << " must be a number in [" << min << ", " << max << "]";
  if (!v || !std::isfinite(*v) || *v < min || *v > max) throw InputError(where(key) + rule.str());
  return *v;
}

long TomlOptions::integer(const std::string& key, long default_value, long min, long max) {
  const toml::node* n = get(key);
  if (!n) return default_value;
  auto i = n->as_integer();
  if (!i || i->get() < min || i->get() > max)
    throw InputError(where(key) + " must be an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  return static_cast<long>(i->get());
}

bool TomlOptions::boolean(const std::string& key, bool default_value) {
  const toml::node* n = get(key);
  if (!n) return default_value;
  auto b = n->as_boolean();
  if (!b) throw InputError(where(key) + " must be true or false");
  return b->get();
}

std::string TomlOptions::string(const std::string& key, const std::string& default_value,
                                const std::vector<std::string>& choices) {
  const toml::node* n = get(key);
  if (!n) return default_value;
  auto s = n->as_string();
  std::string valid;
  for (const std::string& c : choices) valid += (valid.empty() ? "" : ", ") + c;
  if (!s) throw InputError(where(key) + " must be a string" + (valid.empty() ? "" : " (" + valid + ")"));
  if (!choices.empty()) {
    bool ok = false;
    for (const std::string& c : choices) ok = ok || c == s->get();
    if (!ok) throw InputError(where(key) + ": '" + s->get() + "' is not one of " + valid);
  }
  return s->get();
}

std::string TomlOptions::unique_name(const std::string& key,
                                     const std::function<bool(const std::string&)>& taken) {
  if (!has(key)) throw InputError(where(key) + " is required");
  const std::string name = string(key, "");
  if (name.empty()) throw InputError(where(key) + " must not be empty");
  if (taken(name)) throw InputError(where(key) + ": '" + name + "' is used twice");
  return name;
}

const toml::table* TomlOptions::table(const std::string& key) {
  const toml::node* n = get(key);
  if (!n) return nullptr;
  if (!n->is_table()) throw InputError(where(key) + " must be a table");
  return n->as_table();
}

const toml::node* TomlOptions::node(const std::string& key) { return get(key); }

void TomlOptions::finish() const {
  if (!table_) return;
  for (const auto& [k, n] : *table_) {
    if (read_.count(std::string(k.str()))) continue;
    std::string valid;
    for (const std::string& r : read_) valid += (valid.empty() ? "" : ", ") + r;
    std::string at = toml_location(source_, n);
    if (k.source().begin.line > 0)
      at = source_ + ":" + std::to_string(k.source().begin.line) + ":" +
           std::to_string(k.source().begin.column);
    throw InputError(at + ": unknown key '" + full_key(std::string(k.str())) +
                     "' (valid: " + valid + ")");
  }
}

}  // namespace wristlab
