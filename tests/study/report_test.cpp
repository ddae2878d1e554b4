// A study's outputs: the compact summary.json ([output] summary), its default by the number of
// sweep points, its refusal of bad values, and summary.json as the text of a nlohmann dump.
#include "wristlab/study/report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>

#include "study_fixture.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// dPS = 3 sin(theta) deg, with a diagnostic; fails (with a reason that needs escaping in JSON)
// at 90 deg and warns at 180 deg.
class ReportHypothesis : public Hypothesis {
 public:
  Prediction predict(const Parameters& params, const Target& t, const PredictionRequest&) const override {
    Prediction p;
    p.delta_ps = 3.0 * kDeg * std::sin(t.angle_deg * kDeg) * mean_parameters().K(0, 0) / params.K(0, 0);
    p.posture = Eigen::Vector3d(p.delta_ps, -t.screen.x(), -t.screen.y());
    p.diagnostics["iterations"] = 7.0;
    if (t.angle_deg == 90.0) {
      p.status = PredictionStatus::kFailed;
      p.reason = "no \"convergence\"\nat all";
    } else if (t.angle_deg == 180.0) {
      p.status = PredictionStatus::kWarning;
      p.reason = "slow";
    }
    return p;
  }
};
const RegisterHypothesis kReport(declared_hypothesis<NoOptions>(
    "test_report", "3 sin(theta), failing at 90 deg (report test)", NoOptions{},
    [](const NoOptions&) -> std::unique_ptr<Hypothesis> { return std::make_unique<ReportHypothesis>(); }));

using ReportTest = test::StudyConfigTest;

const std::string kStudy = R"(study = "r"
[hypotheses]
run = ["test_report"]
[targets]
count = 8
[sweep]
K_aa_scale = [1, 2]
)";

// A sweep of `points` points (K_aa_scale from 1 upwards).
std::string sweep_of(std::size_t points, const std::string& output = "") {
  std::string values;
  for (std::size_t k = 0; k < points; ++k) values += (k ? ", " : "") + std::to_string(1.0 + 0.01 * k);
  return "study = \"r\"\n" + output + "[hypotheses]\nrun = [\"test_report\"]\n[targets]\ncount = 1\n[sweep]\nK_aa_scale = [" +
         values + "]\n";
}

TEST_F(ReportTest, CompactSummaryKeepsFitsAndVerdictsAndOnlyTheTargetsNotOk) {
  const StudyConfig full = load(kStudy + "[output]\nsummary = \"full\"\n");
  const StudyConfig compact = load(kStudy + "[output]\nsummary = \"compact\"\n");
  ASSERT_EQ(full.summary, SummaryMode::kFull);
  ASSERT_EQ(compact.summary, SummaryMode::kCompact);
  StudyRunOptions o;
  o.threads = 1;
  const StudyResult r = run_study(full, o);
  const json jf = summary_json(full, r), jc = summary_json(compact, r);

  EXPECT_FALSE(jf.contains("summary"));  // a full summary is as it was before the compact mode
  EXPECT_EQ(jc.at("summary"), "compact");
  ASSERT_EQ(jc.at("sweep").size(), 2u);
  for (std::size_t p = 0; p < 2; ++p) {
    const json& hc = jc["sweep"][p]["hypotheses"][0];
    const json& hf = jf["sweep"][p]["hypotheses"][0];
    EXPECT_FALSE(hc.contains("targets"));
    EXPECT_EQ(hf.at("targets").size(), 8u);
    // Kept: everything of the point and the hypothesis but the targets, equal to the full summary's.
    for (const char* key : {"name", "fit", "peak_abs_delta_ps_deg", "verdict", "usable_targets", "failed_targets",
                            "pointing_error_mean_deg", "pointing_error_max_deg"})
      EXPECT_EQ(hc.at(key), hf.at(key)) << key;
    for (const char* key : {"point", "label", "parameters"})
      EXPECT_EQ(jc["sweep"][p].at(key), jf["sweep"][p].at(key)) << key;
    // The targets not ok (failed at 90, warned at 180 deg), as the full summary has them.
    ASSERT_EQ(hc.at("targets_not_ok").size(), 2u);
    EXPECT_EQ(hc["targets_not_ok"][0], hf["targets"][2]);
    EXPECT_EQ(hc["targets_not_ok"][0]["reason"], "no \"convergence\"\nat all");
    EXPECT_EQ(hc["targets_not_ok"][1], hf["targets"][4]);
    EXPECT_EQ(hc.at("failed_targets"), 1);
  }
  // Everything outside the sweep is the same (but the config's text, which says which).
  json a = jf, b = jc;
  a["config"].erase("text");
  b["config"].erase("text");
  a.erase("sweep");
  b.erase("sweep");
  b.erase("summary");
  EXPECT_EQ(a, b);
  // predictions.csv does not depend on the summary's extent.
  EXPECT_EQ(predictions_csv(full, r), predictions_csv(compact, r));
}

