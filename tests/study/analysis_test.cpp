// [sensitivity] and [estimate] of a study: elasticities of the whole pipeline against finite
// differences made by hand (and their convergence as h halves), the fit recovering known optima
// of test hypotheses registered here, config errors and outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "study_fixture.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/study/analysis.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/runner.hpp"
#include "wristlab/study/sensitivity.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;
// c in dPS = (c / K_aa) sin(theta + C): [deg N m / rad].
constexpr double kGain = 2.0;
// The phase of the test hypothesis: 100 deg times B_aa over the mean preset's B_aa.
constexpr double kPhaseAtMeanDeg = 100.0;

// dPS = (kGain deg / K_aa) sin(theta + C), C = 100 deg * B_aa / mean B_aa: amplitude 1/K_aa and
// phase proportional to B_aa, so that fits have known optima.
class InverseStiffnessHypothesis : public Hypothesis {
 public:
  Prediction predict(const Parameters& p, const Target& t, const PredictionRequest&) const override {
    Prediction out;
    const double phase = kPhaseAtMeanDeg * kDeg * p.B(0, 0) / mean_parameters().B(0, 0);
    out.delta_ps = kGain * kDeg / p.K(0, 0) * std::sin(t.angle_deg * kDeg + phase);
    return out;
  }
};
const RegisterHypothesis kInverse(declared_hypothesis<NoOptions>(
    "test_inverse_kaa", "amplitude 2 deg N m/rad / K_aa, phase 100 deg B_aa / mean (test)", NoOptions{},
    [](const NoOptions&) -> std::unique_ptr<Hypothesis> { return std::make_unique<InverseStiffnessHypothesis>(); }));

class StudyAnalysisTest : public test::StudyConfigTest {
 protected:
  // Sine amplitude of `hypothesis` with [parameters] `params` (TOML lines) on `targets` targets.
  HypothesisResult curve(const std::string& hypothesis, const std::string& params, int targets) {
    const StudyConfig c = load("study = \"hand\"\n[targets]\ncount = " + std::to_string(targets) +
                               "\n[hypotheses]\nrun = [\"" + hypothesis + "\"]\n[parameters]\n" + params + "\n");
    StudyRunOptions o;
    o.threads = 2;
    return run_study(c, o).points.at(0).hypotheses.at(0);
  }
};

const ElasticityRow& row(const SensitivityResult& s, const std::string& h, const std::string& p, FitQuantity q) {
  for (const ElasticityRow& r : s.rows)
    if (r.hypothesis == h && r.parameter == p && r.quantity == q) return r;
  throw std::runtime_error("no row " + h + " " + p);
}

std::string sensitivity_config(const std::string& hypothesis, const std::string& params, double h, int targets) {
  std::ostringstream os;
  os.precision(17);
  os << "study = \"s\"\n[targets]\ncount = " << targets << "\n[hypotheses]\nrun = [\"" << hypothesis
     << "\"]\n[sensitivity]\nparameters = [" << params << "]\nrelative_step = " << h << "\n";
  return os.str();
}

TEST_F(StudyAnalysisTest, SensitivityPointsAreTheBaseAndEachParameterAtOnePlusMinusH) {
  const StudyConfig c = load(sensitivity_config("test_inverse_kaa", "\"K_aa\", \"m\"", 0.02, 12));
  ASSERT_EQ(c.sweep.size(), 5u);
  const Parameters base = mean_parameters();
  EXPECT_EQ(c.sweep[0].label(), "base");
  EXPECT_DOUBLE_EQ(c.sweep[sensitivity_point(0, true)].parameters.K(0, 0), base.K(0, 0) * 1.02);
  EXPECT_DOUBLE_EQ(c.sweep[sensitivity_point(0, false)].parameters.K(0, 0), base.K(0, 0) * 0.98);
  EXPECT_DOUBLE_EQ(c.sweep[sensitivity_point(1, true)].parameters.m, base.m * 1.02);
  EXPECT_EQ(c.sweep[sensitivity_point(1, false)].parameters.K(0, 0), base.K(0, 0));
  // Defaults: every parameter but g, all four quantities, ElasticityOptions' step.
  const StudyConfig d = load("study = \"s\"\n[hypotheses]\nrun = [\"test_inverse_kaa\"]\n[sensitivity]\n");
  EXPECT_EQ(d.sensitivity->parameters.size(), parameter_fields().size() - 1);
  EXPECT_EQ(d.sensitivity->quantities.size(), 4u);
  EXPECT_EQ(d.sensitivity->options.relative_step, ElasticityOptions{}.relative_step);
  EXPECT_EQ(d.sweep.size(), 2 * d.sensitivity->parameters.size() + 1);
}

