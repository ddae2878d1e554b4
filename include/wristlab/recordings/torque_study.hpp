#pragma once
/// \file recordings/torque_study.hpp
/// The Chapter 2 study: subjects, their recordings (files, or the synthetic protocol), the
/// Section 2.2.1 processing, the per-movement torque analysis and the aggregates of Section
/// 2.3 (by target category and movement duration, with the two-way mixed ANOVA), written to
/// results/<study>/ as movements.csv, summary.json, report.md and config.toml (every value
/// used). docs/options.md lists every key.
///
/// Config (TOML), every key optional unless marked:
///
///     study = "chapter2-torques"   (required), description, threads (study/study_header.hpp)
///     [output]     folder
///     [signal]     the Section 2.2.1 chain (SignalOptions)
///     [recordings] what any recording must satisfy (RecordingOptions)
///     [synthetic]  present: the synthetic protocol (ProtocolOptions keys, and format =
///                  "joint_angles" | "orientations" for `wristlab synthesize`)
///     [[subjects]] name (required), sex = "male" | "female" | "", parameters = a preset name,
///                  a TOML file, or an inline table (preset + overrides + *_scale),
///                  recordings = a file, a folder (its *.csv, *.sto, *.mot) or a list (required without
///                  [synthetic], refused with it)

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "wristlab/model/parameters.hpp"
#include "wristlab/recordings/joint_signals.hpp"
#include "wristlab/recordings/recording.hpp"
#include "wristlab/recordings/synthetic_protocol.hpp"
#include "wristlab/recordings/torque_analysis.hpp"

namespace wristlab {

/// One subject: parameters and where the recordings come from.
struct SubjectSpec {
  std::string name;
  std::string sex;                      ///< "male", "female" or "" (unknown)
  Parameters parameters;
  std::string parameters_source;        ///< e.g. "preset male, m_scale 1.04" for the record
  std::vector<std::string> recordings;  ///< file paths (empty for the synthetic protocol)
};

/// The [synthetic] table: the protocol and what `wristlab synthesize` writes.
struct TorqueSyntheticOptions {
  ProtocolOptions protocol;
  RecordingFormat format = RecordingFormat::kJointAngles;

  template <class Fields>
  void fields(Fields& f) {
    f("", protocol, "");
    f("format", format, "what `wristlab synthesize` writes");
  }
};

/// A study as configured.
struct TorqueStudyConfig {
  std::string name = "chapter2-torques";
  std::string description;
  std::string source;                   ///< config file, for messages and provenance
  std::string text;                     ///< the config's text as read
  int threads = 0;                      ///< worker threads over subjects; 0: all cores
  std::string output_dir;               ///< [output] folder, resolved (default results/<study>)
  SignalOptions signal;
  RecordingOptions recording;
  bool synthetic = false;               ///< [synthetic] present
  ProtocolOptions protocol;
  RecordingFormat synthetic_format = RecordingFormat::kJointAngles;
  std::vector<SubjectSpec> subjects;
  /// The config with every value used, defaults included, paths absolute and each subject's
  /// parameters written out: analysing it again gives the same results.
  std::string resolved_toml() const;
};

/// Reads and checks a config from text; relative paths are relative to `base_dir`. Throws
/// InputError naming source:line:column and the key.
TorqueStudyConfig parse_torque_study(const std::string& text, const std::string& source,
                                     const std::string& base_dir);
/// The same from a parsed table (a Python dict's, say); `text` is what the record keeps.
TorqueStudyConfig parse_torque_study(const toml::table& root, const std::string& text, const std::string& source,
                                     const std::string& base_dir);
/// parse_torque_study() of a file (relative paths relative to its folder).
TorqueStudyConfig load_torque_study(const std::string& path);
/// The study of one recording file of one subject ("subject") with parameters `params` (a
/// preset name or a parameter file), angle columns without unit in degrees when `degrees`,
/// OpenSim's wrist coordinate names read as alpha, beta, gamma when `opensim_coordinates`:
/// the study `wristlab analyze-torques --recording` runs, named after the file's stem.
TorqueStudyConfig torque_study_of_recording(const std::string& recording, const std::string& params,
                                            bool degrees, bool opensim_coordinates = false);

/// One recording of one subject, ready for analysis, with the ground truth when synthetic.
struct SubjectRecording {
  std::string label;                    ///< file name, or the session's speed
  JointRecording recording;
  std::vector<PlannedMovement> plan;    ///< empty for recorded files
  std::string speed;                    ///< "comfortable" / "fast" when known
};

/// The synthetic sessions of subject `index` (comfortable, then fast), seeded from the
/// protocol seed and the index.
std::vector<SyntheticSession> synthesize_subject(const TorqueStudyConfig& c, std::size_t index);

/// Seed of session `session` (0 comfortable, 1 fast) of subject `index`.
std::uint64_t session_seed(std::uint64_t seed, std::size_t index, int session);

/// One analysed movement with what is known about it.
struct MovementRecord {
  std::string subject, recording, speed, target, category, direction;
  MovementTorques torques;
};

/// Processing, detection and analysis of one subject's recordings.
std::vector<MovementRecord> analyze_subject(const SubjectSpec& subject,
                                            const std::vector<SubjectRecording>& recordings,
                                            const SignalOptions& options);

/// The whole study's results.
struct TorqueStudyResult {
  std::vector<MovementRecord> movements;  ///< subject by subject, in time order
  nlohmann::json summary;                 ///< aggregates (see docs/validation-torques.md)
  double analysis_seconds = 0.0;          ///< wall time of input, processing and analysis
  double input_seconds = 0.0;             ///< time the workers spent reading or synthesizing
                                          ///< recordings, summed over workers [s]
  unsigned threads = 1;                   ///< workers used
};

/// Runs the study: reads (or synthesizes, in memory) every subject's recordings and analyses
/// them, subjects in parallel on `threads` workers; then the aggregates.
TorqueStudyResult run_torque_study(const TorqueStudyConfig& c);

/// The aggregates of Section 2.3 over analysed movements, as summary.json holds them.
nlohmann::json summarize_movements(const std::vector<MovementRecord>& movements,
                                   const std::vector<std::string>& subject_names);

/// movements.csv (one row per movement).
void write_movements_csv(std::ostream& out, const std::vector<MovementRecord>& movements);
/// report.md: the thesis's numbers beside the study's.
std::string torque_report_markdown(const TorqueStudyConfig& c, const nlohmann::json& summary);

/// Writes movements.csv, summary.json, report.md and config.resolved.toml into `dir`,
/// each atomically.
void write_torque_study(const TorqueStudyConfig& c, const TorqueStudyResult& r,
                        const std::string& dir);

/// Writes the synthetic recordings of every subject into `dir` (one CSV per subject and
/// session, in c.synthetic_format) and returns the paths written.
std::vector<std::string> write_synthetic_recordings(const TorqueStudyConfig& c,
                                                    const std::string& dir);

}  // namespace wristlab
