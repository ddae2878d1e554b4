#pragma once
/// \file study/sweep.hpp
/// The [sweep] table of a redundancy study: points of parameter overrides on top of
/// [parameters], as a grid, a zip, a seeded Monte Carlo sample of subjects or a list of
/// parameter files (docs/study.md).
///
///     [sweep]
///     kind = "grid" | "zip"              # then KEY = [values...] (a parameter, KEY_scale,
///                                        #   preset, tool.KEY, orthosis.KEY,
///                                        #   stiffness_limits.ENTRY)
///     kind = "monte_carlo"               # samples, seed, between_presets, max_redraws and
///                                        #   [sweep.draws] KEY = {distribution = ...}
///     kind = "files"                     # files = ["subject1.toml", ...]

#include <array>
#include <string>
#include <utility>
#include <variant>
#include <vector>
#include <toml++/toml.h>

#include "wristlab/common/options.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/model/subject_sampling.hpp"

namespace wristlab {

/// A value a sweep assigns: a number (a parameter or a *_scale factor) or a preset name.
using SweepValue = std::variant<double, std::string>;
/// "1.5" or "\"male\"" (TOML spelling).
std::string to_string(const SweepValue& v);

/// One point of a sweep: the overrides it applies on top of [parameters] (they replace keys of
/// the same name there) and the parameters that result.
struct SweepPoint {
  std::vector<std::pair<std::string, SweepValue>> overrides;  ///< in the order of the sweep keys
  Parameters parameters;
  /// "K_aa_scale = 3, preset = \"male\"" ("base" for the point without overrides).
  std::string label() const;
};

/// How a sweep makes its points.
enum class SweepKind {
  kGrid,        ///< Cartesian product of the keys' values (first key in the file varies slowest)
  kZip,         ///< the k-th values of all keys together (all lists of the same length)
  kMonteCarlo,  ///< `samples` subjects drawn from distributions (model/subject_sampling.hpp), seeded
  kFiles,       ///< one point per parameter file (per-subject parameters)
};
constexpr std::array<Spelling<SweepKind>, 4> option_spellings(SweepKind) {
  return {{{SweepKind::kGrid, "grid", "the Cartesian product of the keys' values"},
           {SweepKind::kZip, "zip", "the k-th values of all keys together"},
           {SweepKind::kMonteCarlo, "monte_carlo", "subjects drawn from distributions, seeded"},
           {SweepKind::kFiles, "files", "one point per parameter file"}}};
}
/// "grid", "zip", "monte_carlo", "files".
const char* to_string(SweepKind k);

/// A sweep as read: its points and what the resolved config writes of it.
struct Sweep {
  SweepKind kind = SweepKind::kGrid;
  std::vector<std::string> keys;     ///< swept keys, file order (empty: no sweep)
  std::vector<SweepPoint> points;    ///< at least one point (the base when no sweep)
  toml::table resolved;              ///< the [sweep] table with every value used (empty: none)
};

/// Reads [sweep] (null: no sweep, the one point `base`). `parameters` is the [parameters]
/// table the overrides go on top of; parameter files are relative to `base_dir`.
Sweep read_sweep(TomlOptions& sweep, const toml::table* parameters, const Parameters& base,
                 const std::string& base_dir);

}  // namespace wristlab