TEST_F(StudyAnalysisTest, ElasticityOfAnInverseLawIsItsExactCentralDifference) {
  // amplitude = c / K_aa: (1/(1+h) - 1/(1-h)) / 2h = -1 / (1 - h^2) exactly; phase does not depend
  // on K_aa and amplitude not on B_aa.
  const double h = 0.01;
  const StudyConfig c = load(sensitivity_config("test_inverse_kaa", "\"K_aa\", \"B_aa\"", h, 36));
  const StudyResult r = run_study(c);
  ASSERT_TRUE(r.analyses && r.analyses->sensitivity);
  const SensitivityResult& s = *r.analyses->sensitivity;
  constexpr double kFitTol = 1e-7;  // exact sinusoids are fitted to round-off (sine_fit_test)
  EXPECT_NEAR(row(s, "test_inverse_kaa", "K_aa", FitQuantity::kAmplitude).elasticity, -1.0 / (1.0 - h * h), kFitTol);
  EXPECT_NEAR(row(s, "test_inverse_kaa", "K_aa", FitQuantity::kPhase).elasticity, 0.0, kFitTol);
  EXPECT_NEAR(row(s, "test_inverse_kaa", "K_aa", FitQuantity::kFrequency).elasticity, 0.0, kFitTol);
  // Phase = 100 deg * B_aa / mean: linear, elasticity exactly 1.
  EXPECT_NEAR(row(s, "test_inverse_kaa", "B_aa", FitQuantity::kPhase).elasticity, 1.0, kFitTol);
  EXPECT_NEAR(row(s, "test_inverse_kaa", "B_aa", FitQuantity::kAmplitude).elasticity, 0.0, kFitTol);
}

TEST_F(StudyAnalysisTest, WholePipelineElasticitiesMatchHandMadeFiniteDifferences) {
  // The interaction hypothesis end to end, against studies run by hand at p (1 +- h) through
  // [parameters] *_scale, and against study/sensitivity.hpp's elasticities() on a study per call.
  const double h = 0.01;
  const int targets = 24;
  const StudyConfig c = load(sensitivity_config("interaction", "\"K_aa\", \"m\", \"K_ag\"", h, targets));
  const StudyResult r = run_study(c);
  ASSERT_TRUE(r.complete);
  const SensitivityResult& s = *r.analyses->sensitivity;
  const HypothesisResult base = curve("interaction", "preset = \"mean\"", targets);
  // The same studies by another route agree to the solver's reproducibility (bitwise in practice).
  constexpr double kSameRunTol = 1e-12;
  for (const std::string p : {"K_aa", "m", "K_ag"}) {
    const HypothesisResult up = curve("interaction", p + "_scale = 1.01", targets);
    const HypothesisResult down = curve("interaction", p + "_scale = 0.99", targets);
    for (FitQuantity q : {FitQuantity::kAmplitude, FitQuantity::kPeak, FitQuantity::kPhase}) {
      const double y0 = fit_quantity(base, q), yu = fit_quantity(up, q), yd = fit_quantity(down, q);
      const double by_hand = (yu - yd) / (2 * h * y0);
      EXPECT_NEAR(row(s, "interaction", p, q).elasticity, by_hand, kSameRunTol) << p << " " << to_string(q);
    }
  }
  // elasticities() of study/sensitivity.hpp, with a one-point study per evaluation.
  const OutputFunction f = [&](const Parameters& p) {
    StudyConfig one = load("study = \"one\"\n[targets]\ncount = " + std::to_string(targets) +
                           "\n[hypotheses]\nrun = [\"interaction\"]\n");
    one.sweep[0].parameters = p;
    const HypothesisResult hr = run_study(one).points.at(0).hypotheses.at(0);
    return std::vector<double>{fit_quantity(hr, FitQuantity::kAmplitude)};
  };
  const auto e = elasticities(f, mean_parameters(), {"K_aa", "m"}, {h});
  EXPECT_NEAR(row(s, "interaction", "K_aa", FitQuantity::kAmplitude).elasticity, e[0].values[0], kSameRunTol);
  EXPECT_NEAR(row(s, "interaction", "m", FitQuantity::kAmplitude).elasticity, e[1].values[0], kSameRunTol);
  // Stiffening PS reduces the kick-back: the amplitude falls about as 1/K_aa (Section 3.3.3).
  EXPECT_LT(row(s, "interaction", "K_aa", FitQuantity::kAmplitude).elasticity, -0.9);
}

