#include "wristlab/io/toml.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "wristlab/common/error.hpp"

namespace wristlab {

std::string toml_location(const std::string& source, const toml::node& node) {
  const toml::source_region& r = node.source();
  std::ostringstream os;
  os << source;
  if (r.begin.line > 0) os << ':' << r.begin.line << ':' << r.begin.column;
  return os.str();
}

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ':' << e.source().begin.line << ':' << e.source().begin.column << ": "
       << e.description();
    throw InputError(os.str());
  }
}

toml::table parse_toml_file(const std::string& path, const std::string& what) {
  std::ifstream f(path, std::ios::binary);
  if (!std::filesystem::exists(path) || !f) throw InputError(path + ": no such " + what);
  std::ostringstream text;
  text << f.rdbuf();
  return parse_toml(text.str(), path);
}

std::string resolve_config_path(const std::string& p, const std::string& base_dir) {
  const std::filesystem::path path(p);
  if (path.is_absolute() || base_dir.empty()) return path.lexically_normal().string();
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

std::string json_text(const toml::table& table) {
  std::ostringstream os;
  os << toml::json_formatter(table);
  return os.str();
}

}  // namespace wristlab
