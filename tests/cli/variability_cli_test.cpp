// wristlab analyze-variability: recorded trials whose variance lies along the manifold give
// dV near 3; bad trial sets are refused with the file, line and column, and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/targets.hpp"
#include "wristlab/variability/ucm.hpp"

namespace wristlab {
namespace {

// Trials to targets at 0 and 90 deg (15 deg out), their ends spread along the null direction of
// the screen Jacobian at the mean end (z = +-0.01, +-0.02 rad), each on the path s(t) q_end.
std::string manifold_trials_csv() {
  std::ostringstream os;
  os.precision(17);
  os << "target_angle_deg,trial,time_s,alpha,beta,gamma\n";
  int id = 0;
  for (const double angle : {0.0, 90.0}) {
    const Eigen::Vector3d q = *posture_for_screen_point(0.0, make_target(angle, 15.0).screen);
    const Eigen::Vector3d e = null_direction(screen_jacobian(q));
    for (const double z : {0.01, -0.01, 0.02, -0.02}) {
      ++id;
      for (int k = 0; k <= 10; ++k) {
        const double s = k / 10.0;
        const Eigen::Vector3d p = s * (q + z * e);
        os << angle << ',' << id << ',' << 0.05 * k << ',' << p[0] << ',' << p[1] << ',' << p[2] << '\n';
      }
    }
  }
  return os.str();
}

std::string variability_config(const std::string& csv) {
  return "study = \"v\"\n[trials]\nfile = \"" + csv + "\"\n[ucm]\nbootstrap = 100\n";
}

TEST(CliAnalyzeVariability, ManifoldTrialsGiveDvNearThree) {
  test::TempDir dir;
  dir.write("t.csv", manifold_trials_csv());
  const std::string cfg = dir.write("v.toml", variability_config("t.csv"));
  const test::CommandResult r = test::run_cli("analyze-variability '" + cfg + "' --no-plots --out '" + dir.file("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir.file("out/summary.json")));
  const nlohmann::json& pooled = j["points"][0]["trials"]["pooled_end"];
  // The Jacobian at the mean of +-z pairs is the one e came from: dV = 3 up to the rounding of
  // the printed angles (17 digits) and of the sums.
  EXPECT_NEAR(pooled["dv"].get<double>(), 3.0, 1e-9);
  std::istringstream end(test::read_text(dir.file("out/variability-end.csv")));
  const CsvTable t = read_csv(end, "variability-end.csv");
  ASSERT_EQ(t.rows.size(), 3u);  // two targets and the pooled row
  EXPECT_EQ(t.rows[2][t.column("target_angle_deg")], "pooled");
  EXPECT_EQ(t.rows[2][t.column("trials")], "8");
  for (const char* f : {"variability.csv", "report.md", "report.html", "config.toml"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("out/") + f))) << f;
  // report.html carries the variability section's figure of dV at the end, drawn from the two
  // targets' points (an <svg> with the figure's title).
  const std::string html = test::read_text(dir.file("out/report.html"));
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("dV at the movement's end"), std::string::npos);
}

// Runs the command on a CSV derived from the good one and expects a one-line error with `needle`
// and no output folder.
void expect_trials_refused(const std::string& csv, const std::string& needle) {
  test::TempDir dir;
  dir.write("t.csv", csv);
  const std::string cfg = dir.write("v.toml", variability_config("t.csv"));
  const test::CommandResult r = test::run_cli("analyze-variability '" + cfg + "' --no-plots --out '" + dir.file("out") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out"))) << "something was written";
}

std::string replace_line(std::string text, int line, const std::string& with) {
  std::size_t a = 0;
  for (int k = 1; k < line; ++k) a = text.find('\n', a) + 1;
  const std::size_t b = text.find('\n', a);
  return text.replace(a, b - a, with);
}

// The lines first..last with their target angle replaced by `angle`.
std::string relabel(const std::string& text, int first, int last, const std::string& angle) {
  std::istringstream in(text);
  std::string out, l;
  for (int k = 1; std::getline(in, l); ++k) out += (k >= first && k <= last ? angle + l.substr(l.find(',')) : l) + '\n';
  return out;
}

TEST(CliAnalyzeVariability, BadTrialSetsAreRefusedWithFileLineAndColumn) {
  const std::string good = manifold_trials_csv();
  // One trial under an angle: only trial 1 (lines 2-12) at 45 deg.
  expect_trials_refused(relabel(good, 2, 12, "45"),
                        "t.csv:12 (data row 11), column 'target_angle_deg' (trial 1): target angle 45 deg has 1 trial");
  // A trial of the 90 deg target filed under 0 deg (trial 5 is the first at 90, lines 46-56).
  expect_trials_refused(relabel(good, 46, 56, "0"),
                        "t.csv:56 (data row 55), column 'target_angle_deg' (trial 5): this trial ends at target angle 90");
  // A trial under two angles.
  expect_trials_refused(replace_line(good, 3, "90,1,0.05,0,0,0"), "t.csv:3 (data row 2), column 'target_angle_deg'");
  // A missing sample, a non-finite one, time going back.
  expect_trials_refused(replace_line(good, 5, "0,1,0.15,0.1,,0.2"), "t.csv:5 (data row 4), column 'beta'");
  expect_trials_refused(replace_line(good, 6, "0,1,0.2,nan,0,0"), "t.csv:6 (data row 5), column 'alpha'");
  expect_trials_refused(replace_line(good, 7, "0,1,0.1,0,0,0"), "t.csv:7 (data row 6), column 'time_s': time 0.1 s does not increase");
}

TEST(CliAnalyzeVariability, StorageFileListGivesTheSameAsTheCsv) {
  // The CSV's eight trials written one per .sto file (radians, inDegrees=no): the same numbers.
  test::TempDir dir;
  std::istringstream in(manifold_trials_csv());
  const CsvTable t = read_csv(in, "trials");
  std::string files = "files = [";
  for (int id = 1; id <= 8; ++id) {
    std::ostringstream sto;
    sto << "version=1\nnColumns=4\ninDegrees=no\nendheader\ntime\talpha\tbeta\tgamma\n";
    std::string angle;
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      if (t.rows[r][1] == std::to_string(id)) {
        angle = t.rows[r][0];
        sto << t.rows[r][2] << '\t' << t.rows[r][3] << '\t' << t.rows[r][4] << '\t' << t.rows[r][5] << '\n';
      }
    const std::string name = "t" + std::to_string(id) + ".sto";
    dir.write(name, sto.str());
    files += (id > 1 ? ", " : "") + std::string("{file = \"") + name + "\", target_angle_deg = " + angle + "}";
  }
  dir.write("t.csv", manifold_trials_csv());
  const std::string a = dir.write("a.toml", variability_config("t.csv"));
  const std::string b = dir.write("b.toml", "study = \"v\"\n[trials]\n" + files + "]\n[ucm]\nbootstrap = 100\n");
  ASSERT_EQ(test::run_cli("analyze-variability '" + a + "' --no-plots --out '" + dir.file("a") + "'").exit_code, 0);
  const test::CommandResult r = test::run_cli("analyze-variability '" + b + "' --no-plots --out '" + dir.file("b") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::read_text(dir.file("a/variability-end.csv")), test::read_text(dir.file("b/variability-end.csv")));
  EXPECT_EQ(test::read_text(dir.file("a/variability.csv")), test::read_text(dir.file("b/variability.csv")));
}

TEST(CliAnalyzeVariability, ConfigNeedsExactlyOneSource) {
  test::TempDir dir;
  const std::string cfg = dir.write("v.toml", "study = \"v\"\n[trials]\ncount = 5\n");
  const test::CommandResult r = test::run_cli("analyze-variability '" + cfg + "' --no-plots");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exactly one of file, files and pointing (0 given)"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace wristlab