TEST_F(StudyAnalysisTest, WholePipelineElasticityConvergesAsTheStepHalves) {
  // Central differences: e(h) = e + c h^2 + ..., so successive differences shrink by 4 as h halves.
  // The ratio is held within [3, 5]: a first-order (one-sided) error would give 2.
  std::vector<double> e;
  for (const double h : {0.08, 0.04, 0.02}) {
    const StudyConfig c = load(sensitivity_config("coupled_interaction", "\"K_aa\"", h, 24));
    const StudyResult r = run_study(c);
    e.push_back(row(*r.analyses->sensitivity, "coupled_interaction", "K_aa", FitQuantity::kAmplitude).elasticity);
  }
  const double d1 = e[0] - e[1], d2 = e[1] - e[2];
  ASSERT_NE(d2, 0.0);
  EXPECT_GT(d1 / d2, 3.0) << e[0] << " " << e[1] << " " << e[2];
  EXPECT_LT(d1 / d2, 5.0) << e[0] << " " << e[1] << " " << e[2];
}

// A fits CSV whose subjects have the given amplitudes and phases (frequencies 0.95 and 1.05 in
// turn: the default misfit scales are the subjects' SDs, which must not be 0).
std::string fits_csv(const std::vector<std::pair<double, double>>& amplitude_phase) {
  std::ostringstream os;
  os.precision(17);
  os << "subject,amplitude_deg,frequency_cycles_per_rev,phase_deg\n";
  int k = 0;
  for (const auto& [a, c] : amplitude_phase) {
    ++k;
    os << "s" << k << ',' << a << ',' << (k % 2 ? "1.05" : "0.95") << ',' << c << '\n';
  }
  return os.str();
}

std::string estimate_config(const std::string& against, const std::string& params, const std::string& quantities) {
  return "study = \"e\"\n[targets]\ncount = 36\n[hypotheses]\nrun = [\"test_inverse_kaa\"]\n"
         "[estimate]\nhypothesis = \"test_inverse_kaa\"\nagainst = \"" + against + "\"\nparameters = [" + params +
         "]\nquantities = [" + quantities + "]\nrelative_tolerance = 1e-9\n[comparison]\nfits = \"fits.csv\"\n";
}

TEST_F(StudyAnalysisTest, EstimateRecoversTheScaleThatMatchesTheMeanSubjectAmplitude) {
  // Subjects' mean amplitude 1.2 deg: c / (s K_aa) = 1.2 gives s = c / (1.2 K_aa).
  write("fits.csv", fits_csv({{1.0, 90}, {1.4, 110}}));
  const StudyConfig c = load(estimate_config("mean_subject_fit", "{ key = \"K_aa_scale\", initial = 1, lower = 0.2, upper = 10 }",
                                             "\"amplitude\""));
  const StudyResult r = run_study(c);
  ASSERT_TRUE(r.analyses && r.analyses->estimate);
  const EstimateResult& e = *r.analyses->estimate;
  ASSERT_EQ(e.outcomes.size(), 1u);
  const double expected = kGain / (1.2 * mean_parameters().K(0, 0));
  constexpr double kRecoverTol = 1e-5;  // relative; xtol 1e-9 and exact-fit amplitudes
  const EstimateOutcome& o = e.outcomes[0];
  EXPECT_NEAR(o.fit.best[0] / expected, 1.0, kRecoverTol) << o.fit.message;
  EXPECT_LT(o.fit.misfit, 1e-8);
  EXPECT_GT(o.fit.initial_misfit, 1.0);
  EXPECT_NEAR(o.model_at_best[0], 1.2, 1.2 * kRecoverTol);
  // The profile has its smallest value at its middle point, the optimum.
  const MisfitProfile& p = o.fit.profiles.at(0);
  const std::size_t mid = p.values.size() / 2;
  EXPECT_NEAR(p.values[mid], o.fit.best[0], 1e-12);
  for (std::size_t k = 0; k < p.misfit.size(); ++k) EXPECT_GE(p.misfit[k], p.misfit[mid]);
  // Each one-point study is counted: initial + optimisation + profile + the best.
  EXPECT_EQ(e.studies, static_cast<std::size_t>(1 + o.fit.evaluations + p.values.size() + 1));
}

