#include "wristlab/model/parameters.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "wristlab/common/error.hpp"
#include "wristlab/io/csv.hpp"

namespace wristlab {
namespace {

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

}  // namespace
}  // namespace wristlab
