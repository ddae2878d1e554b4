// Study config, runner and outputs, tested with small hypotheses registered here (not in
// hypotheses/): an exact sinusoid, one whose amplitude follows a parameter, one that fails on
// some targets, and one with options of its own.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <nlohmann/json.hpp>

#include "study_fixture.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/model/subject_sampling.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;
// Fits of exact sinusoids sampled without noise come back to round-off (see sine_fit_test).
constexpr double kExactFitTol = 1e-6;

// dPS = A sin(theta + C) exactly, A and C from options (defaults 5.9 deg and 131 deg).
class SineHypothesis : public Hypothesis {
 public:
  SineHypothesis(double a_deg, double c_deg) : a_(a_deg * kDeg), c_(c_deg * kDeg) {}
  Prediction predict(const Parameters&, const Target& t, const PredictionRequest&) const override {
    Prediction p;
    p.delta_ps = a_ * std::sin(t.angle_deg * kDeg + c_);
    p.posture = Eigen::Vector3d(p.delta_ps, -t.screen.x(), -t.screen.y());
    p.cost = p.delta_ps * p.delta_ps;
    p.pointing_error = 0.01 * kDeg;
    p.diagnostics["test_value"] = 1.0;
    return p;
  }

 private:
  double a_, c_;
};
struct SineOptions {
  double amplitude_deg = 5.9;
  double phase_deg = 131.0;
  template <class Fields>
  void fields(Fields& f) {
    f("amplitude_deg", amplitude_deg, Range{0.0, 90.0}, "deg", "amplitude");
    f("phase_deg", phase_deg, Range{0.0, 360.0}, "deg", "phase");
  }
};
const RegisterHypothesis kSine(declared_hypothesis<SineOptions>(
    "test_sine", "exact sinusoid (test)", SineOptions{}, [](const SineOptions& o) -> std::unique_ptr<Hypothesis> {
      return std::make_unique<SineHypothesis>(o.amplitude_deg, o.phase_deg);
    }));

// dPS = (1 deg N m/rad / K_aa) sin(2 theta): amplitude inversely proportional to K_aa.
class StiffnessHypothesis : public Hypothesis {
 public:
  Prediction predict(const Parameters& params, const Target& t, const PredictionRequest&) const override {
    Prediction p;
    p.delta_ps = kDeg / params.K(0, 0) * std::sin(2.0 * t.angle_deg * kDeg);
    return p;
  }
};
const RegisterHypothesis kStiffness(declared_hypothesis<NoOptions>(
    "test_stiffness", "amplitude 1/K_aa deg at 2 cycles/rev (test)", NoOptions{},
    [](const NoOptions&) -> std::unique_ptr<Hypothesis> { return std::make_unique<StiffnessHypothesis>(); }));

// Fails between 90 and 100 deg, throws at 180 deg, is NaN at 270 deg; otherwise 2 sin(theta).
class FlakyHypothesis : public Hypothesis {
 public:
  Prediction predict(const Parameters&, const Target& t, const PredictionRequest&) const override {
    if (t.angle_deg == 180.0) throw NumericalError("integrator gave up");
    Prediction p;
    p.delta_ps = 2.0 * kDeg * std::sin(t.angle_deg * kDeg);
    if (t.angle_deg >= 90.0 && t.angle_deg < 100.0) {
      p.status = PredictionStatus::kFailed;
      p.reason = "no convergence";
    }
    if (t.angle_deg == 270.0) p.delta_ps = std::nan("");
    // A little work, so that threads interleave.
    std::this_thread::sleep_for(std::chrono::microseconds(50 + static_cast<int>(t.angle_deg) % 7 * 30));
    return p;
  }
};
const RegisterHypothesis kFlaky(declared_hypothesis<NoOptions>(
    "test_flaky", "fails on some targets (test)", NoOptions{},
    [](const NoOptions&) -> std::unique_ptr<Hypothesis> { return std::make_unique<FlakyHypothesis>(); }));

using StudyTest = test::StudyConfigTest;

const std::string kMinimal = R"(study = "t"
[hypotheses]
run = ["test_sine"]
)";

TEST_F(StudyTest, MinimalConfigGetsTheDefaults) {
  const StudyConfig c = load_study_config(write("cfg.toml", kMinimal));
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.targets.count, 72);
  EXPECT_EQ(c.targets.radius_deg, 15.0);
  ASSERT_EQ(c.sweep.size(), 1u);
  EXPECT_EQ(c.sweep[0].label(), "base");
  EXPECT_EQ(c.sweep[0].parameters.K(0, 0), mean_parameters().K(0, 0));
  EXPECT_EQ(c.output_dir, (fs::path("results") / "t").string());
  EXPECT_EQ(c.experiment.subjects.size(), 10u);  // the project's Table 3-1 copy
  ASSERT_TRUE(c.thesis);
  EXPECT_EQ(c.hypotheses.size(), 1u);
  EXPECT_EQ(c.hypotheses[0].description, "exact sinusoid (test)");
}