TEST_F(StudyAnalysisTest, EstimatePerSubjectAndTwoParametersWithWrappedPhase) {
  // Two parameters (BOBYQA): K_aa_scale from the amplitude, B_aa_scale from the phase,
  // C = 100 deg * B_aa_scale (the fit reports C in [0, 360)). Subject 2's phase 5 deg is 365 deg:
  // from the start, 340 deg, the wrapped difference is -25 deg and the fit goes up to
  // B_aa_scale = 3.65; an unwrapped difference (335 deg) would lead it down to the bound 2.
  write("fits.csv", fits_csv({{0.8, 300}, {2.5, 5}}));
  const StudyConfig c = load(estimate_config("each_subject",
                                             "{ key = \"K_aa_scale\", lower = 0.1, upper = 10 }, "
                                             "{ key = \"B_aa_scale\", initial = 3.4, lower = 2, upper = 4 }",
                                             "\"amplitude\", \"phase\""));
  const StudyResult r = run_study(c);
  const EstimateResult& e = *r.analyses->estimate;
  ASSERT_EQ(e.outcomes.size(), 2u);
  const double k = mean_parameters().K(0, 0);
  constexpr double kRecoverTol = 1e-4;  // relative; BOBYQA to xtol 1e-9 on a quadratic-like bowl
  EXPECT_EQ(e.outcomes[0].target.label, "s1");
  EXPECT_NEAR(e.outcomes[0].fit.best[0] / (kGain / (0.8 * k)), 1.0, kRecoverTol);
  EXPECT_NEAR(e.outcomes[0].fit.best[1], 3.0, 3.0 * kRecoverTol);
  EXPECT_NEAR(e.outcomes[1].fit.best[0] / (kGain / (2.5 * k)), 1.0, kRecoverTol);
  EXPECT_NEAR(e.outcomes[1].fit.best[1], 3.65, 3.65 * kRecoverTol);
  EXPECT_EQ(e.outcomes[1].fit.profiles.size(), 2u);
}

TEST_F(StudyAnalysisTest, MisfitIsTheSumOfScaledSquaresWithPhaseWrapped) {
  EstimateSpec spec;
  spec.quantities = {FitQuantity::kAmplitude, FitQuantity::kPhase, FitQuantity::kFrequency, FitQuantity::kPeak};
  spec.amplitude_scale_deg = 0.5;
  spec.phase_scale_deg = 10;
  spec.frequency_scale_cycles_per_rev = 0.1;
  HypothesisResult h;
  h.fit.amplitude = 2.0;
  h.fit.frequency = 1.2;
  h.fit.phase = 355.0 * kDeg;
  h.peak_abs_delta_ps_deg = 2.5;
  const EstimateTarget data{"d", 1.5, 1.0, 5.0};
  // (0.5/0.5)^2 + (-10/10)^2 + (0.2/0.1)^2 + (1/0.5)^2 = 1 + 1 + 4 + 4
  EXPECT_NEAR(estimate_misfit(spec, data, h), 10.0, 1e-9);
  h.fit.status = SineFitStatus::kTooFewPoints;
  EXPECT_TRUE(std::isinf(estimate_misfit(spec, data, h)));
}

