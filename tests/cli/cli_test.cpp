// The command line's contract: CSV in, CSV out, one-line errors with exit code 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "test_support.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/model/dynamics.hpp"

namespace wristlab {
namespace {

using test::run_cli;
using test::TempDir;

const std::string kHeader =
    "alpha,beta,gamma,alpha_dot,beta_dot,gamma_dot,alpha_ddot,beta_ddot,gamma_ddot";

void expect_one_line_error(const test::CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << "partial output: " << r.out;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CliInverseDynamics, WritesInputColumnsThenComponentsAtFullPrecision) {
  // Any column order, extra columns kept.
  const std::string in =
      "label,gamma,beta,alpha,alpha_dot,beta_dot,gamma_dot,alpha_ddot,beta_ddot,gamma_ddot\n"
      "a,-0.1,0.2,0.1,1,2,3,4,5,6\n";
  const test::CommandResult r = run_cli("inverse-dynamics --params male", in);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream s(r.out);
  const CsvTable t = read_csv(s, "out");
  ASSERT_EQ(t.header.size(), 10u + 18u);
  EXPECT_EQ(t.header[0], "label");
  EXPECT_EQ(t.header[10], "acceleration_alpha");
  EXPECT_EQ(t.header.back(), "total_gamma");
  EXPECT_EQ(t.rows[0][0], "a");
  const TorqueComponents expect = inverse_dynamics(DynamicsModel(male_parameters()), {0.1, 0.2, -0.1}, {1, 2, 3}, {4, 5, 6});
  // 17 significant digits round-trip exactly.
  EXPECT_EQ(t.number(0, t.column("total_alpha")), expect.total[0]);
  EXPECT_EQ(t.number(0, t.column("gravity_gamma")), expect.gravity[2]);
  EXPECT_EQ(t.number(0, t.column("velocity_product_beta")), expect.velocity_product[1]);
}

TEST(CliInverseDynamics, ApproximationAndParameterFileAreUsed) {
  TempDir dir;
  const std::string params = dir.write("p.toml", "preset = \"female\"\nK_aa_scale = 2\n");
  const std::string in = dir.write("in.csv", kHeader + "\n0.2,0.1,0.1,0,0,0,0,0,0\n");
  const std::string out = dir.file("out.csv");
  const auto r = run_cli("inverse-dynamics --params '" + params +
                         "' --approximation decoupled --input '" + in + "' --output '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable t = read_csv_file(out);
  Parameters p = female_parameters();
  p.K(0, 0) *= 2;
  EXPECT_EQ(t.number(0, t.column("stiffness_alpha")), 0.2 * p.K(0, 0));  // diagonal only
}

TEST(CliInverseDynamics, MalformedInputIsOneLineExitTwoNoOutput) {
  expect_one_line_error(run_cli("inverse-dynamics", "alpha,beta\n1,2\n"), "missing column 'gamma'");
  expect_one_line_error(run_cli("inverse-dynamics", kHeader + "\n0,0,0,0,0,0,0,0,0\n0,0,x,0,0,0,0,0,0\n"),
                        "<stdin>:3 (data row 2), column 'gamma': 'x' is not a number");
  expect_one_line_error(run_cli("inverse-dynamics", kHeader + "\n0,0,0,nan,0,0,0,0,0\n"),
                        "column 'alpha_dot': 'nan' is not finite");
  expect_one_line_error(run_cli("inverse-dynamics", ""), "empty file");
  expect_one_line_error(run_cli("inverse-dynamics", kHeader + "\n"), "no data rows");
  expect_one_line_error(run_cli("inverse-dynamics", kHeader + "\n0,0,0\n"), "3 columns, the header has 9");
  expect_one_line_error(run_cli("inverse-dynamics --params nobody", kHeader + "\n0,0,0,0,0,0,0,0,0\n"),
                        "not a preset");
  expect_one_line_error(run_cli("inverse-dynamics --approximation cubic", kHeader + "\n0,0,0,0,0,0,0,0,0\n"),
                        "unknown approximation 'cubic'");
  expect_one_line_error(run_cli("inverse-dynamics --input /nonexistent.csv"), "cannot open file");
}

TEST(CliInverseDynamics, NoPartialOutputFileOnError) {
  TempDir dir;
  const std::string in = dir.write("in.csv", kHeader + "\n0,0,0,0,0,0,0,0,0\n1,2,3,4,5,6,7,8,oops\n");
  const std::string out = dir.file("out.csv");
  const auto r = run_cli("inverse-dynamics --input '" + in + "' --output '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);  // no temp file
}

TEST(CliSimulate, PlannedMovementIsReproducedAndFeedsInverseDynamics) {
  TempDir dir;
  const std::string out = dir.file("sim.csv");
  const auto r = run_cli("simulate --params mean --end-deg 10,-15,5 --duration 0.5 --settle 0.5 --output '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable t = read_csv_file(out);
  ASSERT_EQ(t.rows.size(), 1001u);  // 1 ms samples over 1 s, both ends
  double worst = 0.0;
  for (std::size_t k = 0; k < t.rows.size(); ++k)
    for (const char* j : {"alpha", "beta", "gamma"})
      worst = std::max(worst, std::abs(t.number(k, t.column(j)) - t.number(k, t.column(std::string(j) + "_planned"))));
  EXPECT_LT(worst, 1e-6);  // the integrator tolerance, as in the library's round-trip test
  // The simulated states go back through inverse dynamics to the applied torques.
  const auto back = run_cli("inverse-dynamics --params mean --input '" + out + "'");
  ASSERT_EQ(back.exit_code, 0) << back.err;
  std::istringstream s(back.out);
  const CsvTable b = read_csv(s, "back");
  for (std::size_t k = 0; k < b.rows.size(); k += 97)
    for (const char* j : {"alpha", "beta", "gamma"})
      EXPECT_NEAR(b.number(k, b.column(std::string("total_") + j)), b.number(k, b.column(std::string("tau_") + j)), 1e-12);
}

TEST(CliSimulate, TorqueFileErrors) {
  TempDir dir;
  const std::string bad = dir.write("tau.csv", "time,tau_alpha,tau_beta,tau_gamma\n0,0,0,-0.2\n0,0,0,-0.2\n");
  expect_one_line_error(run_cli("simulate --torque-file '" + bad + "'"), "time must increase strictly");
  expect_one_line_error(run_cli("simulate"), "give either --end-deg");
  expect_one_line_error(run_cli("simulate --end-deg 1,2"), "");
}

TEST(CliSimulate, TorqueFileHoldsTheHandAtItsStaticTorque) {
  // Holding the static torque of a posture from that posture at rest keeps it there.
  TempDir dir;
  const Parameters p = mean_parameters();
  const Eigen::Vector3d q(0.1, -0.2, 0.15);
  const Eigen::Vector3d tau = static_torque(DynamicsModel(p), q);
  std::ostringstream f;
  f.precision(17);
  f << "time,tau_alpha,tau_beta,tau_gamma\n0," << tau[0] << ',' << tau[1] << ',' << tau[2] << "\n1,"
    << tau[0] << ',' << tau[1] << ',' << tau[2] << "\n";
  const std::string file = dir.write("tau.csv", f.str());
  const auto r = run_cli("simulate --torque-file '" + file + "' --settle 0 --start-deg " +
                         std::to_string(q[0] * 180 / M_PI) + "," + std::to_string(q[1] * 180 / M_PI) + "," +
                         std::to_string(q[2] * 180 / M_PI));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream s(r.out);
  const CsvTable t = read_csv(s, "out");
  // std::to_string keeps 6 decimals of a degree: the start is off by < 1e-8 rad, and so is the rest.
  EXPECT_NEAR(t.number(t.rows.size() - 1, t.column("beta")), q[1], 1e-7);
}

}  // namespace
}  // namespace wristlab
