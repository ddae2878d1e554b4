#pragma once
/// \file recordings/pointing_study.hpp
/// The pointing-experiment study (Section 3.2.1 / 3.3.1): the sessions of every subject (read,
/// or the synthetic experiment predicted by a hypothesis and synthesized in memory), the
/// analysis of pointing_analysis.hpp, the Table 3-1 statistics and, for a synthetic study, the
/// closed-loop check, as a typed result. Its config is recordings/pointing_config.hpp; its
/// outputs recordings/pointing_report.hpp.

#include <cstdint>
#include <string>
#include <vector>

#include "wristlab/numerics/statistics.hpp"
#include "wristlab/recordings/pointing_config.hpp"

namespace wristlab {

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

/// The Table 3-1 statistics (mean and SD over subjects) of the subject fits that succeeded.
struct FitStatistics {
  Descriptive amplitude_deg, frequency_cycles_per_rev, phase_deg;
};
FitStatistics fit_statistics(const std::vector<SubjectPointingFit>& fits);

/// A finished study.
struct PointingStudyResult {
  PointingAnalysis analysis;
  FitStatistics subject_fits;                ///< of analysis.fits
  FitStatistics subject_fits_uncorrected;    ///< of analysis.fits_uncorrected
  std::vector<ClosedLoopCheck> closed_loop;  ///< synthetic only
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

/// Runs the study (synthesis in memory, or reading the files) and its statistics.
PointingStudyResult run_pointing_study(const PointingStudyConfig& c);

/// Writes one session as <stem>.csv (recording, in `format`), <stem>-targets.csv and
/// <stem>-trials.csv in `dir`; returns the recording's path.
std::string write_synthetic_pointing_session(const SyntheticPointingSession& s, const std::string& dir,
                                             const std::string& stem, RecordingFormat format,
                                             double noise_deg, std::uint64_t seed);

}  // namespace wristlab
