#pragma once
/// \file study/experiment.hpp
/// The experimental side of the redundancy study: subjects' sine fits of measured Delta-PS
/// (Table 3-1, Section 3.3.1), the verdict of a hypothesis against them per criterion
/// (frequency, amplitude, phase; Section 3.2.3 and Table 3-2), and the numbers the thesis
/// reports for each hypothesis (kept in a data file, read strictly).

#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wristlab/numerics/sine_fit.hpp"
#include "wristlab/common/options.hpp"

namespace wristlab {

/// One row of a fits table: Delta-PS = A sin(B theta + C), Table 3-1.
struct SubjectFit {
  std::string subject;                ///< subject label as in the file
  double amplitude_deg = 0.0;         ///< A >= 0 [deg]
  double frequency_cycles_per_rev = 0.0;  ///< B > 0 [cycles/rev]
  double phase_deg = 0.0;             ///< C in [0, 360) [deg]
  double residual = 0.0;              ///< the fit's residual as listed (unit of the source); NaN if no column
};

/// Mean and sample standard deviation (n - 1) of one quantity over the subjects.
struct FitStatistic {
  double mean = 0.0;
  double sd = 0.0;
};

/// A table of subject fits. Rows named "mean" and "sd" (or "standard deviation", any case) are
/// kept apart as listed; the statistics used for verdicts are computed from the subject rows.
/// Phase statistics are arithmetic over [0, 360), as in Table 3-1 (not circular).
struct ExperimentalFits {
  std::string source;                 ///< file name, for reports
  std::vector<SubjectFit> subjects;
  std::optional<SubjectFit> listed_mean;  ///< the file's "mean" row, if any
  std::optional<SubjectFit> listed_sd;    ///< the file's "sd" row, if any
  FitStatistic amplitude_deg, frequency_cycles_per_rev, phase_deg;  ///< over `subjects`
};

/// Reads a fits table: columns subject, amplitude_deg, frequency_cycles_per_rev, phase_deg and
/// optionally residual, in any order; '#' lines are comments. Strict: a missing or unknown
/// column, a value that is not a number or out of range (A >= 0, B > 0, C in [0, 360),
/// residual >= 0), an empty or repeated subject label, a repeated mean/sd row or fewer than two
/// subjects is an InputError naming file, line, row and column.
ExperimentalFits read_experimental_fits(std::istream& in, const std::string& source);
/// read_experimental_fits() on a file.
ExperimentalFits load_experimental_fits(const std::string& path);

/// Tolerances of the verdicts (docs/study.md gives the reasons). Defaults in code only.
struct ComparisonOptions {
  /// Frequency matches when |B - mean B| <= factor * SD of the subjects' B. Section 3.3.1 calls
  /// subjects consistent when they fall within two SD of the mean. Range (0, 10].
  double frequency_sd_factor = 2.0;
  /// Amplitude matches when peak |Delta-PS| lies within [mean A / ratio, mean A * ratio].
  /// 8 is the geometric midpoint between the largest ratio Table 3-2 accepts (interaction,
  /// 5.9 / 1.71 = 3.4) and the smallest it refuses (movement effort, 35 / 1.71 = 20).
  /// Range [1, 100].
  double amplitude_ratio = 8.0;
  /// Phase matches when |C - mean C| (wrapped to 180 deg) <= factor * SD of the subjects' C,
  /// the frequency matches, and the fit's R^2 >= phase_min_r_squared. Range (0, 10].
  double phase_sd_factor = 2.0;
  /// Phase is only comparable for sinusoidal curves (Section 3.3.2, Table 3-2 caption).
  /// Range [0, 1].
  double phase_min_r_squared = 0.9;

  template <class Fields>
  void fields(Fields& f) {
    f("frequency_sd_factor", frequency_sd_factor, Range{1e-3, 10.0}, "", "frequency matches within this many SD of the subjects' B");
    f("amplitude_ratio", amplitude_ratio, Range{1.0, 100.0}, "", "amplitude matches within [mean A / ratio, mean A * ratio]");
    f("phase_sd_factor", phase_sd_factor, Range{1e-3, 10.0}, "", "phase matches within this many SD of the subjects' C");
    f("phase_min_r_squared", phase_min_r_squared, Range{0.0, 1.0}, "", "phase is compared only for fits with R^2 at least this");
  }

  /// Empty when valid, otherwise a message naming the option, its value and the rule.
  std::string validate() const;
};

/// The verdict of one curve against the experiment, with the numbers behind each criterion.
struct Verdict {
  bool frequency = false;
  bool amplitude = false;
  bool phase = false;
  std::string frequency_reason;  ///< e.g. "B = 1.01 in [0.43, 1.81]"
  std::string amplitude_reason;
  std::string phase_reason;
};

/// Verdict of a sine fit (phase in radians) and the curve's peak |Delta-PS| [deg] against the
/// subjects' statistics. A fit that is not ok fails every criterion.
Verdict compare_with_experiment(const SineFit& fit, double peak_abs_deg,
                                const ExperimentalFits& experiment,
                                const ComparisonOptions& options = {});

/// What the thesis reports for one hypothesis (Sections 3.3.2-3.3.3, Table 3-2).
struct ThesisHypothesis {
  std::string label;                     ///< the thesis's name, e.g. "Mechanical Work"
  bool frequency = false, amplitude = false, phase = false;  ///< Table 3-2 marks
  std::optional<double> amplitude_deg;   ///< reported amplitude (peak or sine) [deg]
  std::optional<double> frequency_cycles_per_rev;
  std::optional<double> phase_deg;
  std::string note;                      ///< the thesis's words, briefly
};

/// The thesis's Chapter 3 numbers, keyed by hypothesis name (registry spelling).
struct ThesisReference {
  std::string source;   ///< file name
  std::string citation; ///< e.g. "Peaden 2013, Chapter 3"
  std::map<std::string, ThesisHypothesis> hypotheses;
  std::map<std::string, double> numbers;  ///< other reported numbers, e.g. "interaction_pointing_error_mean_deg"
  std::map<std::string, std::string> number_notes;  ///< what each number is, from the file
};

/// Reads a thesis reference file (data/thesis-chapter3.toml), strictly (file:line:col and key).
ThesisReference load_thesis_reference(const std::string& path);

/// One row of a Table 3-2 style table.
struct VerdictRow {
  std::string hypothesis;                   ///< name
  Verdict verdict;
  const ThesisHypothesis* thesis = nullptr; ///< thesis marks beside ours, if known
  std::string note;                         ///< beside the name, e.g. "fit over 3 warned targets"
};

/// A Markdown table like Table 3-2: "X" where a criterion matches, "-" where not; with the
/// thesis's marks beside ours (and "differs" flagged) when rows carry them.
std::string render_verdict_table(const std::vector<VerdictRow>& rows);

}  // namespace wristlab