TEST_F(StudyTest, ConfigErrorsNameFileLineColumnAndKey) {
  EXPECT_EQ(error_of("colour = 3\n" + kMinimal), "cfg.toml:1:1: unknown key 'colour' (valid: checks, comparison, description, estimate, fit, hypotheses, output, parameters, sensitivity, study, sweep, targets, threads, trials)");
  EXPECT_EQ(error_of(kMinimal + "[targets]\ncount = \"72\"\n"),
            "cfg.toml:5:9: key 'targets.count' must be an integer in [1, 3600]");
  EXPECT_EQ(error_of(kMinimal + "[targets]\nradius_deg = 0\n"),
            "cfg.toml:5:14: key 'targets.radius_deg' must be a number in [0.1, 60]");
  EXPECT_EQ(error_of(kMinimal + "[targets]\nradius = 15\n"),
            "cfg.toml:5:1: unknown key 'targets.radius' (valid: count, radius_deg)");
  EXPECT_EQ(error_of("study = \"t\"\n[hypotheses]\nrun = [\"test_sine\", \"nonexistent\"]\n").substr(0, 83),
            "cfg.toml:3:21: key 'hypotheses.run': unknown hypothesis 'nonexistent' (registered: ");
  EXPECT_EQ(error_of("study = \"t\"\n[hypotheses]\nrun = [\"test_sine\", \"test_sine\"]\n"),
            "cfg.toml:3:21: key 'hypotheses.run': 'test_sine' is listed twice");
  EXPECT_EQ(error_of("study = \"t\"\n[hypotheses]\n"),
            "cfg.toml:2:1: key 'hypotheses.run' is missing (the list of hypotheses to run)");
  EXPECT_EQ(error_of("[hypotheses]\nrun = [\"test_sine\"]\n"), "cfg.toml:1:1: missing key 'study' (the study's name)");
  EXPECT_EQ(error_of("study = \"a/b\"\n" + kMinimal.substr(kMinimal.find('\n') + 1)),
            "cfg.toml:1:9: key 'study' must be a name of letters, digits, '.', '_' or '-'");
  // The hypothesis checks its own options table.
  EXPECT_EQ(error_of(kMinimal + "[hypotheses.test_sine]\namplitude = 3\n"),
            "cfg.toml:5:1: unknown key 'hypotheses.test_sine.amplitude' (valid: amplitude_deg, phase_deg)");
  EXPECT_EQ(error_of(kMinimal + "[hypotheses.test_sine]\namplitude_deg = 100\n"),
            "cfg.toml:5:17: key 'hypotheses.test_sine.amplitude_deg' must be a number in [0, 90]");
  EXPECT_EQ(error_of(kMinimal + "[hypotheses.test_flaky]\n"),
            "cfg.toml:4:1: key 'hypotheses.test_flaky': options for a hypothesis that is not in hypotheses.run");
  // Parameters, through parameters_toml.
  EXPECT_EQ(error_of(kMinimal + "[parameters]\nK_xx = 1\n").substr(0, 50),
            "cfg.toml:5:1: unknown key 'parameters.K_xx' (valid");
  // Sweeps: unknown key, wrong value type, a point that is not a valid parameter set.
  EXPECT_EQ(error_of(kMinimal + "[sweep]\nK_zz_scale = [1, 2]\n").substr(0, 50),
            "cfg.toml:5:14: unknown key 'sweep.K_zz_scale' (val");
  EXPECT_EQ(error_of(kMinimal + "[sweep]\nK_aa_scale = [1, \"2\"]\n"),
            "cfg.toml:5:18: key 'sweep.K_aa_scale': every value must be a number");
  EXPECT_EQ(error_of(kMinimal + "[sweep]\nK_aa_scale = []\n"),
            "cfg.toml:5:14: key 'sweep.K_aa_scale' must be a non-empty array of numbers");
  EXPECT_EQ(error_of(kMinimal + "[sweep]\nK_aa_scale = [1, -2]\n"),
            "cfg.toml:5:18: sweep point {K_aa_scale = -2}: key 'parameters.K_aa_scale' must be a positive factor");
  EXPECT_EQ(error_of(kMinimal + "[sweep]\nkind = \"random\"\nK_aa = [1]\n"),
            "cfg.toml:5:8: key 'sweep.kind': 'random' is not one of grid, zip, monte_carlo or files");
  EXPECT_EQ(error_of(kMinimal + "[sweep]\nkind = \"zip\"\nK_aa = [1, 2]\nK_bb = [1]\n"),
            "cfg.toml:5:8: key 'sweep.kind': kind 'zip' needs lists of one length; 'sweep.K_aa' has 2 values, 'sweep.K_bb' has 1");
  EXPECT_EQ(error_of(kMinimal + "[sweep]\npreset = [\"male\", 3]\n"),
            "cfg.toml:5:19: key 'sweep.preset': every value must be a preset name (string)");
  // Fit and comparison.
  EXPECT_EQ(error_of(kMinimal + "[fit]\noffset = 1\n"), "cfg.toml:5:10: key 'fit.offset' must be true or false");
  EXPECT_EQ(error_of(kMinimal + "[fit]\nmin_frequency_cycles_per_rev = 2\nmax_frequency_cycles_per_rev = 1\n"),
            "cfg.toml:4:1: [fit] max_frequency_cycles_per_rev = 1 must be > min_frequency_cycles_per_rev = 2");
  EXPECT_EQ(error_of(kMinimal + "[comparison]\namplitude_ratio = 0.5\n"),
            "cfg.toml:5:19: key 'comparison.amplitude_ratio' must be a number in [1, 100]");
  const std::string missing = error_of(kMinimal + "[comparison]\nfits = \"nowhere.csv\"\n");
  EXPECT_NE(missing.find("nowhere.csv: cannot open experimental fits file (from "), std::string::npos) << missing;
  EXPECT_NE(missing.find("cfg.toml:5:8: key 'comparison.fits')"), std::string::npos) << missing;
  // TOML syntax.
  EXPECT_EQ(error_of("study = \"t\n").substr(0, 13), "cfg.toml:1:11");
}