TEST_F(StudyAnalysisTest, MeanCurveTargetIsTheThesisFitOfTheMeanCurve) {
  const StudyConfig c = load("study = \"m\"\n[hypotheses]\nrun = [\"test_inverse_kaa\"]\n[estimate]\n"
                             "hypothesis = \"test_inverse_kaa\"\nagainst = \"mean_curve\"\n"
                             "parameters = [{ key = \"K_aa_scale\" }]\n");
  ASSERT_EQ(c.estimate->targets.size(), 1u);
  EXPECT_EQ(c.estimate->targets[0].amplitude_deg, c.thesis->numbers.at("experiment_mean_curve_amplitude_deg"));
  EXPECT_EQ(c.estimate->targets[0].phase_deg, c.thesis->numbers.at("experiment_mean_curve_phase_deg"));
  // Default scales: the subjects' SDs; default bounds of a *_scale key: FittedParameter's.
  EXPECT_EQ(c.estimate->amplitude_scale_deg, c.experiment.amplitude_deg.sd);
  EXPECT_EQ(c.estimate->parameters[0].lower, FittedParameter{}.lower);
  EXPECT_EQ(c.estimate->quantities, std::vector<FitQuantity>{FitQuantity::kAmplitude});
}

const std::string kRun = "study = \"t\"\n[hypotheses]\nrun = [\"test_inverse_kaa\"]\n";  // lines 1-3

TEST_F(StudyAnalysisTest, ConfigErrorsNameFileLineAndKey) {
  // [sensitivity] and [estimate] beside [sweep] are refused, at the table, naming the sweep's line.
  EXPECT_EQ(error_of(kRun + "[sweep]\nK_aa_scale = [1, 2]\n[sensitivity]\n"),
            "cfg.toml:6:1: key 'sensitivity' cannot be combined with [sweep] (line 4): the sensitivity makes "
            "its own sweep points around [parameters]; put the two in separate configs");
  EXPECT_EQ(error_of(kRun + "[estimate]\nhypothesis = \"test_inverse_kaa\"\nparameters = [{ key = \"K_aa_scale\" }]\n"
                            "[sweep]\nK_aa_scale = [1, 2]\n")
                .substr(0, 69),
            "cfg.toml:4:1: key 'estimate' cannot be combined with [sweep] (line 7)");
  EXPECT_EQ(error_of(kRun + "[sensitivity]\nparameters = [\"K_aa\", \"K_zz\"]\n").substr(0, 82),
            "cfg.toml:4:1: [sensitivity] parameters: 'K_zz' is not a parameter (m, l, I_Hx, I_H");
  EXPECT_EQ(error_of(kRun + "[sensitivity]\nparameters = [\"K_aa\", \"K_aa\"]\n"),
            "cfg.toml:5:23: key 'sensitivity.parameters': 'K_aa' is listed twice");
  EXPECT_EQ(error_of(kRun + "[sensitivity]\nrelative_step = 0.7\n"),
            "cfg.toml:5:17: key 'sensitivity.relative_step' must be a number in [1e-08, 0.5]");
  EXPECT_EQ(error_of(kRun + "[sensitivity]\nquantities = [\"amplitude\", \"gain\"]\n"),
            "cfg.toml:5:28: key 'sensitivity.quantities': 'gain' is not one of amplitude, frequency, phase or peak");
  EXPECT_EQ(error_of(kRun + "[sensitivity]\nstep = 0.1\n").substr(0, 44), "cfg.toml:5:1: unknown key 'sensitivity.step'");
  const std::string est = kRun + "[estimate]\nhypothesis = \"test_inverse_kaa\"\n";  // lines 4-5
  EXPECT_EQ(error_of(kRun + "[estimate]\nhypothesis = \"interaction\"\n"),
            "cfg.toml:5:14: key 'estimate.hypothesis': 'interaction' is not in hypotheses.run (test_inverse_kaa)");
  EXPECT_EQ(error_of(est), "cfg.toml:4:1: key 'estimate.parameters' is missing: it must be a non-empty array of "
                           "tables {key, initial, lower, upper}");
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_zz_scale\" }]\n").substr(0, 79),
            "cfg.toml:6:23: key 'estimate.parameters[0].key': unknown parameter 'K_zz_scale'");
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_aa_scale\", lower = 2, upper = 1 }]\n"),
            "cfg.toml:6:56: key 'estimate.parameters[0].upper' must be above lower");
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_aa_scale\", initial = 20 }]\n"),
            "cfg.toml:6:47: key 'estimate.parameters[0].initial' must lie within [lower, upper]");
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_aa\", lower = 0.1 }]\n").substr(0, 62),
            "cfg.toml:6:15: key 'estimate.parameters[0].upper' is missing (");
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_aa_scale\", start = 1 }]\n").substr(0, 62),
            "cfg.toml:6:37: unknown key 'estimate.parameters[0].start' (val");
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_aa_scale\" }]\nagainst = \"median\"\n"),
            "cfg.toml:7:11: key 'estimate.against': 'median' is not one of mean_subject_fit, each_subject or mean_curve");
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_aa_scale\" }]\nagainst = \"mean_curve\"\n[comparison]\nthesis = \"none\"\n")
                .substr(0, 112),
            "cfg.toml:7:11: key 'estimate.against': 'mean_curve' needs the number 'experiment_mean_curve_amplitude_deg' "
            "in th");
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_aa_scale\" }]\nmax_evaluations = 0\n"),
            "cfg.toml:7:19: key 'estimate.max_evaluations' must be an integer in [1, 100000]");
  // A bound that makes the parameters invalid (K not positive definite) is found before the run.
  EXPECT_EQ(error_of(est + "parameters = [{ key = \"K_aa_scale\", lower = 0, upper = 2 }]\n").substr(0, 87),
            "cfg.toml:6:15: key 'estimate.parameters[0]': lower values give an invalid parameter set");
}

