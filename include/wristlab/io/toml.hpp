#pragma once
/// \file io/toml.hpp
/// Reading TOML files (configs, parameter files) with errors that say where: file:line:column.

#include <string>
#include <toml++/toml.h>

namespace wristlab {

/// Parses TOML text; a syntax error becomes an InputError "source:line:column: description".
toml::table parse_toml(const std::string& text, const std::string& source);
/// Reads and parses a TOML file; `what` names the kind of file in the error for a missing one.
toml::table parse_toml_file(const std::string& path, const std::string& what);

/// "file:line:column" for a TOML node (or just "file" when the node has no source position).
std::string toml_location(const std::string& source, const toml::node& node);

/// A table as JSON text (for the records in summary.json).
std::string json_text(const toml::table& table);

/// A path as a config gives it: absolute as it is, relative to the config's folder `base_dir`.
std::string resolve_config_path(const std::string& path, const std::string& base_dir);

}  // namespace wristlab
