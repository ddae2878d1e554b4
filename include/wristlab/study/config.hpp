#pragma once
/// \file study/config.hpp
/// The TOML config of a redundancy study (Chapter 3), read strictly: unknown keys, wrong types
/// and out-of-range values are InputErrors naming file:line:column and the full key, raised
/// before anything runs or is written. docs/study.md is the reference; the defaults live in
/// the Options structs named there (TargetOptions, SineFitOptions, ComparisonOptions).
///
///     study = "thesis-chapter3"          # required: letters, digits, '.', '_', '-'
///     description = "..."                # optional
///     output = "../results/x"            # optional, relative to this file; default results/<study>
///     [output]                           # or as a table: folder = "../results/x",
///                                        #   summary = "full" | "compact" (SummaryMode),
///                                        #   trajectories = true | ["name", ...] (trajectories.csv)
///     [parameters]                       # preset + overrides (io/parameter_file.hpp)
///     [targets]                          # count, radius_deg
///     [hypotheses]                       # run = [...], and [hypotheses.<name>] option tables;
///                                        #   a name that is not registered is a variant:
///                                        #   [hypotheses.<name>] hypothesis = "<registered>"
///     [sweep]                            # kind = "grid" | "zip", then KEY = [values...]
///     [fit]                              # sine-fit options
///     [comparison]                       # experimental fits, thesis reference, verdict tolerances
///     [sensitivity]                      # local elasticities (not with [sweep]); analysis.hpp
///     [estimate]                         # parameter fit against the experiment; analysis.hpp

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "wristlab/model/parameters.hpp"
#include "wristlab/numerics/sine_fit.hpp"
#include "wristlab/study/experiment.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/parameter_fit.hpp"
#include "wristlab/study/sensitivity.hpp"

