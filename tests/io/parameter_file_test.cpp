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
