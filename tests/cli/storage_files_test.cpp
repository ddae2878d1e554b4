// The command line reads and writes OpenSim Storage files (.sto, .mot) wherever it reads or
// writes CSV, by the file's extension.
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <sstream>

#include "test_support.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/table_file.hpp"

namespace wristlab {
namespace {

using test::run_cli;
using test::TempDir;

// States in degrees as OpenSim lays out a .mot file (name, keys, free text, endheader, tabs).
const std::string kStatesMot =
    "wrist states\n"
    "version=1\n"
    "nRows=3\n"
    "nColumns=10\n"
    "inDegrees=yes\n"
    "Units are S.I. units (second, meters, Newtons, ...)\n"
    "Angles are in degrees.\n"
    "endheader\n"
    "time\talpha\tbeta\tgamma\talpha_dot\tbeta_dot\tgamma_dot\talpha_ddot\tbeta_ddot\tgamma_ddot\n"
    "   0.000\t  30.0\t -10.0\t   5.0\t  20.0\t -40.0\t  10.0\t 100.0\t  50.0\t -25.0\n"
    "   0.010\t  45.0\t  15.0\t -12.0\t -60.0\t  30.0\t   0.0\t -80.0\t 200.0\t  40.0\n"
    "   0.020\t -60.0\t  20.0\t  25.0\t   0.0\t   0.0\t 120.0\t   0.0\t -90.0\t 300.0\n";

// The same states in radians as CSV, converted here: deg * pi / 180.
std::string states_csv() {
  const double deg[3][9] = {{30, -10, 5, 20, -40, 10, 100, 50, -25},
                            {45, 15, -12, -60, 30, 0, -80, 200, 40},
                            {-60, 20, 25, 0, 0, 120, 0, -90, 300}};
  std::string s = "time,alpha,beta,gamma,alpha_dot,beta_dot,gamma_dot,alpha_ddot,beta_ddot,gamma_ddot\n";
  for (int r = 0; r < 3; ++r) {
    s += format_double(0.01 * r);
    for (double d : deg[r]) {
      s += ',';
      s += format_double(d / 180.0 * std::numbers::pi);
    }
    s += '\n';
  }
  return s;
}

TEST(CliStorageFiles, InverseDynamicsOfAnOpenSimMotGivesTheTorquesOfTheEquivalentCsv) {
  TempDir dir;
  const std::string mot = dir.write("states.mot", kStatesMot);
  const std::string csv = dir.write("states.csv", states_csv());
  const auto a = run_cli("inverse-dynamics --params male --input '" + mot + "' --output '" + dir.file("a.csv") + "'");
  const auto b = run_cli("inverse-dynamics --params male --input '" + csv + "' --output '" + dir.file("b.csv") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const CsvTable ta = read_csv_file(dir.file("a.csv")), tb = read_csv_file(dir.file("b.csv"));
  ASSERT_EQ(ta.header, tb.header);
  ASSERT_EQ(ta.rows.size(), 3u);
  // The two conversions of degrees (here deg / 180 * pi, the reader's deg * (pi / 180)) may
  // differ by an ulp of an angle (~1e-15 rad at 5 rad/s^2); the torques change by about 1 N m
  // per rad (stiffness, gravity) and far less per rad/s or rad/s^2 (Table 2-3), so that moves
  // them by ~1e-15 N m: 1e-12 N m is well above it and far below any real difference.
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = ta.column("acceleration_alpha"); c < ta.header.size(); ++c)
      EXPECT_NEAR(ta.number(r, c), tb.number(r, c), 1e-12) << ta.header[c] << " row " << r;
}

TEST(CliStorageFiles, InverseDynamicsWritesStorageFilesReadableAgain) {
  TempDir dir;
  const std::string csv = dir.write("states.csv", states_csv());
  const auto r = run_cli("inverse-dynamics --params mean --input '" + csv + "' --output '" + dir.file("t.sto") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = test::read_text(dir.file("t.sto"));
  EXPECT_EQ(text.rfind("wristlab inverse-dynamics\nversion=1\nnRows=3\nnColumns=28\ninDegrees=no\n", 0), 0u) << text;
  const CsvTable sto = read_table_file(dir.file("t.sto"));
  const auto again = run_cli("inverse-dynamics --params mean --input '" + csv + "'");
  std::istringstream s(again.out);
  const CsvTable ref = read_csv(s, "stdout");
  ASSERT_EQ(sto.header, ref.header);
  for (std::size_t r2 = 0; r2 < 3; ++r2)
    for (std::size_t c = 0; c < ref.header.size(); ++c) EXPECT_EQ(sto.number(r2, c), ref.number(r2, c));
}

TEST(CliStorageFiles, OpenSimWristNamesNeedTheOption) {
  TempDir dir;
  std::string mot = kStatesMot;
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\talpha", "\tpro_sup"}, {"\tbeta", "\tflexion"}, {"\tgamma", "\tdeviation"}})
    for (std::size_t at = mot.find(from); at != std::string::npos; at = mot.find(from, at + to.size()))
      mot.replace(at, from.size(), to);
  const std::string file = dir.write("opensim.mot", mot);
  const auto without = run_cli("inverse-dynamics --input '" + file + "'");
  EXPECT_EQ(without.exit_code, 2);
  EXPECT_NE(without.err.find("missing column 'alpha'"), std::string::npos) << without.err;
  const auto with = run_cli("inverse-dynamics --params male --opensim-coordinates --input '" + file + "'");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  const auto plain = run_cli("inverse-dynamics --params male --input '" + dir.write("s.mot", kStatesMot) + "'");
  std::istringstream a(with.out), b(plain.out);
  const CsvTable ta = read_csv(a, "with"), tb = read_csv(b, "plain");
  EXPECT_EQ(ta.header, tb.header);
  EXPECT_EQ(ta.rows, tb.rows);  // the same file under other names
}

TEST(CliStorageFiles, SimulateWritesMotInDegreesAndReadsStoTorques) {
  TempDir dir;
  const std::string args = "simulate --params mean --end-deg 10,-15,5 --duration 0.2 --settle 0.1 --output ";
  ASSERT_EQ(run_cli(args + "'" + dir.file("s.csv") + "'").exit_code, 0);
  ASSERT_EQ(run_cli(args + "'" + dir.file("s.mot") + "'").exit_code, 0);
  EXPECT_NE(test::read_text(dir.file("s.mot")).find("\ninDegrees=yes\n"), std::string::npos);
  const CsvTable csv = read_csv_file(dir.file("s.csv")), mot = read_table_file(dir.file("s.mot"));
  ASSERT_EQ(csv.header, mot.header);
  ASSERT_EQ(csv.rows.size(), mot.rows.size());
  for (std::size_t r = 0; r < csv.rows.size(); r += 37)
    for (std::size_t c = 0; c < csv.header.size(); ++c)
      EXPECT_NEAR(mot.number(r, c), csv.number(r, c), 1e-12) << csv.header[c];  // through degrees: 1e-12 rad

  // A torque file as .sto gives the simulation of the same torques as CSV.
  const std::string tau = "time,tau_alpha,tau_beta,tau_gamma\n0,0.01,-0.02,-0.15\n0.1,0.02,0,-0.2\n";
  const std::string tau_sto =
      "torques\nversion=1\nnRows=2\nnColumns=4\nendheader\ntime\ttau_alpha\ttau_beta\ttau_gamma\n"
      "0\t0.01\t-0.02\t-0.15\n0.1\t0.02\t0\t-0.2\n";
  const auto a = run_cli("simulate --settle 0 --torque-file '" + dir.write("tau.csv", tau) + "'");
  const auto b = run_cli("simulate --settle 0 --torque-file '" + dir.write("tau.sto", tau_sto) + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(CliStorageFiles, MalformedStorageIsOneLineExitTwoNoOutput) {
  TempDir dir;
  std::string truncated = kStatesMot.substr(0, kStatesMot.rfind("   0.020"));
  const std::string file = dir.write("short.mot", truncated);
  const auto r = run_cli("inverse-dynamics --input '" + file + "' --output '" + dir.file("out.mot") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "wristlab: " + file + ":3: nRows=3 but the file has 2 data rows (lines 10-11)\n");
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.mot")));
  const std::string no_end = dir.write("noend.sto", "states\nversion=1\ninDegrees=no\n");
  const auto e = run_cli("inverse-dynamics --input '" + no_end + "'");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find(no_end + ": no 'endheader' line"), std::string::npos) << e.err;
}

TEST(CliVersion, NamesTheSolverLibraries) {
  const auto r = run_cli("--version");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind(std::string("wristlab ") + WRISTLAB_VERSION + "\n", 0), 0u) << r.out;
  for (const char* line : {"\nSUNDIALS 6.", "\nNLopt 2.", "\nIpopt 3.", "\nEigen 3.", "\ntoml++ 3.", "\nmatio 1.", "\nMPI"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << " in " << r.out;
}

}  // namespace
}  // namespace wristlab
