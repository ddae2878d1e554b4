#pragma once
/// \file study/config.hpp
/// The TOML config of a redundancy study (Chapter 3), read strictly: unknown keys, wrong types
/// and out-of-range values are InputErrors naming file:line:column and the full key, raised
/// before anything runs or is written. docs/study.md is the reference; the defaults live in
/// the Options structs named there (TargetOptions, SineFitOptions, ComparisonOptions).
///
///     study = "thesis-chapter3"          # required: letters, digits, '.', '_', '-'
///     description = "...", threads = 0   # study/study_header.hpp
///     [output]                           # folder = "../results/x" (relative to this file;
///                                        #   default results/<study>), summary = "auto" |
///                                        #   "full" | "compact", trajectories = ["name", ...]
///     [parameters]                       # preset + overrides (io/parameter_file.hpp)
///     [targets]                          # count, radius_deg
///     [hypotheses]                       # run = [...], and [hypotheses.<name>] option tables;
///                                        #   a name that is not registered is a variant:
///                                        #   [hypotheses.<name>] hypothesis = "<registered>"
///     [sweep]                            # study/sweep.hpp
///     [fit]                              # sine-fit options
///     [checks]                           # when a prediction is a warning or failed
///     [comparison]                       # experimental fits, thesis reference, verdict tolerances
///     [sensitivity]                      # local elasticities (not with [sweep]); analysis.hpp
///     [estimate]                         # parameter fit against the experiment; analysis.hpp
///     [trials]                           # repeated noisy movements per target and their UCM
///                                        #   analysis (study/trials.hpp, docs/variability.md)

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
#include "wristlab/study/prediction_checks.hpp"
#include "wristlab/study/sensitivity.hpp"
#include "wristlab/study/study_header.hpp"
#include "wristlab/study/sweep.hpp"
#include "wristlab/study/trials.hpp"

namespace wristlab {

/// The virtual targets (Section 3.2.2).
struct TargetOptions {
  int count = 72;            ///< targets evenly spaced from angle 0; Section 3.2.2: 72 (5 deg apart); [1, 3600]
  double radius_deg = 15.0;  ///< rotation from neutral [deg]; Section 3.2.2: 15 (22.5 in the second session); [0.1, 60]

  template <class Fields>
  void fields(Fields& f) {
    f("count", count, Range{1, 3600}, "", "targets evenly spaced from angle 0 (Section 3.2.2: 72, 5 deg apart)");
    f("radius_deg", radius_deg, Range{0.1, 60.0}, "deg", "rotation from neutral (Section 3.2.2: 15; 22.5 in the second session)");
  }
};

/// How much of each sweep point summary.json holds ([output] summary; docs/study.md).
enum class SummaryMode {
  kAuto,     ///< compact above kCompactSummaryAbovePoints sweep points, full otherwise
  kFull,     ///< every target of every sweep point
  kCompact,  ///< the fits and verdicts of each point; of its targets only those not ok
};
constexpr std::array<Spelling<SummaryMode>, 3> option_spellings(SummaryMode) {
  return {{{SummaryMode::kAuto, "auto", "compact above 100 sweep points, full otherwise"},
           {SummaryMode::kFull, "full", "every target of every sweep point"},
           {SummaryMode::kCompact, "compact", "of each point's targets only those not ok"}}};
}
/// "auto", "full", "compact".
const char* to_string(SummaryMode m);
/// Sweeps of more points than this get a compact summary.json unless [output] summary says
/// otherwise (a 1000-subject Monte Carlo study's full summary is about 83 MB).
inline constexpr std::size_t kCompactSummaryAbovePoints = 100;
/// The summary of a study with `sweep_points` points when the config does not choose:
/// compact above kCompactSummaryAbovePoints, full otherwise.
SummaryMode default_summary_mode(std::size_t sweep_points);

/// The [output] table of a redundancy study.
struct StudyOutputOptions : OutputFolder {
  SummaryMode summary = SummaryMode::kAuto;  ///< resolved once the sweep's size is known
  /// The hypotheses (names in hypotheses.run, each predicting a movement) whose movements go
  /// to trajectories.csv; ["all"]: every one that predicts a movement.
  std::vector<std::string> trajectories;
  bool mat = false;  ///< also write predictions.mat (io/mat_file.hpp)