TEST_F(StudyAnalysisTest, OutputsCarryTheElasticitiesAndTheEstimate) {
  write("fits.csv", fits_csv({{1.0, 90}, {1.4, 110}}));
  const StudyConfig c = load(estimate_config("mean_subject_fit", "{ key = \"K_aa_scale\", lower = 0.2, upper = 10 }",
                                             "\"amplitude\"") +
                             "[sensitivity]\nparameters = [\"K_aa\", \"m\"]\nquantities = [\"amplitude\", \"phase\"]\n");
  // The resolved config reads back to the same analyses.
  const StudyConfig back = parse_study_config(c.resolved_toml(), "resolved.toml", "");
  EXPECT_EQ(back.sweep.size(), c.sweep.size());
  EXPECT_EQ(back.sensitivity->quantities, c.sensitivity->quantities);
  EXPECT_EQ(back.estimate->parameters[0].upper, 10.0);
  EXPECT_EQ(back.estimate->amplitude_scale_deg, c.estimate->amplitude_scale_deg);

  const StudyResult r = run_study(c);
  const fs::path out = dir_ / "out";
  write_study_outputs(c, r, out.string());
  std::ifstream csv(out / "elasticities.csv");
  const CsvTable t = read_csv(csv, "elasticities.csv");
  ASSERT_EQ(t.rows.size(), 4u);  // 1 hypothesis x 2 parameters x 2 quantities
  EXPECT_EQ(t.header, (std::vector<std::string>{"hypothesis", "parameter", "quantity", "elasticity"}));
  std::ifstream est(out / "estimate.csv");
  const CsvTable te = read_csv(est, "estimate.csv");
  ASSERT_EQ(te.rows.size(), 1u);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  // Ranking: K_aa (elasticity -1) before m (0) for the amplitude.
  EXPECT_EQ(j["sensitivity"]["ranking"]["test_inverse_kaa"]["amplitude"][0]["parameter"], "K_aa");
  EXPECT_EQ(j["sensitivity"]["elasticities"].size(), 4u);
  EXPECT_EQ(j["estimate"]["results"][0]["best"]["K_aa_scale"].get<double>(), r.analyses->estimate->outcomes[0].fit.best[0]);
  const std::string md = [&] { std::ifstream f(out / "report.md"); std::stringstream s; s << f.rdbuf(); return s.str(); }();
  EXPECT_NE(md.find("## Local sensitivity"), std::string::npos);
  EXPECT_NE(md.find("## Parameter estimate"), std::string::npos);
  // Only the base point is shown among the results of a sensitivity study.
  EXPECT_EQ(md.find("Sweep point 1"), std::string::npos);
}

}  // namespace
}  // namespace wristlab