TEST_F(StudyTest, FitsPathIsRelativeToTheConfigFile) {
  fs::create_directories(dir_ / "sub");
  fs::copy_file(fs::path(WRISTLAB_SOURCE_DIR) / "data" / "table-3-1-experimental-fits.csv", dir_ / "fits.csv");
  const StudyConfig c = load_study_config(write("sub/cfg.toml", kMinimal + "[comparison]\nfits = \"../fits.csv\"\n"));
  EXPECT_EQ(fs::path(c.fits_path), (dir_ / "sub" / ".." / "fits.csv").lexically_normal());
  EXPECT_EQ(c.experiment.subjects.size(), 10u);
}

TEST_F(StudyTest, GridSweepVariesTheFirstKeySlowestAndZipPairs) {
  const StudyConfig g = load_study_config(
      write("cfg.toml", kMinimal + "[sweep]\nK_aa_scale = [1, 3]\npreset = [\"male\", \"female\", \"mean\"]\n"));
  ASSERT_EQ(g.sweep.size(), 6u);
  EXPECT_EQ(g.sweep_keys, (std::vector<std::string>{"K_aa_scale", "preset"}));
  EXPECT_EQ(g.sweep[1].label(), "K_aa_scale = 1, preset = \"female\"");
  EXPECT_EQ(g.sweep[3].label(), "K_aa_scale = 3, preset = \"male\"");
  EXPECT_DOUBLE_EQ(g.sweep[3].parameters.K(0, 0), 3.0 * male_parameters().K(0, 0));
  EXPECT_DOUBLE_EQ(g.sweep[4].parameters.m, female_parameters().m);
  const StudyConfig z = load_study_config(
      write("cfg.toml", kMinimal + "[sweep]\nkind = \"zip\"\nK_aa = [1, 2]\nK_gg_scale = [1, 0.5]\n"));
  ASSERT_EQ(z.sweep.size(), 2u);
  EXPECT_DOUBLE_EQ(z.sweep[1].parameters.K(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(z.sweep[1].parameters.K(2, 2), 0.5 * mean_parameters().K(2, 2));
  // A sweep value replaces the same key of [parameters]; other overrides still apply.
  const StudyConfig r = load_study_config(
      write("cfg.toml", kMinimal + "[parameters]\nK_aa_scale = 10\nK_gg = 2\n[sweep]\nK_aa_scale = [2]\n"));
  EXPECT_DOUBLE_EQ(r.sweep[0].parameters.K(0, 0), 2.0 * mean_parameters().K(0, 0));
  EXPECT_DOUBLE_EQ(r.sweep[0].parameters.K(2, 2), 2.0);
}

TEST_F(StudyTest, ToolAndOrthosisAreSweptLikeAnyParameter) {
  // tool.mass_kg = [...] is a [sweep.tool] table in TOML; each point gets the base tool with
  // the swept entry replaced.
  const StudyConfig c = load_study_config(write("cfg.toml", kMinimal + R"(
[parameters.tool]
mass_kg = 0.1
com_m = [0, -0.1, 0]
[sweep]
tool.mass_kg = [0, 0.25]
orthosis.K_aa = [0, 0.5]
)"));
  ASSERT_EQ(c.sweep.size(), 4u);
  EXPECT_EQ(c.sweep_keys, (std::vector<std::string>{"tool.mass_kg", "orthosis.K_aa"}));
  EXPECT_EQ(c.sweep[3].label(), "tool.mass_kg = 0.25, orthosis.K_aa = 0.5");
  EXPECT_EQ(c.sweep[0].parameters.tool.mass_kg, 0.0);
  EXPECT_EQ(c.sweep[3].parameters.tool.mass_kg, 0.25);
  EXPECT_EQ(c.sweep[3].parameters.tool.com_m, Eigen::Vector3d(0, -0.1, 0));
  EXPECT_EQ(c.sweep[3].parameters.orthosis.K(0, 0), 0.5);
  EXPECT_EQ(c.sweep[2].parameters.orthosis.K(0, 0), 0.0);
  EXPECT_EQ(error_of(kMinimal + "[sweep]\ntool.weight = [1]\n").substr(0, 51),
            "cfg.toml:5:15: unknown key 'sweep.tool.weight' (val");
  // A point that breaks a rule names the point.
  EXPECT_NE(error_of(kMinimal + "[sweep]\ntool.mass_kg = [0.1, -1]\n").find("sweep point {tool.mass_kg = -1}"),
            std::string::npos);
}

TEST_F(StudyTest, ResolvedConfigReadsBackToTheSameStudy) {
  const StudyConfig a = load_study_config(write(
      "cfg.toml", kMinimal + "[hypotheses.test_sine]\nphase_deg = 10\n[targets]\ncount = 12\n[sweep]\nK_aa_scale = [1, 2]\n"));
  const StudyConfig b = parse_study_config(a.resolved_toml(), "resolved.toml", "");
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.targets.count, 12);
  EXPECT_EQ(b.sweep.size(), 2u);
  EXPECT_EQ(b.sweep[1].label(), a.sweep[1].label());
  EXPECT_EQ(b.hypotheses[0].options, a.hypotheses[0].options);
  EXPECT_EQ(b.fits_path, fs::absolute(a.fits_path).lexically_normal().string());
  EXPECT_EQ(b.output_dir, fs::absolute(a.output_dir).lexically_normal().string());
}

TEST_F(StudyTest, ExactSinusoidIsRecoveredAndMatchesTheExperiment) {
  const StudyConfig c = load_study_config(write("cfg.toml", kMinimal));
  const StudyResult r = run_study(c, {});
  ASSERT_EQ(r.points.size(), 1u);
  const HypothesisResult& h = r.points[0].hypotheses[0];
  ASSERT_EQ(h.targets.size(), 72u);
  EXPECT_EQ(h.targets[1].target.angle_deg, 5.0);
  EXPECT_NEAR(h.fit.amplitude, 5.9, kExactFitTol);
  EXPECT_NEAR(h.fit.frequency, 1.0, kExactFitTol);
  EXPECT_NEAR(h.fit.phase, 131.0 * kDeg, kExactFitTol);
  // 72 samples 5 deg apart include the crest only if it falls on a sample: 131 + 90k is not a
  // multiple of 5 away from 0 plus 4 deg... the largest sample is within 1 - cos(2.5 deg) of A.
  EXPECT_NEAR(h.peak_abs_delta_ps_deg, 5.9, 5.9 * (1.0 - std::cos(2.5 * kDeg)));
  EXPECT_TRUE(h.verdict.frequency && h.verdict.amplitude && h.verdict.phase);
  EXPECT_EQ(h.failed_targets, 0);
  EXPECT_NEAR(h.pointing_error_mean_deg, 0.01, 1e-12);
}

TEST_F(StudyTest, SweepChangesTheParametersEachPointSees) {
  const StudyConfig c = load_study_config(write(
      "cfg.toml", "study = \"s\"\n[hypotheses]\nrun = [\"test_stiffness\"]\n[sweep]\nK_aa_scale = [1, 2, 4]\n"));
  const StudyResult r = run_study(c, {});
  ASSERT_EQ(r.points.size(), 3u);
  const double a0 = 1.0 / mean_parameters().K(0, 0);  // [deg]
  for (std::size_t p = 0; p < 3; ++p) {
    const SineFit& f = r.points[p].hypotheses[0].fit;
    EXPECT_NEAR(f.amplitude, a0 / std::pow(2.0, static_cast<double>(p)), kExactFitTol) << p;
    EXPECT_NEAR(f.frequency, 2.0, kExactFitTol);
    EXPECT_FALSE(r.points[p].hypotheses[0].verdict.frequency);  // 2 cycles/rev: outside 2 SD
  }
}

TEST_F(StudyTest, FailingTargetsAreStatusesAndTheStudyCompletes) {
  const StudyConfig c = load_study_config(write(
      "cfg.toml", "study = \"f\"\n[hypotheses]\nrun = [\"test_flaky\", \"test_sine\"]\n"));
  const StudyResult r = run_study(c, {});
  const HypothesisResult& h = r.points[0].hypotheses[0];
  // 90 and 95 fail, 180 throws, 270 is NaN.
  EXPECT_EQ(h.failed_targets, 4);
  EXPECT_EQ(h.usable_targets, 68);
  EXPECT_EQ(h.targets[18].prediction.reason, "no convergence");
  EXPECT_EQ(h.targets[36].prediction.reason, "exception: integrator gave up");
  EXPECT_EQ(h.targets[54].prediction.status, PredictionStatus::kFailed);
  EXPECT_EQ(h.targets[54].prediction.reason, "non-finite prediction");
  // The fit uses the usable targets: an exact 2 sin(theta) still.
  EXPECT_NEAR(h.fit.amplitude, 2.0, kExactFitTol);
  EXPECT_NEAR(h.fit.phase, 0.0, kExactFitTol);
  EXPECT_EQ(r.points[0].hypotheses[1].failed_targets, 0);
}

// summary.json without the "run" object (timing and thread count).
std::string summary_without_run(const StudyConfig& c, const StudyResult& r) {
  nlohmann::json j = summary_json(c, r);
  j.erase("run");
  return j.dump();
}

TEST_F(StudyTest, OutputIsIdenticalForAnyThreadCount) {
  const StudyConfig c = load_study_config(write(
      "cfg.toml", "study = \"th\"\n[targets]\ncount = 36\n[hypotheses]\nrun = [\"test_flaky\", \"test_sine\", "
                  "\"test_stiffness\"]\n[sweep]\nK_aa_scale = [1, 3]\n"));
  StudyRunOptions one;
  one.threads = 1;
  const StudyResult r1 = run_study(c, one);
  const std::string csv1 = predictions_csv(c, r1), json1 = summary_without_run(c, r1);
  const std::string md1 = report_markdown(c, r1);
  for (int threads : {2, 3, 8}) {
    StudyRunOptions o;
    o.threads = threads;
    const StudyResult r = run_study(c, o);
    EXPECT_EQ(r.threads, threads);
    EXPECT_EQ(predictions_csv(c, r), csv1) << threads << " threads";
    EXPECT_EQ(summary_without_run(c, r), json1) << threads << " threads";
    EXPECT_EQ(report_markdown(c, r), md1) << threads << " threads";
  }
}

TEST_F(StudyTest, ProgressIsReportedUpToTheTotal) {
  const StudyConfig c = load_study_config(write("cfg.toml", "study = \"p\"\n[hypotheses]\nrun = [\"test_flaky\"]\n"));
  StudyRunOptions o;
  o.threads = 2;
  o.progress_interval_s = 0.001;
  std::vector<StudyProgress> seen;
  o.on_progress = [&](const StudyProgress& p) { seen.push_back(p); };
  run_study(c, o);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().done, 72u);
  EXPECT_EQ(seen.back().total, 72u);
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GE(seen[k].done, seen[k - 1].done);
}

TEST_F(StudyTest, OutputsAreCompleteAndParseable) {
  const StudyConfig c = load_study_config(write(
      "cfg.toml", "study = \"o\"\n[hypotheses]\nrun = [\"test_sine\", \"test_flaky\"]\n[sweep]\nK_aa_scale = [1, 2]\n"));
  const StudyResult r = run_study(c, {});
  const fs::path out = dir_ / "out";
  write_study_outputs(c, r, out.string());
  for (const char* f : kStudyOutputFiles) EXPECT_TRUE(fs::exists(out / f)) << f;
  // predictions.csv: exactly the issue's columns, one row per work item, read by the strict reader.
  const CsvTable t = read_csv_file((out / "predictions.csv").string());
  std::string header;
  for (const std::string& h : t.header) header += (header.empty() ? "" : ",") + h;
  EXPECT_EQ(header, kPredictionColumns);
  ASSERT_EQ(t.rows.size(), 2u * 2u * 72u);
  EXPECT_EQ(t.rows[72 * 3 + 18][t.column("status")], "failed");
  EXPECT_EQ(t.rows[72 * 3 + 18][t.column("hypothesis")], "test_flaky");
  EXPECT_EQ(t.rows[72 * 3 + 18][t.column("sweep_point")], "1");
  EXPECT_DOUBLE_EQ(t.number(72 * 3 + 18, t.column("target_angle_deg")), 90.0);
  EXPECT_NEAR(t.number(1, t.column("delta_ps_deg")), 5.9 * std::sin(136.0 * kDeg), 1e-12);
  // summary.json: the issue's shape.
  std::ifstream js(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j.at("study"), "o");
  ASSERT_EQ(j.at("sweep").size(), 2u);
  const nlohmann::json& pt = j.at("sweep")[1];
  EXPECT_EQ(pt.at("point").at("K_aa_scale"), 2.0);
  ASSERT_EQ(pt.at("hypotheses").size(), 2u);
  const nlohmann::json& h = pt.at("hypotheses")[0];
  EXPECT_EQ(h.at("name"), "test_sine");
  for (const char* k : {"amplitude_deg", "frequency_cycles_per_rev", "phase_deg", "offset_deg", "rms_residual_deg",
                        "r_squared"})
    EXPECT_TRUE(h.at("fit").at(k).is_number()) << k;
  EXPECT_NEAR(h.at("fit").at("phase_deg").get<double>(), 131.0, kExactFitTol);
  EXPECT_TRUE(h.at("peak_abs_delta_ps_deg").is_number());
  for (const char* k : {"frequency", "amplitude", "phase"}) EXPECT_TRUE(h.at("verdict").at(k).is_boolean()) << k;
  ASSERT_EQ(h.at("targets").size(), 72u);
  for (const char* k : {"angle_deg", "delta_ps_deg", "pointing_error_deg"})
    EXPECT_TRUE(h.at("targets")[5].at(k).is_number()) << k;
  EXPECT_EQ(h.at("targets")[5].at("status"), "ok");
  EXPECT_TRUE(pt.at("hypotheses")[1].at("targets")[54].at("delta_ps_deg").is_null());  // NaN -> null
  // What produced it.
  EXPECT_EQ(j.at("config").at("text"), c.text);
  EXPECT_EQ(j.at("wristlab_version"), WRISTLAB_VERSION);
  EXPECT_DOUBLE_EQ(pt.at("parameters").at("K_aa").get<double>(), 2.0 * mean_parameters().K(0, 0));
  EXPECT_TRUE(j.at("run").at("wall_seconds").is_number());
  EXPECT_EQ(j.at("experiment").at("subjects").size(), 10u);
  // report.md names each hypothesis and carries a Table 3-2 style table.
  std::ifstream md(out / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("| `test_sine` | X | X | X |"), std::string::npos) << report;
  EXPECT_NE(report.find("## Amplitude against the sweep"), std::string::npos);
  // config.toml reads back as a study.
  EXPECT_NO_THROW(load_study_config((out / "config.toml").string()));
}

// The CLI: a config error exits 2 with one line naming file, line and key, and writes nothing.
int run_cli(const std::string& args, const fs::path& err) {
  const std::string cmd = std::string(WRISTLAB_CLI_PATH) + " " + args + " 2> \"" + err.string() + "\" > /dev/null";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

TEST_F(StudyTest, CliConfigErrorWritesNothing) {
  const std::string cfg = write("cfg.toml", "study = \"x\"\n[targets]\ncount = -1\n[hypotheses]\nrun = [\"a\"]\n");
  const fs::path out = dir_ / "out";
  EXPECT_EQ(run_cli("run \"" + cfg + "\" --out \"" + out.string() + "\" --no-plots", dir_ / "err.txt"), 2);
  EXPECT_EQ(read_text(dir_ / "err.txt"),
            "wristlab: " + cfg + ":3:9: key 'targets.count' must be an integer in [1, 3600]\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(StudyTest, CliListsHypotheses) {
  EXPECT_EQ(run_cli("hypotheses", dir_ / "err.txt"), 0);
}

TEST_F(StudyTest, CliRunsTheDefaultStudyWhenItsHypothesesAreRegistered) {
  const std::string list = dir_ / "list.txt";
  const int rc = std::system((std::string(WRISTLAB_CLI_PATH) + " hypotheses > \"" + list + "\"").c_str());
  ASSERT_EQ(rc, 0);
  const std::string names = read_text(list);
  for (const char* n : {"work", "effort", "postural_effort", "potential_energy", "path_length", "interaction",
                        "coupled_interaction"})
    if (names.find(std::string(n) + " ") == std::string::npos) GTEST_SKIP() << "hypothesis '" << n << "' is not registered";
  const fs::path out = dir_ / "default";
  const std::string cfg = std::string(WRISTLAB_SOURCE_DIR) + "/configs/thesis-chapter3.toml";
  ASSERT_EQ(run_cli("run \"" + cfg + "\" --out \"" + out.string() + "\" --no-plots --threads 2", dir_ / "err.txt"), 0)
      << read_text(dir_ / "err.txt");
  std::ifstream js(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j.at("sweep")[0].at("hypotheses").size(), 7u);
  const CsvTable predictions = read_csv_file((out / "predictions.csv").string());
  EXPECT_EQ(predictions.rows.size(), 7u * 72u);
  // The default study is physically sound: no warning, no failure ([checks]).
  for (std::size_t i = 0; i < predictions.rows.size(); ++i)
    EXPECT_EQ(predictions.rows[i][predictions.column("status")], "ok") << i;
  for (const nlohmann::json& h : j.at("sweep")[0].at("hypotheses")) {
    EXPECT_EQ(h.at("warning_targets"), 0) << h.at("name");
    EXPECT_EQ(h.at("failed_targets"), 0) << h.at("name");
  }
}

}  // namespace
}  // namespace wristlab

namespace wristlab {
namespace {

TEST_F(StudyTest, MonteCarloSweepDrawsReproducibleSubjects) {
  const std::string mc = kMinimal + R"([sweep]
kind = "monte_carlo"
samples = 5
seed = 11
between_presets = true
[sweep.draws]
K_aa_scale = { distribution = "lognormal", median = 2.0, log_sd = 0.1 }
)";
  const StudyConfig a = load_study_config(write("mc.toml", mc));
  const StudyConfig b = load_study_config(write("mc2.toml", mc));
  ASSERT_EQ(a.sweep.size(), 5u);
  EXPECT_EQ(a.sweep_kind, SweepKind::kMonteCarlo);
  MonteCarloDesign d;
  d.samples = 5;
  d.seed = 11;
  d.between_presets = true;
  d.draws = {{"K_aa_scale", ParameterDraw::Kind::kLognormal, 2.0, 0.1}};
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(a.sweep[k].parameters.K, b.sweep[k].parameters.K);
    EXPECT_EQ(a.sweep[k].parameters.K, sample_subject(mean_parameters(), d, k).K);
    EXPECT_EQ(a.sweep[k].label(), "sample = " + std::to_string(k));
  }
  EXPECT_EQ(error_of(kMinimal + "[sweep]\nkind = \"monte_carlo\"\n[sweep.draws]\nK_aa = { distribution = \"gamma\" }\n"),
            "cfg.toml:7:25: key 'sweep.draws.K_aa.distribution': 'gamma' is not one of normal, lognormal, uniform");
  EXPECT_EQ(error_of(kMinimal + "[sweep]\nkind = \"monte_carlo\"\nsamples = 0\n"),
            "cfg.toml:6:11: key 'sweep.samples' must be an integer in [1, 1000000]");
}

TEST_F(StudyTest, MonteCarloDrawsToolAndOrthosisEntries) {
  // tool.mass_kg = {...} in [sweep.draws] is a [sweep.draws.tool] table; each subject draws it
  // as sample_subject() does with the flat key.
  const StudyConfig a = load_study_config(write("mc.toml", kMinimal + R"([parameters.tool]
com_m = [0, -0.1, 0]
[sweep]
kind = "monte_carlo"
samples = 4
seed = 3
[sweep.draws]
tool.mass_kg = { distribution = "uniform", low = 0.0, high = 0.3 }
orthosis.K_bb = { distribution = "uniform", low = 0.0, high = 1.0 }
)"));
  ASSERT_EQ(a.sweep.size(), 4u);
  MonteCarloDesign d;
  d.samples = 4;
  d.seed = 3;
  // Draws are taken in the order of the keys, as TOML tables keep them (sorted).
  d.draws = {{"orthosis.K_bb", ParameterDraw::Kind::kUniform, 0.0, 1.0},
             {"tool.mass_kg", ParameterDraw::Kind::kUniform, 0.0, 0.3}};
  Parameters base = mean_parameters();
  base.tool.com_m = Eigen::Vector3d(0, -0.1, 0);
  for (std::size_t k = 0; k < 4; ++k) {
    const Parameters expected = sample_subject(base, d, k);
    EXPECT_EQ(a.sweep[k].parameters.tool.mass_kg, expected.tool.mass_kg);
    EXPECT_EQ(a.sweep[k].parameters.orthosis.K(1, 1), expected.orthosis.K(1, 1));
    EXPECT_GT(a.sweep[k].parameters.tool.mass_kg, 0.0);
    EXPECT_LT(a.sweep[k].parameters.tool.mass_kg, 0.3);
  }
  EXPECT_NE(a.sweep[0].parameters.tool.mass_kg, a.sweep[1].parameters.tool.mass_kg);
}

TEST_F(StudyTest, StiffnessLimitsAreSweptAndDrawnByTheirEntries) {
  // [sweep.stiffness_limits] entries go on top of [parameters.stiffness_limits]; a point
  // without a base table turns the limits on with the defaults for the rest.
  const StudyConfig c = load_study_config(write("cfg.toml", kMinimal + R"(
[parameters.stiffness_limits]
width_deg = [8, 8, 8]
[sweep]
stiffness_limits.k_plus_beta = [5, 20]
)"));
  ASSERT_EQ(c.sweep.size(), 2u);
  EXPECT_EQ(c.sweep[1].label(), "stiffness_limits.k_plus_beta = 20");
  ASSERT_TRUE(c.sweep[1].parameters.stiffness_limits);
  EXPECT_EQ(c.sweep[1].parameters.stiffness_limits->k_plus, (std::vector<double>{10, 20, 10}));
  EXPECT_EQ(c.sweep[1].parameters.stiffness_limits->width_deg, (std::vector<double>{8, 8, 8}));
  const StudyConfig bare = load_study_config(write("b.toml", kMinimal + "[sweep]\nstiffness_limits.width_alpha_deg = [4]\n"));
  ASSERT_TRUE(bare.sweep[0].parameters.stiffness_limits);
  EXPECT_EQ(bare.sweep[0].parameters.stiffness_limits->width_deg, (std::vector<double>{4, 10, 10}));
  EXPECT_NE(error_of(kMinimal + "[sweep]\nstiffness_limits.k_plus_beta = [1, -1]\n")
                .find("sweep point {stiffness_limits.k_plus_beta = -1}"),
            std::string::npos);
  // Monte Carlo subjects keep the base's limits and may draw their entries.
  const StudyConfig mc = load_study_config(write("mc.toml", kMinimal + R"([parameters.stiffness_limits]
k_minus = [5, 5, 5]
[sweep]
kind = "monte_carlo"
samples = 3
[sweep.draws]
stiffness_limits.k_plus_gamma = { distribution = "uniform", low = 5.0, high = 15.0 }
)"));
  ASSERT_EQ(mc.sweep.size(), 3u);
  for (const SweepPoint& point : mc.sweep) {
    ASSERT_TRUE(point.parameters.stiffness_limits);
    EXPECT_EQ(point.parameters.stiffness_limits->k_minus, (std::vector<double>{5, 5, 5}));
    EXPECT_GT(point.parameters.stiffness_limits->k_plus[2], 5.0);
    EXPECT_LT(point.parameters.stiffness_limits->k_plus[2], 15.0);
  }
  EXPECT_NE(mc.sweep[0].parameters.stiffness_limits->k_plus[2], mc.sweep[1].parameters.stiffness_limits->k_plus[2]);
}

TEST_F(StudyTest, FileSweepLoadsOneParameterFilePerPoint) {
  write("s1.toml", "preset = \"male\"\n");
  write("s2.toml", "preset = \"female\"\nK_aa_scale = 2\n");
  const StudyConfig c = load_study_config(write("f.toml", kMinimal + "[sweep]\nkind = \"files\"\nfiles = [\"s1.toml\", \"s2.toml\"]\n"));
  ASSERT_EQ(c.sweep.size(), 2u);
  EXPECT_EQ(c.sweep[0].parameters.m, male_parameters().m);
  EXPECT_DOUBLE_EQ(c.sweep[1].parameters.K(0, 0), 2 * female_parameters().K(0, 0));
  const std::string e = error_of(kMinimal + "[sweep]\nkind = \"files\"\nfiles = [\"nope.toml\"]\n");
  EXPECT_NE(e.find("no such parameter file"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'sweep.files'"), std::string::npos) << e;
}

}  // namespace
}  // namespace wristlab