  template <class Fields>
  void fields(Fields& f) {
    OutputFolder::fields(f);
    f("summary", summary, "how much of each sweep point summary.json holds");
    f("trajectories", trajectories,
      "hypotheses whose predicted movements go to trajectories.csv; [\"all\"]: every one that predicts a movement");
    f("mat", mat, "also write predictions.mat: predictions.csv's columns as MATLAB variables");
  }
};

/// The [comparison] table: the experiment's fits, the thesis's numbers and the verdicts' rules.
struct ComparisonConfig {
  /// The experimental fits (CSV of Table 3-1's columns); "<data>/..." is the project's data/
  /// folder, any other relative path is relative to the config.
  std::string fits = "<data>/table-3-1-experimental-fits.csv";
  /// The thesis's reported numbers beside the study's; "none" for no such column.
  std::string thesis = "<data>/thesis-chapter3.toml";
  ComparisonOptions verdicts;

  template <class Fields>
  void fields(Fields& f) {
    f("fits", fits, "the experimental fits (\"<data>/\": the project's data folder; else relative to the config)");
    f("thesis", thesis, "the thesis's reported numbers (\"none\": no such column)");
    f("", verdicts, "");
  }
};

/// A hypothesis to run, built from its options table.
struct HypothesisRun {
  std::string name;             ///< as listed in hypotheses.run (a variant's own name)
  std::string hypothesis_name;  ///< the registered hypothesis: `name`, or a variant's `hypothesis`
  std::string description;
  std::shared_ptr<const Hypothesis> hypothesis;
  toml::table options;  ///< every option with the value used, defaults included
  HypothesisTraits traits;
};

/// A scalar of a hypothesis's curve that sensitivity and estimation work on.
enum class FitQuantity {
  kAmplitude,  ///< sine-fit amplitude A [deg]
  kFrequency,  ///< sine-fit frequency B [cycles/rev]
  kPhase,      ///< sine-fit phase C [deg], in [0, 360)
  kPeak,       ///< peak |Delta-PS| [deg] (Section 3.2.3's amplitude)
};
constexpr std::array<Spelling<FitQuantity>, 4> option_spellings(FitQuantity) {
  return {{{FitQuantity::kAmplitude, "amplitude", "sine-fit amplitude A"},
           {FitQuantity::kFrequency, "frequency", "sine-fit frequency B"},
           {FitQuantity::kPhase, "phase", "sine-fit phase C"},
           {FitQuantity::kPeak, "peak", "peak |Delta-PS|"}}};
}
/// "amplitude", "frequency", "phase", "peak".
const char* to_string(FitQuantity q);

/// [sensitivity]: elasticities of every hypothesis's fit quantities at the base parameters.
/// The study's sweep is then the base point followed, for each parameter k, by the points
/// p_k (1 + h) and p_k (1 - h) (sweep indices 1 + 2k and 2 + 2k), so the runs use the study's
/// execution (threads, MPI, journal, shards) unchanged.
struct SensitivitySpec {
  std::vector<std::string> parameters = default_parameters();  ///< Table 2-3 names
  ElasticityOptions options;            ///< relative step h
  std::vector<FitQuantity> quantities{FitQuantity::kAmplitude, FitQuantity::kFrequency, FitQuantity::kPhase,
                                      FitQuantity::kPeak};

  template <class Fields>
  void fields(Fields& f) {
    f("parameters", parameters, "Table 2-3 parameters to perturb (default: all but g)");
    f("", options, "");
    f("quantities", quantities, "fit quantities whose elasticities are reported");
  }
  std::string validate() const;
  /// Every Table 2-3 parameter but g.
  static std::vector<std::string> default_parameters();
};

/// What an [estimate] fits against (docs/study.md).
enum class EstimateAgainst {
  kMeanSubjectFit,  ///< the mean of the subjects' fits (the fits CSV's subject rows)
  kEachSubject,     ///< each subject's fit, one estimate per subject
  kMeanCurve,       ///< the thesis's sine fit of the across-subject mean curve (thesis reference)
};
constexpr std::array<Spelling<EstimateAgainst>, 3> option_spellings(EstimateAgainst) {
  return {{{EstimateAgainst::kMeanSubjectFit, "mean_subject_fit", "the mean of the subjects' fits"},
           {EstimateAgainst::kEachSubject, "each_subject", "each subject's fit, one estimate per subject"},
           {EstimateAgainst::kMeanCurve, "mean_curve", "the thesis's fit of the across-subject mean curve"}}};
}
/// "mean_subject_fit", "each_subject", "mean_curve".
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

