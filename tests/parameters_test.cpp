#include "wristlab/parameters.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <fstream>
#include <sstream>

#include "test_support.hpp"
#include "wristlab/csv.hpp"
#include "wristlab/error.hpp"
#include "wristlab/parameters_toml.hpp"

namespace wristlab {
namespace {

using test::TempDir;

// data/table-2-3-parameters.csv is a transcription of Table 2-3 made apart from the code.
TEST(Parameters, PresetsEqualTheTable23Transcription) {
  const CsvTable t = read_csv_file(std::string(WRISTLAB_SOURCE_DIR) + "/data/table-2-3-parameters.csv");
  const Parameters male = male_parameters(), female = female_parameters(), mean = mean_parameters();
  ASSERT_EQ(t.rows.size(), 18u);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const ParameterField* f = find_parameter_field(t.rows[r][0]);
    ASSERT_NE(f, nullptr) << t.rows[r][0];
    const double m = t.number(r, t.column("male")), w = t.number(r, t.column("female"));
    EXPECT_EQ(f->get(male), m) << f->name;
    EXPECT_EQ(f->get(female), w) << f->name;
    EXPECT_DOUBLE_EQ(f->get(mean), 0.5 * (m + w)) << f->name;
  }
}

TEST(Parameters, PresetsAreValidAndSymmetric) {
  for (const std::string& name : preset_names()) {
    const Parameters p = preset_parameters(name);
    EXPECT_EQ(validate(p), "") << name;
    EXPECT_EQ(p.K, p.K.transpose());
    EXPECT_EQ(p.B, p.B.transpose());
  }
  EXPECT_THROW(preset_parameters("average"), InputError);
}

TEST(Parameters, OffDiagonalFieldsWriteBothElements) {
  Parameters p = mean_parameters();
  find_parameter_field("K_bg")->set(p, 0.25);
  EXPECT_EQ(p.K(1, 2), 0.25);
  EXPECT_EQ(p.K(2, 1), 0.25);
  find_parameter_field("B_ag")->set(p, 0.005);
  EXPECT_EQ(p.B(0, 2), 0.005);
  EXPECT_EQ(p.B(2, 0), 0.005);
}

TEST(Parameters, ValidationNamesTheBrokenRule) {
  Parameters p = mean_parameters();
  p.m = -0.1;
  EXPECT_NE(validate(p).find("m = -0.1 must be positive"), std::string::npos) << validate(p);

  p = mean_parameters();
  p.K(0, 1) += 0.01;  // asymmetric, set behind the fields' back
  EXPECT_NE(validate(p).find("K must be symmetric"), std::string::npos);

  p = mean_parameters();
  find_parameter_field("K_ag")->set(p, 5.0);  // |K_ag| > sqrt(K_aa K_gg): indefinite
  EXPECT_NE(validate(p).find("K must be positive definite"), std::string::npos);

  p = mean_parameters();
  p.B = Eigen::Matrix3d::Zero();  // undamped is allowed (semi-definite)
  EXPECT_EQ(validate(p), "");
  find_parameter_field("B_aa")->set(p, -0.01);
  EXPECT_NE(validate(p).find("B must be positive semi-definite"), std::string::npos);

  p = mean_parameters();
  p.I_Hx = std::nan("");
  EXPECT_NE(validate(p).find("I_Hx"), std::string::npos);
}

TEST(ParametersToml, PresetOverridesAndScales) {
  TempDir dir;
  const std::string file = dir.write("p.toml", R"(
[parameters]
preset = "male"
K_aa_scale = 3
B_gg = 0.1
m = 0.5
)");
  const Parameters p = load_parameters_file(file);
  const Parameters male = male_parameters();
  EXPECT_DOUBLE_EQ(p.K(0, 0), 3 * male.K(0, 0));
  EXPECT_EQ(p.B(2, 2), 0.1);
  EXPECT_EQ(p.m, 0.5);
  EXPECT_EQ(p.l, male.l);
  // A value and a scale of the same key: the scale applies to the value, in any order.
  const std::string both = dir.write("q.toml", "l_scale = 2\nl = 0.05\n");
  EXPECT_DOUBLE_EQ(load_parameters_file(both).l, 0.1);
}

// Each error must name the file, the line and the key.
void expect_error(const std::string& text, const std::string& needle) {
  TempDir dir;
  const std::string file = dir.write("bad.toml", text);
  try {
    load_parameters_file(file);
    FAIL() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

TEST(ParametersToml, ErrorsNameFileLineAndKey) {
  expect_error("[parameters]\npreset = \"mean\"\nK_xx = 1\n", ":3:1: unknown key 'parameters.K_xx'");
  expect_error("[parameters]\nm = \"heavy\"\n", ":2:5: key 'parameters.m' must be a number");
  expect_error("preset = \"average\"\n", ":1:10: key 'preset': unknown parameter preset 'average'");
  expect_error("K_aa_scale = -1\n", ":1:14: key 'K_aa_scale' must be a positive factor");
  expect_error("m = nan\n", "key 'm' must be finite");
  expect_error("[parameters]\nK_ag = 5.0\n", "K must be positive definite");
  expect_error("[parameters\nm = 1\n", "bad.toml:1:");
}

TEST(ParametersToml, ResolveAcceptsPresetsAndFiles) {
  EXPECT_EQ(resolve_parameters("female").m, female_parameters().m);
  EXPECT_THROW(resolve_parameters("nosuchpreset"), InputError);
  EXPECT_THROW(resolve_parameters("missing.toml"), InputError);
}

}  // namespace
}  // namespace wristlab
