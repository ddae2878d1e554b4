#pragma once
// Internal to the study config reader: the [sensitivity] and [estimate] tables
// (src/study/analysis_config.cpp), read after [comparison] so that the experiment is loaded.
#include <string>
#include <toml++/toml.h>

#include "wristlab/io/toml_options.hpp"
#include "wristlab/study/config.hpp"

namespace wristlab::detail {

/// Reads [sensitivity] and [estimate] from the root table (via `top`, so the keys count as read),
/// fills c.sensitivity / c.estimate and, for [sensitivity], replaces c.sweep by the base point and
/// the perturbed points. Refuses either table beside [sweep]. Errors name file:line:col and key.
void read_study_analyses(TomlOptions& top, const toml::table& root, StudyConfig& c);

/// Writes the checked [sensitivity] and [estimate] tables (every default filled in) into `out`.
void write_study_analyses_toml(const StudyConfig& c, toml::table& out);

}  // namespace wristlab::detail