  /// The declared keys ([estimate] parameters, the list of fitted parameters, is read beside).
  template <class Fields>
  void fields(Fields& f) {
    f("hypothesis", hypothesis, "the hypothesis fitted (one of hypotheses.run)");
    f("against", against, "what the hypothesis is fitted to");
    f("quantities", quantities, "fit quantities in the misfit");
    f("amplitude_scale_deg", amplitude_scale_deg, Range{1e-9, 1e9}, "deg", "misfit scale of A (default: the subjects' SD)");
    f("frequency_scale_cycles_per_rev", frequency_scale_cycles_per_rev, Range{1e-9, 1e9}, "cycles/rev",
      "misfit scale of B (default: the subjects' SD)");
    f("phase_scale_deg", phase_scale_deg, Range{1e-9, 1e9}, "deg", "misfit scale of C (default: the subjects' SD)");
    f("", options, "");
  }
};

/// A fully checked study config, with every default filled in and every input loaded.
struct StudyConfig {
  std::string source;       ///< config file name, for errors and the record
  std::string text;         ///< the config's text as read
  std::string name;         ///< `study`
  std::string description;
  int threads = 0;          ///< `threads`: 0, all cores (the command line's --threads overrides it)
  std::string parameters_json;  ///< the [parameters] table as given, for the record
  toml::table parameters_given; ///< the same as a table (a preset and overrides)
  TargetOptions targets;
  std::vector<HypothesisRun> hypotheses;  ///< in the order of hypotheses.run
  SweepKind sweep_kind = SweepKind::kGrid;
  std::vector<std::string> sweep_keys;     ///< swept keys, file order (empty: no sweep)
  std::vector<SweepPoint> sweep;           ///< at least one point (the base when no sweep)
  toml::table sweep_resolved;              ///< [sweep] with every value used (empty: no sweep)
  SineFitOptions fit;
  PredictionCheckOptions checks;           ///< [checks]
  ComparisonOptions comparison;
  std::string fits_path;     ///< experimental fits file, resolved
  ExperimentalFits experiment;
  std::string thesis_path;   ///< thesis reference file, resolved ("" for none)
  std::shared_ptr<const ThesisReference> thesis;  ///< null when thesis_path is ""
  std::string output_dir;    ///< resolved output folder (`output`, or [output] folder)
  /// [output] summary, resolved (full or compact): "auto" is default_summary_mode() of the
  /// sweep's size.
  SummaryMode summary = SummaryMode::kFull;
  /// [output] trajectories: the hypotheses (names in hypotheses.run, each predicting a
  /// movement) whose movements go to trajectories.csv; empty: none.
  std::vector<std::string> trajectories;
  bool mat = false;  ///< [output] mat: predictions.mat beside predictions.csv
  bool html = true;  ///< [output] html: report.html beside report.md
  std::optional<SensitivitySpec> sensitivity;  ///< [sensitivity], if given
  std::optional<EstimateSpec> estimate;        ///< [estimate], if given
  /// [trials], if given with count > 0: every hypothesis makes that many trials per target.
  std::optional<TrialOptions> trials;

  /// The config with every value used, defaults included (the hypotheses' options too), and
  /// paths absolute: running it again gives the same predictions.
  std::string resolved_toml() const;
};

/// Reads and checks a study config from text. Relative paths in it are taken relative to
/// `base_dir`; the default output folder is results/<study> relative to the working directory.
/// Default fits and thesis files are the project's data/ copies.
StudyConfig parse_study_config(const std::string& text, const std::string& source,
                               const std::string& base_dir);
/// The same from a parsed table (a Python dict's, say); `text` is what the record keeps.
StudyConfig parse_study_config(const toml::table& root, const std::string& text, const std::string& source,
                               const std::string& base_dir);
/// parse_study_config() on a file (base_dir = the file's folder).
StudyConfig load_study_config(const std::string& path);

}  // namespace wristlab
