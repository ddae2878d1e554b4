// The checks of a study's predictions ([checks]): an unstable start posture fails its sweep
// point, an unstable final posture and a pointing miss are warnings, the fit says how many
// warned targets it holds or leaves them out, and bad options are refused.
#include "wristlab/study/prediction_checks.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "study_fixture.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;

// A fixed final posture (options, deg) and pointing error; with `miss_first_quadrant`, the
// targets in [0, 90) deg miss by 5 deg and have Delta-PS 10 deg off the sine 2 sin(theta)
// the others follow.
struct FixedPostureOptions {
  double alpha_deg = 0.0, beta_deg = 0.0, gamma_deg = 0.0;
  bool miss_first_quadrant = false;
  template <class Fields>
  void fields(Fields& f) {
    f("alpha_deg", alpha_deg, Range{-90.0, 90.0}, "deg", "final alpha");
    f("beta_deg", beta_deg, Range{-90.0, 90.0}, "deg", "final beta");
    f("gamma_deg", gamma_deg, Range{-90.0, 90.0}, "deg", "final gamma");
    f("miss_first_quadrant", miss_first_quadrant, "miss the targets in [0, 90) deg");
  }
};
class FixedPostureHypothesis : public Hypothesis {
 public:
  explicit FixedPostureHypothesis(const FixedPostureOptions& o) : o_(o) {}
  Prediction predict(const Parameters&, const Target& t, const PredictionRequest&) const override {
    Prediction p;
    p.posture = Vec(o_.alpha_deg, o_.beta_deg, o_.gamma_deg) * kDeg;
    p.delta_ps = 2.0 * kDeg * std::sin(t.angle_deg * kDeg);
    p.pointing_error = 0.01 * kDeg;
    if (o_.miss_first_quadrant && t.angle_deg < 90.0) {
      p.pointing_error = 5.0 * kDeg;
      p.delta_ps += 10.0 * kDeg;
    }
    return p;
  }

 private:
  FixedPostureOptions o_;
};
const RegisterHypothesis kFixed(declared_hypothesis<FixedPostureOptions>(
    "test_fixed_posture", "a fixed final posture (test)", FixedPostureOptions{},
    [](const FixedPostureOptions& o) -> std::unique_ptr<Hypothesis> { return std::make_unique<FixedPostureHypothesis>(o); }));

using PredictionChecks = test::StudyConfigTest;

// The tool mass at which a point tool 10 cm out makes neutral unstable, from K and the
// closed-form gravity stiffness at neutral (-g L between PS and FE, L = m l + m_t d; see
// tests/model/static_stability_test.cpp): det(K + G(L)) = 0 solved for L.
double collapse_mass_kg(const Parameters& p, double distance_m) {
  const Eigen::Matrix3d& K = p.K;
  const double a = K(0, 0), b = K(0, 1), c = K(0, 2), d = K(1, 1), e = K(1, 2), f = K(2, 2);
  const double x = (c * e - std::sqrt(c * c * e * e + f * (a * (d * f - e * e) - c * c * d))) / f;
  return ((b - x) / p.g - p.m * p.l) / distance_m;
}
double closed_form_min_stiffness(const Parameters& p, double tool_kg, double distance_m) {
  Eigen::Matrix3d kt = p.K;
  kt(0, 1) = kt(1, 0) = p.K(0, 1) - p.g * (p.m * p.l + tool_kg * distance_m);
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(kt).eigenvalues()[0];
}