TEST_F(ReportTest, SummaryTextIsTheDumpOfItsOwnTree) {
  // Parsing and dumping again sorts every object's keys and re-formats every number: the text is
  // unchanged only if the writer put the keys in nlohmann's order and its digits are nlohmann's.
  for (const char* mode : {"full", "compact"}) {
    const StudyConfig c = load(kStudy + "[output]\nsummary = \"" + mode + "\"\n");
    StudyRunOptions o;
    o.threads = 1;
    const std::string text = summary_json_text(c, run_study(c, o));
    EXPECT_EQ(json::parse(text).dump(1), text) << mode;
  }
}

TEST_F(ReportTest, DefaultIsCompactAboveOneHundredSweepPoints) {
  EXPECT_EQ(kCompactSummaryAbovePoints, 100u);
  EXPECT_EQ(default_summary_mode(1), SummaryMode::kFull);
  EXPECT_EQ(load(sweep_of(100)).summary, SummaryMode::kFull);
  EXPECT_EQ(load(sweep_of(101)).summary, SummaryMode::kCompact);
  // The config's choice wins either way.
  EXPECT_EQ(load(sweep_of(101, "[output]\nsummary = \"full\"\n")).summary, SummaryMode::kFull);
  EXPECT_EQ(load(sweep_of(2, "[output]\nsummary = \"compact\"\n")).summary, SummaryMode::kCompact);
}

TEST_F(ReportTest, ReportSaysWhichSummaryAndHowToGetTheOther) {
  StudyRunOptions o;
  o.threads = 1;
  const StudyConfig full = load(kStudy);
  const std::string md_full = report_markdown(full, run_study(full, o));
  EXPECT_NE(md_full.find("- summary.json: full (every target of every sweep point; the default is compact for sweeps "
                         "of more than 100 points and full otherwise); `[output] summary = \"compact\"`"),
            std::string::npos)
      << md_full;
  const StudyConfig compact = load(sweep_of(101));
  const std::string md_compact = report_markdown(compact, run_study(compact, o));
  EXPECT_NE(md_compact.find("- summary.json: compact ("), std::string::npos);
  EXPECT_NE(md_compact.find("`[output] summary = \"full\"` writes every target"), std::string::npos);
}

TEST_F(ReportTest, MonteCarloReportGivesThePopulationsFits) {
  // test_report's dPS is 3 sin(theta) deg scaled by K_aa(mean) / K_aa(subject), so each sampled
  // subject's amplitude is known without the fit: the section's mean +- SD (min - max) of the
  // amplitudes must be those of 3 K_aa(mean) / K_aa(subject) over the subjects.
  const StudyConfig c = load(R"(study = "p"
[hypotheses]
run = ["test_report"]
[targets]
count = 8
[sweep]
kind = "monte_carlo"
samples = 4
seed = 5
[sweep.draws]
K_aa_scale = { distribution = "lognormal", median = 1.0, log_sd = 0.3 }
)");
  StudyRunOptions o;
  o.threads = 1;
  const std::string md = report_markdown(c, run_study(c, o));
  std::vector<double> a;
  for (const SweepPoint& p : c.sweep) a.push_back(3.0 * mean_parameters().K(0, 0) / p.parameters.K(0, 0));
  double mean = 0.0, ss = 0.0;
  for (double v : a) mean += v / static_cast<double>(a.size());
  for (double v : a) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / static_cast<double>(a.size() - 1));
  char cell[200];
  std::snprintf(cell, sizeof cell, "%.3f +- %.3f (%.3f - %.3f)", mean, sd, *std::min_element(a.begin(), a.end()),
                *std::max_element(a.begin(), a.end()));
  ASSERT_NE(md.find("## The population"), std::string::npos) << md;
  EXPECT_NE(md.find("| `test_report` | 4 | " + std::string(cell) + " | " + cell + " | 1.000 +- 0.000"),
            std::string::npos)
      << cell << "\n" << md;
  // A grid sweep has no such section.
  EXPECT_EQ(report_markdown(load(kStudy), run_study(load(kStudy), o)).find("## The population"), std::string::npos);
}