namespace wristlab {

/// The virtual targets (Section 3.2.2).
struct TargetOptions {
  int count = 72;            ///< targets evenly spaced from angle 0; Section 3.2.2: 72 (5 deg apart); [1, 3600]
  double radius_deg = 15.0;  ///< rotation from neutral [deg]; Section 3.2.2: 15 (22.5 in the second session); [0.1, 60]
};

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
/// "grid", "zip", "monte-carlo", "files".
const char* to_string(SweepKind k);

/// How much of each sweep point summary.json holds ([output] summary; docs/study.md).
enum class SummaryMode {
  kFull,     ///< every target of every sweep point
  kCompact,  ///< the fits and verdicts of each point; of its targets only those not ok
};
/// "full", "compact".
const char* to_string(SummaryMode m);
/// Sweeps of more points than this get a compact summary.json unless [output] summary says
/// otherwise (a 1000-subject Monte Carlo study's full summary is about 83 MB).
inline constexpr std::size_t kCompactSummaryAbovePoints = 100;
/// The summary of a study with `sweep_points` points when the config does not choose:
/// compact above kCompactSummaryAbovePoints, full otherwise.
SummaryMode default_summary_mode(std::size_t sweep_points);

/// A hypothesis to run, built from its options table.
struct HypothesisRun {
  std::string name;             ///< as listed in hypotheses.run (a variant's own name)
  std::string hypothesis_name;  ///< the registered hypothesis: `name`, or a variant's `hypothesis`
  std::string description;
  std::shared_ptr<const Hypothesis> hypothesis;
  std::string options_json;  ///< the options table as given ("{}" when absent), for the record
};

/// A scalar of a hypothesis's curve that sensitivity and estimation work on.
enum class FitQuantity {
  kAmplitude,  ///< sine-fit amplitude A [deg]
  kFrequency,  ///< sine-fit frequency B [cycles/rev]
  kPhase,      ///< sine-fit phase C [deg], in [0, 360)
  kPeak,       ///< peak |Delta-PS| [deg] (Section 3.2.3's amplitude)
};
/// "amplitude", "frequency", "phase", "peak".
const char* to_string(FitQuantity q);

/// [sensitivity]: elasticities of every hypothesis's fit quantities at the base parameters.
/// The study's sweep is then the base point followed, for each parameter k, by the points
/// p_k (1 + h) and p_k (1 - h) (sweep indices 1 + 2k and 2 + 2k), so the runs use the study's
/// execution (threads, MPI, journal, shards) unchanged.
struct SensitivitySpec {
  std::vector<std::string> parameters;  ///< Table 2-3 names (default: all but g)
  ElasticityOptions options;            ///< relative step h
  std::vector<FitQuantity> quantities;  ///< default: amplitude, frequency, phase, peak
};

/// What an [estimate] fits against (docs/study.md).
enum class EstimateAgainst {
  kMeanSubjectFit,  ///< the mean of the subjects' fits (the fits CSV's subject rows)
  kEachSubject,     ///< each subject's fit, one estimate per subject
  kMeanCurve,       ///< the thesis's sine fit of the across-subject mean curve (thesis reference)
};
/// "mean-subject-fit", "each-subject", "mean-curve".
const char* to_string(EstimateAgainst a);

/// One data set an estimate is fitted to: a sine fit, and a label for the outputs.
struct EstimateTarget {
  std::string label;             ///< "mean-subject-fit", "mean-curve" or the subject's label
  double amplitude_deg = 0.0;
  double frequency_cycles_per_rev = 0.0;
  double phase_deg = 0.0;
};

/// [estimate]: named parameters that bring one hypothesis closest to the experiment. The misfit
/// is sum over quantities of ((model - data) / scale)^2 (phase difference wrapped to
/// [-180, 180) deg); "peak" compares the model's peak |Delta-PS| with the data's amplitude.
struct EstimateSpec {
  std::vector<FittedParameter> parameters;
  std::string hypothesis;           ///< one of hypotheses.run
  std::size_t hypothesis_index = 0; ///< its index in StudyConfig::hypotheses
  EstimateAgainst against = EstimateAgainst::kMeanSubjectFit;
  std::vector<FitQuantity> quantities{FitQuantity::kAmplitude};
  /// Misfit scales; defaults: the subjects' sample SDs of A, B and C (fits CSV).
  double amplitude_scale_deg = 1.0;
  double frequency_scale_cycles_per_rev = 1.0;
  double phase_scale_deg = 1.0;
  ParameterFitOptions options;
  std::vector<EstimateTarget> targets;  ///< one, or one per subject for kEachSubject
};

/// A fully checked study config, with every default filled in and every input loaded.
struct StudyConfig {
  std::string source;       ///< config file name, for errors and the record
  std::string text;         ///< the config's text as read
  std::string name;         ///< `study`
  std::string description;
  std::string parameters_json;  ///< the [parameters] table as given, for the record
  TargetOptions targets;
  std::vector<HypothesisRun> hypotheses;  ///< in the order of hypotheses.run
  SweepKind sweep_kind = SweepKind::kGrid;
  std::vector<std::string> sweep_keys;     ///< swept keys, file order (empty: no sweep)
  std::vector<SweepPoint> sweep;           ///< at least one point (the base when no sweep)
  SineFitOptions fit;
  ComparisonOptions comparison;
  std::string fits_path;     ///< experimental fits file, resolved
  ExperimentalFits experiment;
  std::string thesis_path;   ///< thesis reference file, resolved ("" for none)
  std::shared_ptr<const ThesisReference> thesis;  ///< null when thesis_path is ""
  std::string output_dir;    ///< resolved output folder (`output`, or [output] folder)
  /// [output] summary; when not given, default_summary_mode() of the sweep's size.
  SummaryMode summary = SummaryMode::kFull;
  /// [output] trajectories: the hypotheses (names in hypotheses.run, each predicting a
  /// movement) whose movements go to trajectories.csv; empty: none.
  std::vector<std::string> trajectories;
  std::optional<SensitivitySpec> sensitivity;  ///< [sensitivity], if given
  std::optional<EstimateSpec> estimate;        ///< [estimate], if given

  /// The config with every default of the study's own keys written out and paths resolved
  /// (hypothesis option tables as given: their defaults are the hypotheses' own).
  std::string resolved_toml() const;
};

/// A study name: letters, digits, '.', '_', '-' (it names the output folder), not "." or "..".
bool is_valid_study_name(const std::string& name);

/// Reads and checks a study config from text. Relative paths in it are taken relative to
/// `base_dir`; the default output folder is results/<study> relative to the working directory.
/// Default fits and thesis files are the project's data/ copies.
StudyConfig parse_study_config(const std::string& text, const std::string& source,
                               const std::string& base_dir);
/// parse_study_config() on a file (base_dir = the file's folder).
StudyConfig load_study_config(const std::string& path);

}  // namespace wristlab
