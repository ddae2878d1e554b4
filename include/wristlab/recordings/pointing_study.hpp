#pragma once
/// \file recordings/pointing_study.hpp
/// The pointing-experiment study (Section 3.2.1 / 3.3.1): subjects' sessions (recorded files or
/// the synthetic experiment of synthetic_pointing.hpp), the analysis of pointing_analysis.hpp,
/// and its outputs in results/<study>/: movements.csv, subject_fits.csv (the columns of
/// table-3-1-experimental-fits.csv, so `wristlab run` can compare predictions with it),
/// subject_fits_uncorrected.csv, mean_curve.csv, summary.json, report.md,
/// config.resolved.toml. docs/pointing.md is the reference for the config:
///
///     study = "pointing-experiment"      # required: letters, digits, '.', '_', '-'
///     description = "...", output = "...", threads = 0
///     [analysis]   center_tolerance_deg, outlier_sd, remove_bias, drift_correction,
///                  mean_curve_bins, significance, closed_loop_sigmas
///     [signal]     filter_order, cutoff_hz, segment_fraction, min_peak_speed_deg_s,
///                  still_factor, min_duration_s
///     [fit]        min_frequency, max_frequency, scan_points
///     [recordings] angle_unit = "radians" | "degrees", max_gap_factor, calibration_s
///     [synthetic]  present: the synthetic experiment (SyntheticPointingOptions keys,
///                  hypothesis = "interaction", hypothesis_options = {...},
///                  format = "joint-angles" | "orientations", write_recordings = "none" |
///                  "first" | "all")
///     [spread]     synthetic subjects drawn around a preset: count, seed, base,
///                  between_presets, scale_sd, keys
///     [[subjects]] name, parameters (preset, file or table); with recorded data
///                  sessions = [{recording, targets, trials (optional), speed, label}]

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wristlab/model/parameters.hpp"
#include "wristlab/recordings/pointing_analysis.hpp"
#include "wristlab/recordings/recording.hpp"
#include "wristlab/recordings/synthetic_pointing.hpp"
#include "wristlab/study/hypothesis.hpp"