TEST_F(ReportTest, BadOutputValuesAreRefusedWithFileLineAndKey) {
  EXPECT_EQ(error_of(kStudy + "[output]\nsummary = \"short\"\n"),
            "cfg.toml:9:11: key 'output.summary': 'short' is not one of auto, full or compact");
  EXPECT_EQ(error_of(kStudy + "[output]\nsummary = true\n"),
            "cfg.toml:9:11: key 'output.summary' must be a string: one of auto, full or compact");
  EXPECT_EQ(error_of(kStudy + "[output]\nsumary = \"full\"\n"),
            "cfg.toml:9:1: unknown key 'output.sumary' (valid: folder, html, mat, summary, trajectories)");
  EXPECT_EQ(error_of("output = 3\n" + kStudy),
            "cfg.toml:1:10: key 'output' must be a table");
}

TEST_F(ReportTest, OutputTableGivesTheFolderAndTheResolvedConfigKeepsTheSummary) {
  const StudyConfig c = load(kStudy + "[output]\nfolder = \"out/here\"\nsummary = \"compact\"\n");
  EXPECT_EQ(fs::path(c.output_dir), dir_ / "out" / "here");
  EXPECT_EQ(fs::path(load("output = { folder = \"there\" }\n" + kStudy).output_dir), dir_ / "there");
  const StudyConfig back = parse_study_config(c.resolved_toml(), "resolved.toml", "");
  EXPECT_EQ(back.summary, SummaryMode::kCompact);
  EXPECT_EQ(back.output_dir, fs::absolute(c.output_dir).lexically_normal().string());
  // A default is written out as the mode it resolved to.
  EXPECT_EQ(parse_study_config(load(sweep_of(101)).resolved_toml(), "resolved.toml", "").summary,
            SummaryMode::kCompact);
}

TEST_F(ReportTest, WrittenSummaryIsTheTextWithANewline) {
  const StudyConfig c = load(kStudy + "[output]\nsummary = \"compact\"\n");
  StudyRunOptions o;
  o.threads = 1;
  const StudyResult r = run_study(c, o);
  write_study_outputs(c, r, (dir_ / "out").string());
  std::ifstream in(dir_ / "out" / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, summary_json_text(c, r) + "\n");
}

// report.html is report.md rendered: every heading of the Markdown (a section added to the
// writer later included) is a heading of the page, each hypothesis has its Delta-PS figure in the
// results' section, and [output] html = false writes no page (and says so in config.toml).
TEST_F(ReportTest, HtmlPageRendersEverySectionOfTheMarkdownWithTheFigures) {
  const StudyConfig c = load(kStudy);
  StudyRunOptions o;
  o.threads = 1;
  const StudyResult r = run_study(c, o);
  write_study_outputs(c, r, (dir_ / "html").string());
  std::ifstream in(dir_ / "html" / "report.html");
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string md = report_markdown(c, r);
  std::istringstream lines(md);
  int headings = 0;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("## ", 0) == 0) {
      ++headings;
      std::string text = line.substr(3);
      std::erase(text, '`');
      EXPECT_NE(page.find(text), std::string::npos) << text;
    }
  EXPECT_GE(headings, 2);
  std::size_t figures = 0;
  for (std::size_t k = page.find("<figure>"); k != std::string::npos; k = page.find("<figure>", k + 1)) ++figures;
  // A figure per hypothesis and sweep point (two points here), each in its point's section.
  EXPECT_EQ(figures, c.hypotheses.size() * c.sweep.size());
  const std::size_t point0 = page.find("id=\"sweep-point-0"), point1 = page.find("id=\"sweep-point-1");
  ASSERT_NE(point1, std::string::npos);
  EXPECT_LT(point0, page.find("<figure>"));
  EXPECT_LT(page.find("<figure>"), point1);
  EXPECT_LT(point1, page.rfind("<figure>"));

  const StudyConfig off = load(kStudy + "[output]\nhtml = false\n");
  EXPECT_FALSE(off.html);
  write_study_outputs(off, r, (dir_ / "no-html").string());
  EXPECT_TRUE(fs::exists(dir_ / "no-html" / "report.md"));
  EXPECT_FALSE(fs::exists(dir_ / "no-html" / "report.html"));
  EXPECT_FALSE(parse_study_config(off.resolved_toml(), "resolved.toml", "").html);
}

}  // namespace
}  // namespace wristlab
