// The synthetic pointing experiment end to end: closed loop against the generating hypothesis,
// the effect of the drift correction, recordings written and read back, config errors, CLI.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/recordings/pointing_report.hpp"
#include "wristlab/study/experiment.hpp"

namespace wristlab {
namespace {

std::string config_text(int subjects, double drift_start_sd, double drift_sd, const std::string& extra = "") {
  return "study = \"closed-loop\"\n[synthetic]\nseed = 11\ndrift_start_sd_deg = " + std::to_string(drift_start_sd) +
         "\ndrift_sd_deg = " + std::to_string(drift_sd) + "\n" + extra + "[spread]\ncount = " +
         std::to_string(subjects) + "\nseed = 3\n";
}

// Standard errors of A sin(B theta + C) fitted to n points of noise sigma with theta spread
// evenly over [0, 2 pi) (docs/pointing.md): the inverse Fisher information of (A, B, C) with
// E[sin^2] = E[cos^2] = 1/2, E[theta cos^2] = pi/2, E[theta^2 cos^2] = 2 pi^2 / 3.
struct Se { double a, b, c; };
Se standard_errors(double sigma, double n, double amplitude) {
  const double det = 2.0 * std::numbers::pi * std::numbers::pi / 3.0 * 0.5 - std::pow(std::numbers::pi / 2.0, 2);
  return {sigma * std::sqrt(2.0 / n), sigma * std::sqrt(0.5 / det / n) / amplitude,
          sigma * std::sqrt(2.0 * std::numbers::pi * std::numbers::pi / 3.0 / det / n) / amplitude};
}
// Four standard errors: a deviation this large has two-sided probability 6e-5 under the
// linearised Gaussian model; the outlier cut adds a downward amplitude bias of 1-3 SE.
constexpr double kAllowanceSe = 4.0;

TEST(PointingStudy, ClosedLoopRecoversTheGeneratingHypothesisFit) {
  const PointingStudyConfig c = parse_pointing_study(config_text(3, 8.0, 15.0), "t.toml", ".");
  const PointingStudyResult r = run_pointing_study(c);
  ASSERT_EQ(r.closed_loop.size(), 3u);
  for (const ClosedLoopCheck& k : r.closed_loop) {
    const Se se = standard_errors(k.recovered.rms_residual, static_cast<double>(k.n), k.reference.amplitude);
    EXPECT_NEAR(se.a, k.se_amplitude_deg, 1e-12);
    EXPECT_NEAR(se.c / kDeg, k.se_phase_deg, 1e-9);
    EXPECT_NEAR(k.recovered.amplitude, k.reference.amplitude, kAllowanceSe * se.a) << k.subject;
    EXPECT_NEAR(k.recovered.frequency, k.reference.frequency, kAllowanceSe * se.b) << k.subject;
    EXPECT_NEAR(std::remainder(k.recovered.phase - k.reference.phase, 2 * std::numbers::pi), 0.0,
                kAllowanceSe * se.c) << k.subject;
    // The noise seen is the injected one: 2 deg of PS variability (and little else).
    EXPECT_GT(k.recovered.rms_residual, 1.8);
    EXPECT_LT(k.recovered.rms_residual, 3.0);
  }
  // 800 outbound movements per subject (Figure 3-1), found and assigned by their labels; with
  // 0.1 deg sensor noise the 5 % speed threshold of a slow movement is near the noise's speed,
  // so now and then two movements merge (a missed trial, counted as such).
  std::size_t missed = 0;
  for (const SessionCounts& s : r.analysis.sessions) missed += s.trials_without_movement;
  EXPECT_EQ(r.analysis.movements.size() + missed, 2400u);
  EXPECT_LE(missed, 12u);  // at most 0.5 %
  // The interaction hypothesis's amplitude grows with radius, and speed plays no part in it.
  EXPECT_TRUE(r.analysis.radius.significant);
  EXPECT_FALSE(r.analysis.speed.significant);
}

TEST(PointingStudy, DriftCorrectionMatters) {
  // A strong drift (30 deg SD at the start and over a session): without the correction of
  // Figure 3-2 the fits leave the allowance; with it they stay.
  const PointingStudyConfig c = parse_pointing_study(config_text(2, 30.0, 30.0), "t.toml", ".");
  const PointingStudyResult r = run_pointing_study(c);
  for (std::size_t j = 0; j < r.closed_loop.size(); ++j) {
    const ClosedLoopCheck& k = r.closed_loop[j];
    EXPECT_TRUE(k.amplitude_ok && k.frequency_ok && k.phase_ok) << k.subject;
    const SineFit& u = r.analysis.fits_uncorrected[j].fit;
    const Se se = standard_errors(k.recovered.rms_residual, static_cast<double>(k.n), k.reference.amplitude);
    const bool within =
        std::abs(u.amplitude - k.reference.amplitude) <= kAllowanceSe * se.a &&
        std::abs(std::remainder(u.phase - k.reference.phase, 2 * std::numbers::pi)) <= kAllowanceSe * se.c;
    EXPECT_FALSE(within) << k.subject << ": uncorrected A " << u.amplitude << " C " << u.phase / kDeg;
    // The drift smears the curve over angle: more scatter about the fit.
    EXPECT_GT(u.rms_residual, k.recovered.rms_residual);
  }
}

TEST(PointingSynthesis, MovementsHitTheTargetsFromTheDriftedStart) {
  SyntheticPointingOptions o;
  o.endpoint_scatter_deg = 0.0;
  o.noise_deg = 0.0;
  o.ps_variability_deg = 0.0;
  o.repetitions = {2, 1};
  const auto h = make_hypothesis("interaction");
  const std::vector<PredictedCurve> curves = predict_curves(*h, mean_parameters(), o);
  const auto sessions = synthesize_pointing_subject(curves, o, 5);
  ASSERT_EQ(sessions.size(), 4u);
  double spread = 0.0;
  for (const SyntheticPointingSession& s : sessions) {
    const JointRecording& rec = s.session.recording;
    for (const SyntheticPointingTruth& t : s.truth) {
      const std::size_t end = static_cast<std::size_t>(std::ceil((t.start_s + t.duration_s) * o.sample_rate_hz)) + 1;
      const Eigen::Vector3d q(rec.q[0][end], rec.q[1][end], rec.q[2][end]);
      // On the target, Delta-PS as the hypothesis at the intrinsic angle phi + drift.
      EXPECT_LT(angle_between(pointing_direction(q), s.session.targets[t.target].target.direction), 1e-9);
      EXPECT_NEAR(q[0] - t.drift, curves[s.radius_deg == 15.0 ? 0 : 1](t.intrinsic_angle), 1e-12);
      spread = std::max(spread, std::abs(t.drift));
    }
  }
  EXPECT_GT(spread, 3.0 * kDeg);  // the drift is there
}

TEST(PointingSynthesis, RecordingsWrittenAndReadBackGiveTheSameMovements) {
  SyntheticPointingOptions o;
  o.repetitions = {1, 1};
  o.target_count = 8;
  const auto h = make_hypothesis("interaction");
  const auto sessions = synthesize_pointing_subject(predict_curves(*h, mean_parameters(), o), o, 9);
  test::TempDir dir;
  PointingOptions a;
  for (const RecordingFormat kind : {RecordingFormat::kJointAngles, RecordingFormat::kOrientations}) {
    const std::string format(spelling(kind));
    const SyntheticPointingSession& s = sessions[1];
    const std::string rec = write_synthetic_pointing_session(s, dir.path().string(), "s-" + format, kind, 0.05, 1);
    PointingSession back;
    back.label = s.session.label;
    back.recording = read_recording(rec);
    back.targets = read_pointing_targets(dir.file("s-" + format + "-targets.csv"));
    back.trials = read_pointing_trials(dir.file("s-" + format + "-trials.csv"), back.targets);
    const SessionExtraction x = extract_outbound_movements(s.session, "s", a);
    const SessionExtraction y = extract_outbound_movements(back, "s", a);
    ASSERT_EQ(x.outbound.size(), y.outbound.size()) << format;
    // Joint angles round-trip to the writer's precision. The orientation file carries its own
    // noise realisation (0.05 deg per sensor axis, against 0.1 deg per angle in memory), which
    // also moves the 5 %-speed segment ends: 0.3 deg, three times the sensor noise.
    const double tol_deg = format == "joint_angles" ? 1e-6 : 0.3;
    for (std::size_t i = 0; i < x.outbound.size(); ++i) {
      EXPECT_EQ(x.outbound[i].target, y.outbound[i].target);
      EXPECT_NEAR(x.outbound[i].measure.delta_ps / kDeg, y.outbound[i].measure.delta_ps / kDeg, tol_deg);
    }
  }
}

TEST(PointingStudy, ConfigErrorsNameFileLineAndKey) {
  const auto error = [](const std::string& text) {
    try {
      parse_pointing_study(text, "p.toml", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("study = \"x\"\n[synthetic]\nnoise_deg = -1\n[spread]\ncount = 2\n").find("p.toml:3"),
            std::string::npos);
  EXPECT_NE(error("study = \"x\"\n[synthetic]\nbogus = 1\n[spread]\n").find("bogus"), std::string::npos);
  EXPECT_NE(error("study = \"x\"\n[synthetic]\nhypothesis = \"nope\"\n[spread]\n").find("nope"), std::string::npos);
  EXPECT_NE(error("study = \"x\"\n[[subjects]]\nname = \"a\"\n").find("sessions"), std::string::npos);
  EXPECT_NE(error("study = \"x\"\n[synthetic]\nradii_deg = [15.0]\n[spread]\n").find("same length"),
            std::string::npos);
}

TEST(PointingCli, WritesFitsThatTheStudyReadsAndRefusesBadConfigs) {
  test::TempDir dir;
  const std::string cfg = dir.write("p.toml", config_text(2, 8.0, 15.0, "repetitions = [3, 2]\n"));
  const test::CommandResult r = test::run_cli("analyze-pointing " + cfg + " --out " + dir.file("out") + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ExperimentalFits f = load_experimental_fits(dir.file("out/subject_fits.csv"));
  EXPECT_EQ(f.subjects.size(), 2u);
  for (const char* name : {"movements.csv", "summary.json", "report.md", "mean_curve.csv", "config.toml",
                           "subject_fits_uncorrected.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("out/") + name))) << name;
  const std::string bad = dir.write("bad.toml", "study = \"x\"\n[analysis]\noutlier_sd = 0\n[synthetic]\n[spread]\n");
  const test::CommandResult e = test::run_cli("analyze-pointing " + bad + " --no-plots");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("bad.toml:3"), std::string::npos) << e.err;
  EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
}

}  // namespace
}  // namespace wristlab
