// The tremor commands (modes, frequency-response, tremor) and a tool in the other commands:
// CSV columns, the library's numbers, one-line errors with exit code 2.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "test_support.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/frequency_response.hpp"
#include "wristlab/model/modes.hpp"

namespace wristlab {
namespace {

using test::run_cli;
using test::TempDir;
using Vec = Eigen::Vector3d;

const char* kToolFile = R"(preset = "male"
[tool]
mass_kg = 0.25
com_m = [0.012, -0.085, 0.02]
inertia_kg_m2 = [[4e-4, 3e-5, -2e-5], [3e-5, 1e-4, 4e-5], [-2e-5, 4e-5, 3.6e-4]]
[orthosis]
K_bb = 0.4
)";

void expect_error(const test::CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CliModes, WritesTheLibrarysModesSortedByFrequency) {
  TempDir dir;
  const std::string out = dir.file("modes.csv");
  const auto r = run_cli("modes --params female --posture-deg 30,-20,10 --output '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("overdamped"), std::string::npos) << r.out;  // the readable table
  const CsvTable t = read_csv_file(out);
  EXPECT_EQ(t.header, (std::vector<std::string>{"mode", "natural_frequency_hz", "damping_ratio",
                                                "damped_frequency_hz", "undamped_frequency_hz", "shape_alpha",
                                                "shape_beta", "shape_gamma", "kind"}));
  const ModalAnalysis a = modal_analysis(linearize_at_rest(DynamicsModel(female_parameters()), Vec(30, -20, 10) * kDeg));
  ASSERT_EQ(t.rows.size(), a.modes.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(t.number(i, t.column("natural_frequency_hz")), a.modes[i].natural_frequency_hz);
    EXPECT_EQ(t.number(i, t.column("shape_beta")), a.modes[i].shape[1]);
    if (i > 0) {
      EXPECT_LE(t.number(i - 1, 1), t.number(i, 1));
    }
  }
}

TEST(CliModes, BadPosturesAndParametersAreRefused) {
  expect_error(run_cli("modes --posture-deg 0,95,0"), "--posture-deg: posture beta = 95 deg lies beyond +-90 deg");
  expect_error(run_cli("modes --posture-deg 190,0,0"), "beyond +-180 deg");
  expect_error(run_cli("modes --posture-deg nan,0,0"), "not a finite number");
  TempDir dir;
  const std::string bad = dir.write("bad.toml", "[tool]\nmass_kg = -1\n");
  expect_error(run_cli("modes --params '" + bad + "'"), "bad.toml:1:1: key 'tool': tool.mass_kg = -1 must not be negative");
}

TEST(CliFrequencyResponse, RowsPerFrequencyInputAndOutputWithTheLibrarysNumbers) {
  TempDir dir;
  const std::string out = dir.file("fr.csv");
  const auto r = run_cli("frequency-response --params mean --posture-deg 10,0,-5 --from-hz 1 --to-hz 10 --points 7 --output '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable t = read_csv_file(out);
  EXPECT_EQ(t.header, (std::vector<std::string>{"frequency_hz", "input", "output", "magnitude_deg_per_nm", "phase_deg"}));
  ASSERT_EQ(t.rows.size(), 7u * 3u * 4u);
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(mean_parameters()), Vec(10, 0, -5) * kDeg);
  const Eigen::Matrix3cd H = joint_receptance(lin, 10.0);
  // The last frequency, input gamma: rows gamma->alpha, ->beta, ->gamma, ->pointing.
  const std::size_t last = t.rows.size() - 4;
  EXPECT_EQ(t.rows[last][1], "gamma");
  EXPECT_EQ(t.rows[last][2], "alpha");
  EXPECT_NEAR(t.number(last, 3), std::abs(H(0, 2)) / kDeg, 1e-12 * std::abs(H(0, 2)) / kDeg);
  EXPECT_NEAR(t.number(last, 4), std::arg(H(0, 2)) / kDeg, 1e-9);
  EXPECT_EQ(t.rows[last + 3][2], "pointing");
  EXPECT_EQ(t.rows[last + 3][4], "");  // the pointing row has no phase
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    if (!t.rows[i][4].empty()) {
      EXPECT_GT(t.number(i, 4), -180.0);
      EXPECT_LE(t.number(i, 4), 180.0);
    }
}

TEST(CliFrequencyResponse, PlotAloneLeavesThePngAndNoTable) {
  if (test::run_command("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null").exit_code != 0)
    GTEST_SKIP() << "no matplotlib";
  TempDir dir;
  const std::string png = dir.file("bode.png");
  const auto r = run_cli("frequency-response --points 20 --plot '" + png + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // the table went to the plot, not to standard output
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_EQ(test::read_text(png).substr(1, 3), "PNG");
  EXPECT_FALSE(std::filesystem::exists(png + ".csv"));
}

TEST(CliFrequencyResponse, EmptyOrNonPositiveRangesAreRefused) {
  TempDir dir;
  const std::string out = dir.file("fr.csv");
  expect_error(run_cli("frequency-response --from-hz 5 --to-hz 5 --output '" + out + "'"), "--from-hz, --to-hz, --points");
  expect_error(run_cli("frequency-response --from-hz -1 --output '" + out + "'"), "not positive");
  expect_error(run_cli("frequency-response --points 1 --output '" + out + "'"), "at least 2 points");
  expect_error(run_cli("frequency-response --posture-deg 0,0,91 --output '" + out + "'"), "--posture-deg");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliTremor, ReportsTheSteadyStateBesideTheLinearPrediction) {
  TempDir dir;
  const std::string out = dir.file("tremor.csv");
  const auto r = run_cli("tremor --posture-deg 0,10,0 --amplitude-nm 0,0.002,0 --frequency-hz 8 --duration 1 --output '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("linear [deg]"), std::string::npos) << r.out;
  const CsvTable t = read_csv_file(out);
  EXPECT_EQ(t.header.front(), "time");
  EXPECT_EQ(t.header.back(), "tau_gamma");
  EXPECT_NEAR(t.number(t.rows.size() - 1, 0), 4.0, 1e-9);  // 3 s transient + 1 s
  const auto band = run_cli("tremor --band-hz 4,12 --seed 3 --duration 1 --transient 1");
  ASSERT_EQ(band.exit_code, 0) << band.err;
  EXPECT_NE(band.out.find("band 4-12 Hz"), std::string::npos) << band.out;
  expect_error(run_cli("tremor --band-hz 12,4"), "--band-hz: the band 12,4 Hz is empty");
  expect_error(run_cli("tremor --frequency-hz 0"), "must be positive");
  expect_error(run_cli("tremor --amplitude-nm 0,0,0"), "zero at every joint");
  expect_error(run_cli("tremor --duration -1"), "--duration");
}

// The mean hand with a 0.7 kg point tool 10 cm out: past the collapse (0.638 kg, docs/model.md),
// neutral is not a stable equilibrium (smallest eigenvalue of Kt about -0.06 N m/rad).
const char* kCollapsedFile = "preset = \"mean\"\n[tool]\nmass_kg = 0.7\ncom_m = [0, -0.10, 0]\n";

TEST(CliModes, PrintsTheStaticMarginAndKeepsTheUnstableRows) {
  TempDir dir;
  const std::string params = dir.write("collapsed.toml", kCollapsedFile);
  const auto r = run_cli("modes --params '" + params + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("unstable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("static margin: the rest posture (0.00, 0.00, 0.00) deg is not a stable equilibrium"),
            std::string::npos) << r.out;
  const auto stable = run_cli("modes --params mean");
  EXPECT_NE(stable.out.find("static margin: the rest posture (0.00, 0.00, 0.00) deg is a stable equilibrium"),
            std::string::npos) << stable.out;
}

TEST(CliFrequencyResponse, RefusesAnUnstableRestUnlessAllowedAndThenMarksTheTable) {
  TempDir dir;
  const std::string params = dir.write("collapsed.toml", kCollapsedFile);
  const std::string out = dir.file("fr.csv");
  const std::string cmd = "frequency-response --params '" + params + "' --points 5 --output '" + out + "'";
  expect_error(run_cli(cmd), "the rest posture (0.00, 0.00, 0.00) deg is not a stable equilibrium: the smallest "
                             "eigenvalue of the stiffness at rest Kt = K + K_o + dg/dq is -0.06");
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto r = run_cli(cmd + " --allow-unstable");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("UNSTABLE REST"), std::string::npos) << r.err;
  const std::string text = test::read_text(out);
  EXPECT_EQ(text.rfind("# UNSTABLE REST: the rest posture (0.00, 0.00, 0.00) deg is not a stable equilibrium", 0), 0u)
      << text;
  EXPECT_EQ(read_csv_file(out).rows.size(), 5u * 3u * 4u);  // the comment line is skipped
  // A stable rest has no such line.
  ASSERT_EQ(run_cli("frequency-response --points 5 --output '" + out + "'").exit_code, 0);
  EXPECT_EQ(test::read_text(out).rfind("frequency_hz,", 0), 0u);
}

TEST(CliTremor, RefusesAnUnstableRestAndAGrowingResponseUnlessAllowed) {
  TempDir dir;
  const std::string params = dir.write("collapsed.toml", kCollapsedFile);
  const std::string out = dir.file("tremor.csv");
  const std::string cmd = "tremor --params '" + params + "' --duration 2 --transient 1 --output '" + out + "'";
  expect_error(run_cli(cmd), "is not a stable equilibrium");
  EXPECT_FALSE(std::filesystem::exists(out));
  // Allowed, the hand falls away over the window: not called a steady state.
  const auto r = run_cli(cmd + " --allow-unstable");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("UNSTABLE REST"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NOT A STEADY STATE: the excursion keeps growing"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("steady state over"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(CliTool, InverseDynamicsAndSimulateUseTheToolAndOrthosis) {
  TempDir dir;
  const std::string params = dir.write("tool.toml", kToolFile);
  const std::string in = dir.write("in.csv",
                                   "alpha,beta,gamma,alpha_dot,beta_dot,gamma_dot,alpha_ddot,beta_ddot,gamma_ddot\n"
                                   "0.2,-0.1,0.15,1,-2,0.5,10,-5,8\n");
  const std::string out = dir.file("out.csv");
  ASSERT_EQ(run_cli("inverse-dynamics --params '" + params + "' --input '" + in + "' --output '" + out + "'").exit_code, 0);
  const CsvTable t = read_csv_file(out);
  const Parameters p = load_parameters_file(params);
  const Vec tau = inverse_dynamics_total(DynamicsModel(p), {0.2, -0.1, 0.15}, {1, -2, 0.5}, {10, -5, 8});
  EXPECT_EQ(t.number(0, t.column("total_beta")), tau[1]);
  EXPECT_NE(tau[1], inverse_dynamics_total(DynamicsModel(male_parameters()), {0.2, -0.1, 0.15}, {1, -2, 0.5}, {10, -5, 8})[1]);
  // A simulation with the tool rests at the start posture: its holding torque includes the tool.
  const std::string sim = dir.file("sim.csv");
  ASSERT_EQ(run_cli("simulate --params '" + params + "' --start-deg 10,-5,5 --end-deg 10,-5,5 --duration 0.2 --settle 0.2 --output '" + sim + "'").exit_code, 0);
  const CsvTable s = read_csv_file(sim);
  EXPECT_NEAR(s.number(s.rows.size() - 1, s.column("beta")), -5 * kDeg, 1e-9);
}

}  // namespace
}  // namespace wristlab
