#include "wristlab/io/parameter_file.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

using test::TempDir;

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

namespace wristlab {
namespace {

TEST(ParametersToml, ToolAndOrthosisTables) {
  TempDir dir;
  const std::string file = dir.write("tool.toml", R"(
preset = "male"
[tool]
mass_kg = 0.2
com_m = [0.01, -0.1, 0.0]
inertia_kg_m2 = [[2e-4, 1e-5, 0.0], [1e-5, 5e-5, 0.0], [0.0, 0.0, 1.8e-4]]
com_y_m = -0.12          # an entry overrides the vector's, whatever the order
[orthosis]
K = [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]]
K_ab = 0.05
B_gg = 0.01
K_aa_scale = 2
)");
  const Parameters p = load_parameters_file(file);
  EXPECT_EQ(p.m, male_parameters().m);
  EXPECT_EQ(p.tool.mass_kg, 0.2);
  EXPECT_EQ(p.tool.com_m, Eigen::Vector3d(0.01, -0.12, 0.0));
  EXPECT_EQ(p.tool.inertia_kg_m2(0, 1), 1e-5);
  EXPECT_EQ(p.tool.inertia_kg_m2(1, 0), 1e-5);
  EXPECT_EQ(p.orthosis.K(0, 0), 1.0);
  EXPECT_EQ(p.orthosis.K(1, 0), 0.05);
  EXPECT_EQ(p.orthosis.B(2, 2), 0.01);
  EXPECT_EQ(p.K, male_parameters().K);  // the orthosis is apart from the joint's own K
}

TEST(ParametersToml, BadToolsAndOrthosesNameFileLineAndKey) {
  expect_error("[tool]\nmass_kg = -0.1\n", ":1:1: key 'tool': tool.mass_kg = -0.1 must not be negative");
  expect_error("[tool]\nmass_kg = 0.1\ninertia_kg_m2 = [[1e-4, 2e-5, 0], [0, 1e-4, 0], [0, 0, 1e-4]]\n",
               ":3:17: key 'tool.inertia_kg_m2' must be symmetric");
  expect_error("[tool]\nmass_kg = 0.1\ninertia_kg_m2 = [[1e-4, 0, 0], [0, 1e-4, 0], [0, 0, 3e-4]]\n",
               "key 'tool': tool.inertia_kg_m2 violates the triangle inequality");
  expect_error("[tool]\nmass_kg = 0.1\ninertia_kg_m2 = [[-1e-4, 0, 0], [0, 1e-4, 0], [0, 0, 1e-4]]\n",
               "must be positive semi-definite");
  expect_error("[tool]\ncom_m = [0, 0.1]\n", ":2:9: key 'tool.com_m' must be an array of 3 numbers");
  expect_error("[tool]\nlength = 1\n", ":2:1: unknown key 'tool.length' (valid: mass_kg, com_m");
  expect_error("tool = 3\n", ":1:1: key 'tool' must be a table");
  expect_error("[parameters]\n[parameters.orthosis]\nK_aa = -2.0\n",
               "key 'parameters.orthosis': K + orthosis.K must be positive definite");
  expect_error("[orthosis]\nK = [[1, 0, 0], [0, 1, 0], [0, 0]]\n", "key 'orthosis.K' must be an array of 3 numbers");
  expect_error("[orthosis]\nK_aa = \"stiff\"\n", ":2:8: key 'orthosis.K_aa' must be a number");
}

TEST(ParametersToml, StiffnessLimitsTableDefaultsEntriesAndRoundTrip) {
  TempDir dir;
  // Absent: the linear model; an empty table: every default; given keys replace their arrays.
  EXPECT_FALSE(load_parameters_file(dir.write("a.toml", "preset = \"mean\"\n")).stiffness_limits);
  const Parameters empty = load_parameters_file(dir.write("b.toml", "[stiffness_limits]\n"));
  ASSERT_TRUE(empty.stiffness_limits);
  EXPECT_EQ(*empty.stiffness_limits, StiffnessLimits());
  const Parameters p = load_parameters_file(dir.write("c.toml", R"(
[parameters]
preset = "male"
[parameters.stiffness_limits]
k_plus = [12, 14, 16]
width_deg = [8, 9, 10]
k_plus_beta = 20
width_gamma_deg_scale = 2
)"));
  ASSERT_TRUE(p.stiffness_limits);
  const StiffnessLimits& s = *p.stiffness_limits;
  EXPECT_EQ(s.k_plus, (std::vector<double>{12, 20, 16}));  // the entry after its array
  EXPECT_EQ(s.width_deg, (std::vector<double>{8, 9, 20}));  // the scale after both
  EXPECT_EQ(s.theta_minus_deg, StiffnessLimits().theta_minus_deg);
  EXPECT_EQ(p.K, male_parameters().K);
  // The written table reads back as the same parameters.
  const Parameters back = parameters_from_toml(parameters_table(p), "written", "");
  EXPECT_EQ(back.stiffness_limits, p.stiffness_limits);
  EXPECT_EQ(back.K, p.K);
  EXPECT_TRUE(parameters_table(p).get("stiffness_limits")->as_table()->get("k_plus")->is_array());
  EXPECT_FALSE(parameters_table(male_parameters()).contains("stiffness_limits"));
}

TEST(ParametersToml, BadStiffnessLimitsNameFileLineAndKey) {
  // A limit on the wrong side of zero, at its array's element.
  expect_error("[stiffness_limits]\ntheta_plus_deg = [80, -5, 30]\n",
               ":2:23: key 'stiffness_limits.theta_plus_deg': beta = -5 deg must be above zero");
  expect_error("[stiffness_limits]\ntheta_minus_deg = [-80, -70, 0]\n",
               ":2:30: key 'stiffness_limits.theta_minus_deg': gamma = 0 deg must be below zero");
  // A width or stiffness not positive, or not finite.
  expect_error("[stiffness_limits]\nwidth_deg = [10, 0, 10]\n",
               ":2:18: key 'stiffness_limits.width_deg': beta = 0 deg must be positive");
  expect_error("[stiffness_limits]\nk_minus = [10, 10, -1]\n",
               ":2:11: key 'stiffness_limits.k_minus' must be a non-empty array of numbers in [0, 10000]");
  expect_error("[stiffness_limits]\nk_plus = [10, nan, 10]\n",
               ":2:15: key 'stiffness_limits.k_plus': every entry must be a finite number");
  expect_error("[stiffness_limits]\nk_plus = [10, 10]\n",
               "key 'stiffness_limits.k_plus': must have 3 entries (alpha, beta, gamma), not 2");
  // A single entry is named itself.
  expect_error("[stiffness_limits]\nk_plus_gamma = 0\n",
               ":2:16: key 'stiffness_limits.k_plus_gamma': gamma = 0 N m/rad must be positive");
  expect_error("[stiffness_limits]\nk_plus_gamma = inf\n", ":2:16: key 'stiffness_limits.k_plus_gamma' must be finite");
  // Unknown keys, and a table that is not one.
  expect_error("[stiffness_limits]\nk_up = [1, 1, 1]\n",
               ":2:1: unknown key 'stiffness_limits.k_up' (valid: theta_minus_deg, theta_plus_deg");
  expect_error("[stiffness_limits]\nk_plus_delta = 1\n", ":2:1: unknown key 'stiffness_limits.k_plus_delta'");
  expect_error("stiffness_limits = 3\n", ":1:1: key 'stiffness_limits' must be a table");
}

}  // namespace
}  // namespace wristlab
