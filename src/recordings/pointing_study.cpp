/// \file recordings/pointing_study.cpp
/// The pointing study: synthesis or reading, analysis, statistics, closed loop.

#include "wristlab/recordings/pointing_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "wristlab/common/error.hpp"
#include "wristlab/common/parallel_for.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/recordings/synthetic_protocol.hpp"

namespace wristlab {
namespace fs = std::filesystem;
namespace {

constexpr double kPi = std::numbers::pi;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Whether subject j's synthetic recordings are written ([synthetic] write_recordings).
bool writes_recordings(const PointingStudyConfig& c, std::size_t j) {
  return c.write_recordings == WriteRecordings::kAll || (c.write_recordings == WriteRecordings::kFirst && j == 0);
}

}  // namespace

FitStatistics fit_statistics(const std::vector<SubjectPointingFit>& fits) {
  std::vector<double> a, b, c;
  for (const SubjectPointingFit& f : fits)
    if (f.fit.ok()) a.push_back(f.fit.amplitude), b.push_back(f.fit.frequency), c.push_back(f.row().phase_deg);
  return {describe(a), describe(b), describe(c)};
}

PointingAnalysis analyze_pointing(const std::vector<std::string>& subjects,
                                  const std::vector<std::vector<PointingSession>>& sessions,
                                  const PointingOptions& options, int threads) {
  if (subjects.size() != sessions.size())
    throw InputError("analyze_pointing: one list of sessions per subject is needed");
  if (const std::string e = options.validate(); !e.empty()) throw InputError("pointing options: " + e);
  const std::size_t n = subjects.size();
  std::vector<std::vector<PointingMovement>> per(n);
  std::vector<std::vector<SessionCounts>> counts(n);
  std::vector<SubjectPointingFit> fits(n), fits_u(n);
  std::vector<std::string> errors(n);
  parallel_for(n, threads, [&](std::size_t j) {
    try {
      ExtractionBuffers buffers;  // reused by the subject's sessions
      for (const PointingSession& s : sessions[j]) {
        SessionExtraction e = extract_outbound_movements(s, subjects[j], options, buffers);
        counts[j].push_back({subjects[j], s.label, e.detected, e.outbound.size(), e.not_outbound,
                             e.trials_without_movement});
        for (PointingMovement& m : e.outbound) per[j].push_back(std::move(m));
      }
      std::vector<PointingMovement*> ptrs;
      for (PointingMovement& m : per[j]) ptrs.push_back(&m);
      fits_u[j] = fit_subject_movements(subjects[j], ptrs, options, false);
      fits[j] = fit_subject_movements(subjects[j], ptrs, options, true);
    } catch (const std::exception& e) {
      errors[j] = e.what();
    }
  });
  for (std::size_t j = 0; j < n; ++j)
    if (!errors[j].empty()) throw InputError("subject " + subjects[j] + ": " + errors[j]);
  PointingAnalysis a;
  a.subjects = subjects;
  for (std::size_t j = 0; j < n; ++j) {
    for (PointingMovement& m : per[j]) a.movements.push_back(std::move(m));
    for (const SessionCounts& c : counts[j]) a.sessions.push_back(c);
  }
  a.fits = std::move(fits);
  a.fits_uncorrected = std::move(fits_u);
  a.mean = mean_curve(a.movements, a.fits, options, true);
  a.mean_uncorrected = mean_curve(a.movements, a.fits_uncorrected, options, false);
  a.conditions = condition_fits(a.movements, a.fits, options);
  a.radius = amplitude_dependence(a.conditions, a.subjects, "radius", options);
  a.speed = amplitude_dependence(a.conditions, a.subjects, "speed", options);
  return a;
}

void sine_fit_standard_errors(double sigma, std::size_t n, double amplitude, double& se_a,
                              double& se_b, double& se_c) {
  const double rn = std::sqrt(static_cast<double>(std::max<std::size_t>(n, 1)));
  const double a = std::max(amplitude, 1e-12);
  se_a = sigma * std::sqrt(2.0) / rn;
  se_b = sigma * std::sqrt(6.0) / (kPi * a * rn);
  se_c = sigma * std::sqrt(8.0) / (a * rn);
}

SyntheticExperiment synthesize_experiment(const PointingStudyConfig& c) {
  if (!c.synthetic || !c.hypothesis) throw InputError(c.source + ": not a synthetic study");
  const std::size_t n = c.subjects.size();
  SyntheticExperiment x;
  x.curves.resize(n);
  x.sessions.resize(n);
  std::vector<std::string> errors(n);
  parallel_for(n, c.header.threads, [&](std::size_t j) {
    try {
      x.curves[j] = predict_curves(*c.hypothesis, c.subjects[j].parameters, c.synth);
      x.sessions[j] = synthesize_pointing_subject(x.curves[j], c.synth,
                                                  synthetic_subject_seed(c.synth.seed, j));
      const bool keep_true = c.format == RecordingFormat::kOrientations && writes_recordings(c, j);
      if (!keep_true)
        for (SyntheticPointingSession& s : x.sessions[j])
          for (auto& v : s.q_true) std::vector<double>().swap(v);
    } catch (const std::exception& e) {
      errors[j] = e.what();
    }
  });
  for (std::size_t j = 0; j < n; ++j)
    if (!errors[j].empty()) throw NumericalError("subject " + c.subjects[j].name + ": " + errors[j]);
  return x;
}

std::string write_synthetic_pointing_session(const SyntheticPointingSession& s, const std::string& dir,
                                             const std::string& stem, RecordingFormat format,
                                             double noise_deg, std::uint64_t seed) {
  const std::string rec = (fs::path(dir) / (stem + ".csv")).string();
  if (format == RecordingFormat::kOrientations) {
    if (s.q_true[0].size() != s.session.recording.size())
      throw InputError(rec + ": the noise-free angles were not kept for an orientation recording");
    SyntheticSession ss;
    ss.speed = s.session.speed;
    ss.recording = s.session.recording;
    ss.q_true = s.q_true;
    ProtocolOptions po;
    po.noise_deg = noise_deg;
    const OrientationRecording o = orientations_for_session(ss, po, seed);
    write_file_atomically(rec, [&](std::ostream& out) { write_orientation_recording(out, o); });
  } else {
    write_file_atomically(rec, [&](std::ostream& out) {
      write_joint_recording(out, s.session.recording, AngleUnit::kRadians);
    });
  }
  write_file_atomically((fs::path(dir) / (stem + "-targets.csv")).string(),
                        [&](std::ostream& out) { write_pointing_targets(out, s.session.targets); });
  write_file_atomically((fs::path(dir) / (stem + "-trials.csv")).string(), [&](std::ostream& out) {
    write_pointing_trials(out, s.session.trials, s.session.targets);
  });
  return rec;
}

PointingStudyResult run_pointing_study(const PointingStudyConfig& c) {
  PointingStudyResult r;
  std::vector<std::string> names;
  for (const PointingSubjectSpec& s : c.subjects) names.push_back(s.name);
  std::vector<std::vector<PointingSession>> sessions(c.subjects.size());
  SyntheticExperiment x;
  if (c.synthetic) {
    const auto t0 = std::chrono::steady_clock::now();
    x = synthesize_experiment(c);
    r.synthesis_seconds = seconds_since(t0);
    for (std::size_t j = 0; j < c.subjects.size(); ++j) {
      if (writes_recordings(c, j))
        for (std::size_t k = 0; k < x.sessions[j].size(); ++k)
          write_synthetic_pointing_session(x.sessions[j][k], (fs::path(c.output_dir) / "recordings").string(),
                                           names[j] + "-" + x.sessions[j][k].session.label, c.format,
                                           c.synth.noise_deg, synthetic_subject_seed(c.synth.seed + 1, j * 8 + k));
      for (SyntheticPointingSession& s : x.sessions[j]) sessions[j].push_back(s.session);
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (!c.synthetic) {
    for (std::size_t j = 0; j < c.subjects.size(); ++j)
      for (const PointingSessionSpec& p : c.subjects[j].sessions) {
        PointingSession s;
        s.label = p.label;
        s.speed = p.speed;
        s.recording = read_recording(p.recording, c.recording);
        s.targets = read_pointing_targets(p.targets);
        if (!p.trials.empty()) s.trials = read_pointing_trials(p.trials, s.targets);
        sessions[j].push_back(std::move(s));
      }
  }
  r.analysis = analyze_pointing(names, sessions, c.analysis, c.header.threads);
  r.analysis_seconds = seconds_since(t1);
  sessions.clear();

  // Closed loop: the same pipeline on the noise-free generating values.
  if (c.synthetic) {
    for (std::size_t j = 0; j < c.subjects.size(); ++j) {
      ClosedLoopCheck k;
      k.subject = names[j];
      std::vector<double> theta, y;
      for (const SyntheticPointingSession& s : x.sessions[j])
        for (const SyntheticPointingTruth& t : s.truth)
          theta.push_back(t.intrinsic_angle), y.push_back(t.predicted_delta_ps / kDeg);
      const std::vector<bool> keep = within_sd(y, c.analysis.outlier_sd);
      std::vector<double> tk, yk;
      for (std::size_t i = 0; i < y.size(); ++i)
        if (keep[i]) tk.push_back(theta[i]), yk.push_back(y[i]);
      double mean = 0.0;
      for (double v : yk) mean += v / static_cast<double>(yk.size());
      if (c.analysis.remove_bias)
        for (double& v : yk) v -= mean;
      k.reference = fit_sine(tk, yk, c.analysis.fit);
      k.recovered = r.analysis.fits[j].fit;
      k.n = r.analysis.fits[j].kept;
      k.sigma_deg = k.recovered.rms_residual;
      sine_fit_standard_errors(k.sigma_deg, k.n, k.reference.amplitude, k.se_amplitude_deg,
                               k.se_frequency, k.se_phase_deg);
      k.se_phase_deg /= kDeg;
      const double m = c.analysis.closed_loop_sigmas;
      k.amplitude_ok = std::abs(k.recovered.amplitude - k.reference.amplitude) <= m * k.se_amplitude_deg;
      k.frequency_ok = std::abs(k.recovered.frequency - k.reference.frequency) <= m * k.se_frequency;
      k.phase_ok = std::abs(std::remainder(k.recovered.phase - k.reference.phase, 2.0 * kPi)) / kDeg <=
                   m * k.se_phase_deg;
      for (const PredictedCurve& pc : x.curves[j]) k.curve_fits.push_back(pc.fit);
      r.closed_loop.push_back(k);
    }
  }

  r.subject_fits = fit_statistics(r.analysis.fits);
  r.subject_fits_uncorrected = fit_statistics(r.analysis.fits_uncorrected);
  return r;
}

}  // namespace wristlab
