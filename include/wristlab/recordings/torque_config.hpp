#pragma once
/// \file recordings/torque_config.hpp
/// The Chapter 2 study's config: subjects, their parameters and recordings (files, or the
/// synthetic protocol), the Section 2.2.1 processing's options; read strictly and written
/// back resolved (config.toml). The study itself is recordings/torque_study.hpp, its outputs
/// recordings/torque_report.hpp. docs/options.md lists every key.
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

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "wristlab/model/parameters.hpp"
#include "wristlab/recordings/joint_signals.hpp"
#include "wristlab/recordings/recording.hpp"
#include "wristlab/recordings/synthetic_protocol.hpp"
#include "wristlab/study/study_header.hpp"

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
  StudyHeader header;                   ///< study, description, threads (over subjects)
  std::string output_dir;               ///< [output] folder, resolved (default results/<study>)
  bool html = true;  ///< [output] html: also write report.html
  std::string source;                   ///< config file, for messages and provenance
  std::string text;                     ///< the config's text as read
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
/// preset name or a parameter file), read with `options` (the [recordings] table: angle unit,
/// column mapping, resampling): the study `wristlab analyze-torques --recording` runs, named
/// after the file's stem.
TorqueStudyConfig torque_study_of_recording(const std::string& recording, const std::string& params,
                                            const RecordingOptions& options = {});

}  // namespace wristlab
