#pragma once
/// \file recordings/variability_study.hpp
/// `wristlab analyze-variability CONFIG`: the uncontrolled-manifold analysis (variability/ucm.hpp)
/// of repeated movements to each target, recorded or synthetic (docs/variability.md):
///
///     study = "my-trials"                 # description, threads (study/study_header.hpp)
///     [output]  folder
///     [trials]  one source:
///               file = "trials.csv"       #   CSV target_angle_deg,trial,time_s,alpha,beta,gamma
///                                         #   (angles in radians; one row per sample)
///               files = [{file = "t1.sto", target_angle_deg = 30}, ...]  # one trial a file
///                                         #   (.sto/.mot/.csv: time, alpha, beta, gamma)
///               pointing = "pointing-experiment.toml"  # the synthetic experiment's hypothesis,
///                                         #   first subject and targets, with noisy trials:
///               count, seed, c_sdn, sigma_nm, noise_dt_s, ... (study/trials.hpp TrialOptions)
///               angle_tolerance_deg = 20  # a trial ending farther from its target's direction
///                                         #   on the screen belongs to another target: refused
///     [ucm]     points, ddof, bootstrap, confidence, seed
///
/// Bad input (one trial under an angle, a trial under two angles, a trial ending at another
/// target, a missing or non-finite sample, time not increasing) is an InputError naming the file,
/// line and column, raised before anything is written.

#include <functional>
#include <string>
#include <vector>

#include "wristlab/study/study_header.hpp"
#include "wristlab/study/trials.hpp"
#include "wristlab/variability/trial_set.hpp"
#include "wristlab/variability/ucm.hpp"

namespace wristlab {

/// Trials grouped by target angle, in increasing angle.
struct TrialsByTarget {
  std::vector<double> angle_deg;
  std::vector<TrialSet> sets;
  /// Where each trial is, for errors: "file:line L (data row R), column 'target_angle_deg'" of
  /// its last sample in a CSV, or its file (empty: the caller says).
  std::vector<std::vector<std::string>> origin;
};

/// Reads a trial CSV (columns target_angle_deg, trial, time_s, alpha, beta, gamma; radians).
/// Rows of one trial are consecutive or not; a trial is (target angle, trial) and must have
/// strictly increasing times. Throws InputError naming file, line and column.
TrialsByTarget read_trials_csv(const std::string& path);

/// Refuses (InputError naming trials.origin, or else `where(target, trial)`) a target with fewer than 2 trials and a
/// trial whose final screen point lies more than tolerance_deg (of target angle) from its
/// target's direction.
void check_trials(const TrialsByTarget& trials, double tolerance_deg,
                  const std::function<std::string(std::size_t target, std::size_t trial)>& where);

/// The [trials] keys of analyze-variability besides those of the noisy trials (TrialOptions).
struct TrialSourceOptions {
  std::string file, pointing;
  double angle_tolerance_deg = 20.0;
  template <class Fields>
  void fields(Fields& f) {
    f.path("file", file, "trial CSV: target_angle_deg,trial,time_s,alpha,beta,gamma (radians)");
    f.path("pointing", pointing, "a pointing-experiment config whose synthetic movements are repeated with noise");
    f("angle_tolerance_deg", angle_tolerance_deg, Range{0.1, 180.0}, "deg",
      "a trial ending farther than this (in target angle) from its target is refused");
  }
};

/// A trial file of a list.
struct TrialFileSpec {
  std::string file;             ///< resolved path
  double target_angle_deg = 0.0;
};

/// The config of analyze-variability.
struct VariabilityStudyConfig {
  StudyHeader header;
  std::string output_dir;
  bool html = true;                     ///< [output] html: also write report.html
  std::string source, text;
  std::string file;                     ///< [trials] file (resolved), or ""
  std::vector<TrialFileSpec> files;     ///< [trials] files, or empty
  std::string pointing;                 ///< [trials] pointing (resolved), or ""
  TrialOptions synthetic;               ///< the noisy trials of the pointing source
  double angle_tolerance_deg = 20.0;
  UcmOptions ucm;
  std::string resolved_toml() const;
};

/// Reads and checks the config (relative paths relative to the file's folder).
VariabilityStudyConfig load_variability_study(const std::string& path);
/// The same from text; relative paths relative to `base_dir`.
VariabilityStudyConfig parse_variability_study(const std::string& text, const std::string& source,
                                               const std::string& base_dir);

/// The analysis.
struct VariabilityStudyResult {
  TrialsByTarget trials;
  HypothesisVariability analysis;  ///< per target and pooled
  std::string source_note;         ///< what the trials are, for the report
  double seconds = 0.0;
};

/// Reads (or synthesises) the trials, checks them and analyses them. Throws InputError.
VariabilityStudyResult run_variability_study(const VariabilityStudyConfig& config);

/// variability.csv, variability-end.csv, summary.json, report.md, report.html, config.toml (atomically,
/// all rendered before any is written).
void write_variability_study(const VariabilityStudyConfig& config, const VariabilityStudyResult& result,
                             const std::string& dir);

}  // namespace wristlab