TEST_F(PredictionChecks, StartPastTheCollapseFailsItsSweepPointAndOnlyIt) {
  const double collapse = collapse_mass_kg(mean_parameters(), 0.10);  // 0.638 kg
  const double under = 0.99 * collapse, over = 1.01 * collapse;
  // 1 % under the collapse the start is stable by ~6e-3 N m/rad; the threshold is set below it
  // (the default, 0.01, would call it marginal).
  ASSERT_GT(closed_form_min_stiffness(mean_parameters(), under, 0.10), 1e-3);
  ASSERT_LT(closed_form_min_stiffness(mean_parameters(), over, 0.10), 0.0);
  const StudyConfig c = load("study = \"collapse\"\n[targets]\ncount = 4\n[hypotheses]\nrun = [\"test_fixed_posture\"]\n"
                             "[parameters.tool]\ncom_m = [0, -0.10, 0]\n[sweep]\ntool.mass_kg = [" +
                             std::to_string(under) + ", " + std::to_string(over) + "]\n"
                             "[checks]\nmin_static_stiffness_nm_per_rad = 1e-3\n");
  const StudyResult r = run_study(c, {});
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_TRUE(r.points[0].start.stable());
  EXPECT_FALSE(r.points[1].start.stable());
  const double tool_kg[2] = {c.sweep[0].parameters.tool.mass_kg, c.sweep[1].parameters.tool.mass_kg};
  for (int p = 0; p < 2; ++p)  // two eigensolvers of the same matrix: round-off
    EXPECT_NEAR(r.points[p].start.min_stiffness_nm_per_rad, closed_form_min_stiffness(mean_parameters(), tool_kg[p], 0.10),
                1e-12);
  const HypothesisResult& ok = r.points[0].hypotheses[0];
  const HypothesisResult& failed = r.points[1].hypotheses[0];
  EXPECT_EQ(ok.failed_targets + ok.warning_targets, 0);
  EXPECT_TRUE(ok.fit.ok());
  EXPECT_EQ(failed.failed_targets, 4);
  EXPECT_FALSE(failed.fit.ok());
  const std::string& reason = failed.targets[0].prediction.reason;
  EXPECT_NE(reason.find("start posture: the rest posture (0.00, 0.00, 0.00) deg is not a stable equilibrium"),
            std::string::npos) << reason;
  // The numbers are kept.
  EXPECT_NEAR(failed.targets[1].prediction.delta_ps, 2.0 * kDeg, 1e-15);
  const std::string md = report_markdown(c, r);
  EXPECT_NE(md.find("Every prediction of this point failed: the rest posture (0.00, 0.00, 0.00) deg is not a stable"),
            std::string::npos) << md;
}

TEST_F(PredictionChecks, UnstableFinalPostureIsAWarningAndTheFitSaysSo) {
  // With a 0.5 kg tool 10 cm out, neutral is stable (0.135 N m/rad) and (30, -30, -30) deg is
  // not (-0.07; tests/model/static_stability_test.cpp checks it against the potential's Hessian).
  const std::string base = "study = \"end\"\n[targets]\ncount = 8\n[parameters.tool]\nmass_kg = 0.5\ncom_m = [0, -0.10, 0]\n"
                           "[hypotheses]\nrun = [\"test_fixed_posture\", \"held\"]\n"
                           "[hypotheses.test_fixed_posture]\nalpha_deg = 30\nbeta_deg = -30\ngamma_deg = -30\n"
                           "[hypotheses.held]\nhypothesis = \"test_fixed_posture\"\nalpha_deg = 5\n";
  const StudyConfig c = load(base);
  const StudyResult r = run_study(c, {});
  const HypothesisResult& unstable = r.points[0].hypotheses[0];
  const HypothesisResult& held = r.points[0].hypotheses[1];
  EXPECT_EQ(unstable.warning_targets, 8);
  EXPECT_EQ(unstable.fitted_warning_targets, 8);
  EXPECT_EQ(unstable.failed_targets, 0);
  EXPECT_TRUE(unstable.fit.ok());
  const Prediction& pr = unstable.targets[0].prediction;
  EXPECT_EQ(pr.status, PredictionStatus::kWarning);
  EXPECT_LT(pr.diagnostics.at(kFinalStiffnessKey), 0.0);
  EXPECT_NE(pr.reason.find("final posture: the rest posture (30.00, -30.00, -30.00) deg is not a stable equilibrium"),
            std::string::npos) << pr.reason;
  EXPECT_EQ(held.warning_targets, 0);
  EXPECT_GT(held.targets[0].prediction.diagnostics.at(kFinalStiffnessKey), 0.01);
  // The report marks the fit and gives the first reason.
  const std::string md = report_markdown(c, r);
  EXPECT_NE(md.find("| `test_fixed_posture` (fit over 8 warned targets) |"), std::string::npos) << md;
  EXPECT_NE(md.find("- `test_fixed_posture` warned first at target 0.0 deg: final posture:"), std::string::npos) << md;
  const nlohmann::json j = summary_json(c, r);
  EXPECT_EQ(j.at("sweep")[0].at("hypotheses")[0].at("warning_targets"), 8);
  EXPECT_EQ(j.at("sweep")[0].at("start_posture").at("stable"), true);
  // Without the warned targets the fit has none left.
  const StudyResult without = run_study(load(base + "[checks]\nfit_warnings = false\n"), {});
  EXPECT_FALSE(without.points[0].hypotheses[0].fit.ok());
  EXPECT_EQ(without.points[0].hypotheses[0].fitted_warning_targets, 0);
  EXPECT_TRUE(without.points[0].hypotheses[1].fit.ok());
}

