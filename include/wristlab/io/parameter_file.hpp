#pragma once
/// \file io/parameter_file.hpp
/// Parameters from TOML: a preset plus overrides, strictly checked.
///
///     preset = "mean"      # male | female | mean (default: mean)
///     K_aa = 0.8           # an explicit value, any name of parameter_fields()
///     K_aa_scale = 3       # a factor applied after explicit values
///     [stiffness_limits]   # the large-angle stiffness (model/stiffness_limits.hpp); absent: linear
///     k_plus = [10, 10, 10]      # any of its five arrays; keys left out keep their defaults
///     k_plus_beta = 12           # or one entry (stiffness_limit_entry()), also with _scale
///
/// Unknown keys, wrong types, non-finite values and parameter sets that fail validate() are
/// refused with an InputError naming file:line:column and the full key.

#include <string>
#include <toml++/toml.h>

#include "wristlab/io/toml.hpp"
#include "wristlab/model/parameters.hpp"

namespace wristlab {

/// Parameters from one TOML table. `source` names the file, `key_path` the table's dotted key
/// ("" for the file's root, "parameters" for a [parameters] table); both appear in errors.
Parameters parameters_from_toml(const toml::table& table, const std::string& source,
                                const std::string& key_path);

/// A TOML file holding a parameter table at its root or under [parameters].
Parameters load_parameters_file(const std::string& path);

/// A subject's parameters as a config gives them, and where they came from.
struct ConfiguredParameters {
  Parameters parameters;
  std::string description;  ///< "preset mean (default)", "preset male", "file s1.toml", or the inline table
};
/// The parameters a config node names: absent (the mean preset), a preset name, a parameter
/// file (relative to `base_dir`) or an inline table. `key` is the node's full key for errors.
ConfiguredParameters parameters_from_node(const toml::node* node, const std::string& source,
                                          const std::string& key, const std::string& base_dir);

/// Every field of p (fields_in_use(): Table 2-3, g, and the tool's and the orthosis's when it
/// has them) as a parameter table: parameters_from_toml() of it gives p again.
toml::table parameters_table(const Parameters& p);

/// "male", "female", "mean" or a path to a TOML file (as load_parameters_file()).
Parameters resolve_parameters(const std::string& preset_or_file);

}  // namespace wristlab