namespace wristlab {

/// One recorded session of a subject (file paths resolved).
struct PointingSessionSpec {
  std::string label;      ///< default: the recording's file stem
  std::string speed;      ///< "comfortable", "fast" or ""
  std::string recording;  ///< recording CSV
  std::string targets;    ///< target list CSV
  std::string trials;     ///< trial list CSV ("" for none: nearest-target assignment)
};

/// One subject.
struct PointingSubjectSpec {
  std::string name;
  Parameters parameters;
  std::string parameters_source;            ///< for the record
  std::vector<PointingSessionSpec> sessions;  ///< empty for synthetic subjects
};

/// A study as configured and checked.
struct PointingStudyConfig {
  std::string source, text, name, description, output_dir;
  int threads = 0;                          ///< workers over subjects; 0: all cores
  PointingOptions analysis;
  /// Closed loop: a recovered fit matches the generating one when each of A, B, C lies within
  /// this many standard errors (docs/pointing.md derives them), (0, 100].
  double closed_loop_sigmas = 4.0;
  RecordingOptions recording;
  bool synthetic = false;
  SyntheticPointingOptions synth;
  std::string hypothesis_name = "interaction";
  std::string hypothesis_options_json = "{}";
  std::shared_ptr<const Hypothesis> hypothesis;  ///< built strictly from its options
  std::string format = "joint-angles";      ///< synthetic recordings' format on disk
  std::string write_recordings = "none";    ///< "none", "first" or "all" subjects
  std::vector<PointingSubjectSpec> subjects;
  /// The config with every default written out (hypothesis options as given).
  std::string resolved_toml() const;
};

/// Reads and checks a config; relative paths relative to `base_dir`. InputError with
/// file:line:column and the key.
PointingStudyConfig parse_pointing_study(const std::string& text, const std::string& source,
                                         const std::string& base_dir);
/// parse_pointing_study() of a file.
PointingStudyConfig load_pointing_study(const std::string& path);

/// Counts of one session, for the record.
struct SessionCounts {
  std::string subject, session;
  std::size_t detected = 0, outbound = 0, not_outbound = 0, trials_without_movement = 0;
};

/// Everything the analysis finds.
struct PointingAnalysis {
  std::vector<std::string> subjects;
  std::vector<PointingMovement> movements;  ///< subject by subject, session by session
  std::vector<SubjectPointingFit> fits;              ///< drift-corrected angle
  std::vector<SubjectPointingFit> fits_uncorrected;  ///< screen angle (no drift correction)
  MeanCurve mean, mean_uncorrected;
  std::vector<ConditionFit> conditions;  ///< per subject, radius and speed
  AmplitudeDependence radius, speed;
  std::vector<SessionCounts> sessions;
};

/// The analysis of subjects' sessions (sessions[j] belong to subjects[j]), subjects in parallel.
PointingAnalysis analyze_pointing(const std::vector<std::string>& subjects,
                                  const std::vector<std::vector<PointingSession>>& sessions,
                                  const PointingOptions& options, int threads);

/// Closed-loop check of one synthetic subject.
struct ClosedLoopCheck {
  std::string subject;
  SineFit reference;        ///< the pipeline on the noise-free generating Delta-PS at the true intrinsic angles
  SineFit recovered;        ///< from the recordings
  double sigma_deg = 0.0;   ///< per-point noise used for the allowance (recovered RMS residual)
  std::size_t n = 0;        ///< points of the recovered fit
  double se_amplitude_deg = 0.0, se_frequency = 0.0, se_phase_deg = 0.0;  ///< standard errors
  bool amplitude_ok = false, frequency_ok = false, phase_ok = false;
  std::vector<SineFit> curve_fits;  ///< the hypothesis's own fits, one per radius (72 targets)
};

/// Standard errors of (A, B, C) of a least-squares fit of A sin(B theta + C) to n points with
/// noise sigma and theta spread evenly over one revolution (docs/pointing.md):
/// SE_A = sigma sqrt(2/n), SE_B = sigma sqrt(6) / (pi A sqrt(n)), SE_C = sigma sqrt(8/n) / A.
void sine_fit_standard_errors(double sigma, std::size_t n, double amplitude, double& se_a,
                              double& se_b, double& se_c);

/// A finished study.
struct PointingStudyResult {
  PointingAnalysis analysis;
  std::vector<ClosedLoopCheck> closed_loop;  ///< synthetic only
  nlohmann::json summary;
  double synthesis_seconds = 0.0;  ///< predictions and synthesis [s]
  double analysis_seconds = 0.0;   ///< reading (if any) and analysis [s]
};

/// Synthesized sessions of every subject of a synthetic study, with the predicted curves.
struct SyntheticExperiment {
  std::vector<std::vector<PredictedCurve>> curves;                  ///< per subject
  std::vector<std::vector<SyntheticPointingSession>> sessions;      ///< per subject
};
/// Predicts and synthesizes every subject (in parallel). Throws for a non-synthetic config.
SyntheticExperiment synthesize_experiment(const PointingStudyConfig& c);

/// Runs the study (synthesis in memory, or reading the files) and builds the summary.
PointingStudyResult run_pointing_study(const PointingStudyConfig& c);

/// movements.csv: subject, session, speed, radius_deg, target, screen_angle_deg,
/// target_angle_deg (drift-corrected), delta_ps_deg, kept.
void write_pointing_movements_csv(std::ostream& out, const std::vector<PointingMovement>& m);

/// Writes one session as <stem>.csv (recording, in `format`), <stem>-targets.csv and
/// <stem>-trials.csv in `dir`; returns the recording's path.
std::string write_synthetic_pointing_session(const SyntheticPointingSession& s, const std::string& dir,
                                             const std::string& stem, const std::string& format,
                                             double noise_deg, std::uint64_t seed);

/// Writes every output into `dir`, each atomically.
void write_pointing_study(const PointingStudyConfig& c, const PointingStudyResult& r,
                          const std::string& dir);

}  // namespace wristlab