TEST_F(PredictionChecks, PointingMissBeyondTheLimitIsAWarningAndCanLeaveTheFit) {
  const std::string base = "study = \"miss\"\n[targets]\ncount = 72\n[hypotheses]\nrun = [\"test_fixed_posture\"]\n"
                           "[hypotheses.test_fixed_posture]\nmiss_first_quadrant = true\n";
  const StudyResult with = run_study(load(base), {});
  const HypothesisResult& h = with.points[0].hypotheses[0];
  EXPECT_EQ(h.warning_targets, 18);  // 0, 5, ..., 85 deg
  EXPECT_EQ(h.fitted_warning_targets, 18);
  EXPECT_EQ(h.targets[0].prediction.reason, "misses the target by 5.000 deg (max_pointing_error_deg = 3)");
  EXPECT_EQ(h.targets[18].prediction.status, PredictionStatus::kOk);
  EXPECT_GT(h.fit.rms_residual, 1.0);  // the warned targets are 10 deg off the sine
  // Left out of the fit, the others are an exact 2 sin(theta) (fits of exact sines: round-off,
  // tests/study/runner_test.cpp).
  const StudyResult without = run_study(load(base + "[checks]\nfit_warnings = false\n"), {});
  EXPECT_NEAR(without.points[0].hypotheses[0].fit.amplitude, 2.0, 1e-6);
  EXPECT_NEAR(without.points[0].hypotheses[0].peak_abs_delta_ps_deg, 2.0, 1e-12);
  EXPECT_EQ(without.points[0].hypotheses[0].warning_targets, 18);
  // A wider limit takes them back.
  const StudyResult wide = run_study(load(base + "[checks]\nmax_pointing_error_deg = 5.5\n"), {});
  EXPECT_EQ(wide.points[0].hypotheses[0].warning_targets, 0);
}

TEST_F(PredictionChecks, MissJustAboveAndBelowTheLimit) {
  const DynamicsModel m(mean_parameters());
  const StaticStability start = start_posture_stability(m);
  const PredictionCheckOptions o;
  for (const double miss : {2.99, 3.01}) {
    Prediction p;
    p.pointing_error = miss * kDeg;
    check_prediction(p, m, start, o);
    EXPECT_EQ(p.status, miss < 3.0 ? PredictionStatus::kOk : PredictionStatus::kWarning) << miss << ": " << p.reason;
  }
  // A failed prediction is left as it was; a warning keeps the hypothesis's own reason after ours.
  Prediction failed;
  failed.status = PredictionStatus::kFailed;
  failed.reason = "no convergence";
  failed.pointing_error = 10 * kDeg;
  check_prediction(failed, m, start, o);
  EXPECT_EQ(failed.reason, "no convergence");
  EXPECT_TRUE(failed.diagnostics.empty());
  Prediction spread;
  spread.status = PredictionStatus::kWarning;
  spread.reason = "solvers disagree";
  spread.pointing_error = 4 * kDeg;
  check_prediction(spread, m, start, o);
  EXPECT_EQ(spread.reason, "misses the target by 4.000 deg (max_pointing_error_deg = 3); solvers disagree");
}

TEST_F(PredictionChecks, BadOptionsAreRefusedWithFileLineAndKey) {
  const std::string base = "study = \"t\"\n[hypotheses]\nrun = [\"test_fixed_posture\"]\n[checks]\n";
  EXPECT_EQ(error_of(base + "max_pointing_error_deg = -1\n"),
            "cfg.toml:5:26: key 'checks.max_pointing_error_deg' must be a number in [0, 180]");
  EXPECT_EQ(error_of(base + "max_pointing_error_deg = nan\n"),
            "cfg.toml:5:26: key 'checks.max_pointing_error_deg' must be a number in [0, 180]");
  EXPECT_EQ(error_of(base + "min_static_stiffness_nm_per_rad = -0.5\n"),
            "cfg.toml:5:35: key 'checks.min_static_stiffness_nm_per_rad' must be a number in [0, 1e+06]");
  EXPECT_EQ(error_of(base + "min_static_stiffness_nm_per_rad = inf\n"),
            "cfg.toml:5:35: key 'checks.min_static_stiffness_nm_per_rad' must be a number in [0, 1e+06]");
  EXPECT_EQ(error_of(base + "fit_warnings = 1\n"), "cfg.toml:5:16: key 'checks.fit_warnings' must be true or false");
}

}  // namespace
}  // namespace wristlab
