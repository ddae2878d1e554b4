#pragma once
/// \file recordings/pointing_config.hpp
/// The pointing-experiment study's config (Section 3.2.1 / 3.3.1): subjects and their sessions
/// (recorded files, or the synthetic experiment of synthetic_pointing.hpp), the analysis's
/// options; read strictly and written back resolved (config.toml). The study is
/// recordings/pointing_study.hpp, its outputs recordings/pointing_report.hpp.
/// docs/pointing.md describes the config, docs/options.md lists every key:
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

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "wristlab/model/parameters.hpp"
#include "wristlab/recordings/pointing_analysis.hpp"
#include "wristlab/recordings/recording.hpp"
#include "wristlab/recordings/synthetic_pointing.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/study_header.hpp"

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
  StudyHeader header;                       ///< study, description, threads (over subjects)
  std::string output_dir;                   ///< [output] folder, resolved (default results/<study>)
  bool html = true;  ///< [output] html: also write report.html
  std::string source, text;                 ///< config file and its text, for the record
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

}  // namespace wristlab
