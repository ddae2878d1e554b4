// The column mapping, .mat files and resampling on the command line: analyze-torques,
// inverse-dynamics and simulate --torque-file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "test_support.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/table_file.hpp"

namespace wristlab {
namespace {

using test::run_cli;
using test::TempDir;

std::string data(const std::string& path) { return std::string(WRISTLAB_SOURCE_DIR) + "/tests/data/" + path; }

void expect_refused(const test::CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CliColumnMapping, AnalyzeTorquesReadsAFullBodyModelsArmWithSide) {
  TempDir dir;
  const std::string mot = data("opensim/subject02_running_ik.mot");
  const auto r = run_cli("analyze-torques --no-plots --recording '" + mot + "' --opensim-coordinates --side r --out '" +
                         dir.file("named") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The same columns named by hand: the same movements.csv.
  const auto by_hand = run_cli("analyze-torques --no-plots --recording '" + mot +
                               "' --columns alpha=pro_sup_r,beta=wrist_flex_r,gamma=wrist_dev_r --out '" +
                               dir.file("columns") + "'");
  ASSERT_EQ(by_hand.exit_code, 0) << by_hand.err;
  EXPECT_EQ(test::read_text(dir.file("named/movements.csv")), test::read_text(dir.file("columns/movements.csv")));
  EXPECT_NE(test::read_text(dir.file("named/config.toml")).find("side = 'r'"), std::string::npos);
}

TEST(CliColumnMapping, RefusesMeaninglessMappingsNamingThem) {
  TempDir dir;
  const std::string csv = data("mat/recording.csv");
  const std::string run = "analyze-torques --no-plots --recording '" + csv + "' --out '" + dir.file("o") + "' ";
  expect_refused(run_cli(run + "--side r"), "--side r needs --opensim-coordinates");
  expect_refused(run_cli(run + "--opensim-coordinates --side x"), "--side x: r or l");
  expect_refused(run_cli(run + "--signs beta=2"), "signs.beta = 2: a sign is +1 or -1");
  expect_refused(run_cli(run + "--offsets-deg alpha=inf"), "--offsets-deg: alpha=inf is not a finite number");
  expect_refused(run_cli(run + "--columns alpha=x,beta=x"), "columns.alpha and columns.beta both name column 'x'");
  expect_refused(run_cli(run + "--columns alpha=beta,alpha=gamma"), "--columns: 'alpha' is given twice");
  expect_refused(run_cli(run + "--columns delta=x"), "--columns: 'delta' is not one of time, alpha, beta, gamma");
  expect_refused(run_cli(run + "--columns alpha=ps"), "columns.alpha names column 'ps', which the table does not have");
  expect_refused(run_cli(run + "--resample-hz -5"), "--resample-hz -5: a rate >= 0 Hz");
  EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
}

TEST(CliColumnMapping, InverseDynamicsReadsAndWritesMatFiles) {
  TempDir dir;
  // States under other names, as CSV and (through the command) as .mat.
  const std::string states =
      "time,ps,fe,rud,ps_dot,fe_dot,rud_dot,ps_ddot,fe_ddot,rud_ddot\n"
      "0,0.5,-0.2,0.1,1,-2,0.5,10,5,-3\n0.01,0.6,-0.1,0.05,-1,2,0,-8,20,4\n";
  const std::string columns = " --columns alpha=ps,beta=fe,gamma=rud --signs beta=-1";
  const auto csv = run_cli("inverse-dynamics --params male --input '" + dir.write("s.csv", states) + "'" + columns +
                           " --output '" + dir.file("t.csv") + "'");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto mat = run_cli("inverse-dynamics --params male --input '" + dir.file("s.csv") + "'" + columns +
                           " --output '" + dir.file("t.mat") + "'");
  ASSERT_EQ(mat.exit_code, 0) << mat.err;
  const CsvTable a = read_csv_file(dir.file("t.csv")), b = read_table_file(dir.file("t.mat"));
  EXPECT_EQ(a.header, b.header);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t r = 0; r < a.rows.size(); ++r)  // the same doubles: CSV's 17 digits read back exactly
    for (std::size_t c = 0; c < a.header.size(); ++c) EXPECT_EQ(a.number(r, c), b.number(r, c)) << a.header[c];
  EXPECT_EQ(a.header[2], "beta");
  EXPECT_EQ(a.rows[0][2], "0.20000000000000001");  // the sign applied
  // The .mat written is an input too.
  const auto again = run_cli("inverse-dynamics --params male --input '" + dir.file("t.mat") + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
}

TEST(CliColumnMapping, SimulateReadsOpenSimInverseDynamicsTorques) {
  TempDir dir;
  const std::string plain = "time,tau_alpha,tau_beta,tau_gamma\n0,0.01,-0.02,-0.15\n0.1,0.02,0,-0.2\n";
  const std::string opensim =
      "time,pro_sup_r_moment,wrist_flex_r_moment,wrist_dev_r_moment\n0,0.01,-0.02,-0.15\n0.1,0.02,0,-0.2\n";
  const auto a = run_cli("simulate --settle 0 --torque-file '" + dir.write("tau.csv", plain) + "'");
  const auto b = run_cli("simulate --settle 0 --opensim-coordinates --side r --torque-file '" +
                         dir.write("id.csv", opensim) + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  expect_refused(run_cli("simulate --end-deg 10,0,0 --columns alpha=x"), "the column mapping");
}

TEST(CliColumnMapping, AStudyConfigMapsAMatrixOfAMatFile) {
  // [recordings] columns names the matrix's columns; the movements are those of the CSV twin.
  TempDir dir;
  const std::string config = dir.write(
      "study.toml",
      "study = \"mat\"\n[recordings]\ncolumns = { time = \"data(:,1)\", alpha = \"data(:,2)\", beta = \"data(:,3)\", "
      "gamma = \"data(:,4)\" }\n[[subjects]]\nname = \"S1\"\nparameters = { preset = \"male\" }\nrecordings = \"" +
          data("mat/recording_matrix.mat") + "\"\n");
  const auto mat = run_cli("analyze-torques --no-plots '" + config + "' --out '" + dir.file("mat") + "'");
  ASSERT_EQ(mat.exit_code, 0) << mat.err;
  const auto csv = run_cli("analyze-torques --no-plots --params male --recording '" + data("mat/recording.csv") +
                           "' --out '" + dir.file("csv") + "'");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  CsvTable a = read_csv_file(dir.file("mat/movements.csv")), b = read_csv_file(dir.file("csv/movements.csv"));
  ASSERT_EQ(a.rows.size(), 3u);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const std::size_t from = a.column("start_s");  // the columns after the subject's and file's names
  for (std::size_t r = 0; r < a.rows.size(); ++r)
    for (std::size_t c = from; c < a.header.size(); ++c) EXPECT_EQ(a.rows[r][c], b.rows[r][c]) << a.header[c];
  // The pointing analysis takes the same flags, refused the same way.
  expect_refused(run_cli("analyze-pointing --no-plots '" + std::string(WRISTLAB_SOURCE_DIR) +
                         "/configs/pointing-experiment.toml' --side l --out '" + dir.file("p") + "'"),
                 "--side l needs --opensim-coordinates");
}

}  // namespace
}  // namespace wristlab
