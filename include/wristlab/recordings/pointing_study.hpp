#pragma once
/// \file recordings/pointing_study.hpp
/// The pointing-experiment study (Section 3.2.1 / 3.3.1): subjects' sessions (recorded files or
/// the synthetic experiment of synthetic_pointing.hpp), the analysis of pointing_analysis.hpp,
/// and its outputs in results/<study>/: movements.csv, subject_fits.csv (the columns of
/// table-3-1-experimental-fits.csv, so `wristlab run` can compare predictions with it),
/// subject_fits_uncorrected.csv, mean_curve.csv, summary.json, report.md, config.toml (every
/// value used). docs/pointing.md describes the config, docs/options.md lists every key:
///
///     study = "pointing-experiment"      # required; description, threads (study/study_header.hpp)
///     [output]     folder
///     [analysis]   PointingOptions
///     [signal]     SignalOptions
///     [fit]        SineFitOptions
///     [recordings] RecordingOptions
///     [synthetic]  present: the synthetic experiment (PointingSyntheticOptions), and
///                  [synthetic.hypothesis_options] the hypothesis's own options
///     [spread]     synthetic subjects drawn around a preset (SpreadOptions)
///     [[subjects]] name, parameters (preset, file or table); with recorded data
///                  sessions = [{recording, targets, trials (optional), speed, label}]

#include <cstdint>
#include <memory>
#include <optional>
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

/// Which subjects' synthetic recordings are written to results/<study>/recordings/.
enum class WriteRecordings { kNone, kFirst, kAll };
constexpr std::array<Spelling<WriteRecordings>, 3> option_spellings(WriteRecordings) {
  return {{{WriteRecordings::kNone, "none", "none"},
           {WriteRecordings::kFirst, "first", "the first subject's (about 30 MB)"},
           {WriteRecordings::kAll, "all", "every subject's"}}};
}

/// The [synthetic] table: the experiment, the hypothesis it follows and what is written.
struct PointingSyntheticOptions {
  SyntheticPointingOptions experiment;
  std::string hypothesis = "interaction";   ///< a registered hypothesis
  RecordingFormat format = RecordingFormat::kJointAngles;
  WriteRecordings write_recordings = WriteRecordings::kNone;

  template <class Fields>
  void fields(Fields& f) {
    f("", experiment, "");
    f("hypothesis", hypothesis, "the registered hypothesis the synthetic subjects follow");
    f("format", format, "the synthetic recordings' format on disk");
    f("write_recordings", write_recordings, "which subjects' recordings are written to recordings/");
  }
};

/// The [spread] table: synthetic subjects drawn around a preset, each parameter of `keys`
/// scaled by a lognormal factor of median 1 (model/subject_sampling.hpp).
struct SpreadOptions {
  int count = 10;                ///< subjects drawn
  std::uint64_t seed = 1;
  bool between_presets = true;   ///< first placed between the male and female presets
  std::string base = "mean";     ///< the preset drawn around
  double scale_sd = 0.15;        ///< SD of the log of each factor
  std::vector<std::string> keys{"m", "l", "K_aa", "K_bb", "K_gg", "B_aa", "B_bb", "B_gg"};

  template <class Fields>
  void fields(Fields& f) {
    f("count", count, Range{1, 10000}, "", "subjects drawn");
    f("seed", seed, Range{0, 4611686018427387904.0}, "", "the whole spread follows from it");
    f("between_presets", between_presets, "place each subject between the male and female presets first");
    f("base", base, "the preset drawn around (male, female, mean)");
    f("scale_sd", scale_sd, Range{0.0, 2.0}, "", "SD of the log of each parameter's factor");
    f("keys", keys, "the Table 2-3 parameters scaled");
  }
  std::string validate() const;
};

/// A study as configured and checked.
struct PointingStudyConfig {
  std::string source, text, name, description, output_dir;
  int threads = 0;                          ///< workers over subjects; 0: all cores
  PointingOptions analysis;
  RecordingOptions recording;
  bool synthetic = false;
  SyntheticPointingOptions synth;
  std::string hypothesis_name = "interaction";
  toml::table hypothesis_options;           ///< every option of the hypothesis with its value
  std::shared_ptr<const Hypothesis> hypothesis;  ///< built strictly from its options
  RecordingFormat format = RecordingFormat::kJointAngles;  ///< synthetic recordings' format on disk
  WriteRecordings write_recordings = WriteRecordings::kNone;
  std::optional<SpreadOptions> spread;      ///< [spread], if given
  std::vector<PointingSubjectSpec> subjects;
  /// The config with every value used, defaults included (the hypothesis's options too),
  /// paths absolute: analysing it again gives the same results.
  std::string resolved_toml() const;
};

/// Reads and checks a config; relative paths relative to `base_dir`. InputError with
/// file:line:column and the key.
PointingStudyConfig parse_pointing_study(const std::string& text, const std::string& source,
                                         const std::string& base_dir);
/// The same from a parsed table (a Python dict's, say); `text` is what the record keeps.
PointingStudyConfig parse_pointing_study(const toml::table& root, const std::string& text,
                                         const std::string& source, const std::string& base_dir);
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
                                             const std::string& stem, RecordingFormat format,
                                             double noise_deg, std::uint64_t seed);

/// Writes every output into `dir`, each atomically.
void write_pointing_study(const PointingStudyConfig& c, const PointingStudyResult& r,
                          const std::string& dir);

}  // namespace wristlab
