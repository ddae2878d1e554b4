#include "wristlab/io/column_mapping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/storage.hpp"

namespace wristlab {
namespace {

CsvTable csv(const std::string& text) {
  std::istringstream in(text);
  return read_csv(in, "t.csv");
}

std::string error_of(CsvTable t, const ColumnMapping& m, MappedQuantity q = MappedQuantity::kAngles) {
  try {
    apply_column_mapping(t, m, q, kDeg);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ColumnMapping, RenamesTheNamedColumnsAndTheirDerivativesOnly) {
  ColumnMapping m;
  m.columns.alpha = "ps";
  m.columns.beta = "fe";
  m.columns.gamma = "rud";
  CsvTable t = csv("time,ps,fe,rud,ps_dot,fe_ddot,ps_r,other\n0,1,2,3,4,5,6,7\n");
  apply_column_mapping(t, m, MappedQuantity::kAngles, kDeg);
  EXPECT_EQ(t.header, (std::vector<std::string>{"time", "alpha", "beta", "gamma", "alpha_dot", "beta_ddot", "ps_r", "other"}));
  EXPECT_EQ(t.rows[0], (std::vector<std::string>{"0", "1", "2", "3", "4", "5", "6", "7"}));  // no sign, no offset: as read
}

TEST(ColumnMapping, SignsApplyToAnglesAndDerivativesOffsetsToAnglesInTheTableUnit) {
  ColumnMapping m;
  m.signs.beta = -1;
  m.offsets_deg.alpha = 90;
  m.offsets_deg.beta = -10;
  const std::string text = "time,alpha,beta,gamma,alpha_dot,beta_dot\n0,0.5,0.25,0.125,2,3\n";
  CsvTable radians = csv(text);
  apply_column_mapping(radians, m, MappedQuantity::kAngles, kDeg);
  // Closed forms; one rounding of the sum each (1 ulp of ~2 rad).
  EXPECT_NEAR(radians.number(0, 1), 0.5 + std::numbers::pi / 2, 4.5e-16);
  EXPECT_NEAR(radians.number(0, 2), -0.25 - std::numbers::pi / 18, 4.5e-16);
  EXPECT_EQ(radians.number(0, 3), 0.125);
  EXPECT_EQ(radians.number(0, 4), 2.0);   // the offset is of the angle, not of its rate
  EXPECT_EQ(radians.number(0, 5), -3.0);  // the sign is of both
  CsvTable degrees = csv(text);
  apply_column_mapping(degrees, m, MappedQuantity::kAngles, 1.0);
  EXPECT_EQ(degrees.number(0, 1), 90.5);  // a table in degrees gets the offset in degrees
  EXPECT_EQ(degrees.number(0, 2), -10.25);
}

TEST(ColumnMapping, FullBodyNamesKeepTheSideSuffixAsPartOfTheName) {
  ColumnMapping m;
  m.opensim_coordinates = true;
  m.opensim_model = OpenSimModel::kFullBody;
  m.side = BodySide::kLeft;
  CsvTable t = csv("time,pro_sup_r,wrist_flex_r,wrist_dev_r,pro_sup_l,wrist_flex_l,wrist_dev_l\n0,1,2,3,4,5,6\n");
  apply_column_mapping(t, m, MappedQuantity::kAngles, kDeg);
  EXPECT_EQ(t.header, (std::vector<std::string>{"time", "pro_sup_r", "wrist_flex_r", "wrist_dev_r", "alpha", "beta", "gamma"}));
  // MoBL-ARMS's names on a full-body file: refused, pointing at --side.
  ColumnMapping mobl;
  mobl.opensim_coordinates = true;
  const std::string e = error_of(csv("time,pro_sup_r,pro_sup_l\n0,1,2\n"), mobl);
  EXPECT_NE(e.find("opensim_coordinates (mobl: alpha) names column 'pro_sup', which the table does not have "
                   "(it has pro_sup_r or pro_sup_l: a full-body model's; give --side r|l"),
            std::string::npos) << e;
}

TEST(ColumnMapping, TorquesOfOpenSimsInverseDynamicsAreTheMomentColumns) {
  ColumnMapping m;
  m.opensim_coordinates = true;
  m.opensim_model = OpenSimModel::kFullBody;
  m.side = BodySide::kRight;
  m.signs.gamma = -1;
  CsvTable t = csv("time,pro_sup_r_moment,wrist_flex_r_moment,wrist_dev_r_moment\n0,1,2,3\n");
  apply_column_mapping(t, m, MappedQuantity::kTorques, kDeg);
  EXPECT_EQ(t.header, (std::vector<std::string>{"time", "tau_alpha", "tau_beta", "tau_gamma"}));
  EXPECT_EQ(t.number(0, 3), -3.0);
  m.offsets_deg.alpha = 5;
  EXPECT_EQ(error_of(csv("time,pro_sup_r_moment,wrist_flex_r_moment,wrist_dev_r_moment\n0,1,2,3\n"), m,
                     MappedQuantity::kTorques),
            "t.csv: offsets_deg.alpha is an angle; a torque file takes signs only");
}

TEST(ColumnMapping, RefusesMissingRepeatedAndCollidingColumnsNamingThem) {
  ColumnMapping m;
  m.columns.alpha = "ps";
  EXPECT_EQ(error_of(csv("time,x\n0,1\n"), m),
            "t.csv:1: columns.alpha names column 'ps', which the table does not have (its columns: time, x)");
  EXPECT_EQ(error_of(csv("time,ps,alpha\n0,1,2\n"), m),
            "t.csv:1: columns.alpha reads column 'ps' as 'alpha', which the table has too");
  m.columns.gamma = "ps";
  EXPECT_EQ(m.validate(), "columns.alpha and columns.gamma both name column 'ps'");
  EXPECT_EQ(error_of(csv("time,ps\n0,1\n"), m), "t.csv: columns.alpha and columns.gamma both name column 'ps'");
}

TEST(ColumnMapping, ValidateRefusesSignsOffsetsAndSidesThatMeanNothing) {
  ColumnMapping m;
  EXPECT_EQ(m.validate(), "");
  EXPECT_FALSE(m.active());
  m.signs.alpha = 0.5;
  EXPECT_EQ(m.validate(), "signs.alpha = 0.5: a sign is +1 or -1");
  m = {};
  m.offsets_deg.gamma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(m.validate(), "offsets_deg.gamma must be a finite number");
  m = {};
  m.side = BodySide::kRight;
  EXPECT_EQ(m.validate(), "side = 'r' needs opensim_coordinates (--opensim-coordinates)");
  m.opensim_coordinates = true;
  EXPECT_NE(m.validate().find("opensim_model = 'mobl' names one arm without a side"), std::string::npos);
  m.opensim_model = OpenSimModel::kFullBody;
  EXPECT_EQ(m.validate(), "");
  m.side = BodySide::kNone;
  EXPECT_EQ(m.validate(), "opensim_model = 'full_body' needs side = 'r' or 'l' (--side r|l)");
  m = {};
  m.opensim_coordinates = true;
  m.columns.beta = "fe";
  EXPECT_EQ(m.validate(), "columns.beta and opensim_coordinates both name the joint angles: give one");
}

TEST(ColumnMapping, ReadFromAConfigTableWithFileLineAndKey) {
  const std::string text =
      "[recordings]\ncolumns = { alpha = \"pro_sup_r\", beta = \"wrist_flex_r\", gamma = \"wrist_dev_r\" }\n"
      "signs = { beta = -1 }\noffsets_deg = { alpha = 90 }\n";
  const toml::table root = parse_toml(text, "c.toml");
  const auto m = read_options<ColumnMapping>(root["recordings"].as_table(), "c.toml", "recordings");
  EXPECT_EQ(m.columns.alpha, "pro_sup_r");
  EXPECT_EQ(m.signs.beta, -1.0);
  EXPECT_EQ(m.offsets_deg.alpha, 90.0);
  // A sign in range but not +-1: the cross-field rule, at the table.
  const toml::table bad = parse_toml("[recordings]\nsigns = { beta = 0 }\n", "c.toml");
  try {
    read_options<ColumnMapping>(bad["recordings"].as_table(), "c.toml", "recordings");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("c.toml:", 0), 0u) << what;
    EXPECT_NE(what.find("[recordings] signs.beta = 0: a sign is +1 or -1"), std::string::npos) << what;
  }
}

TEST(ColumnMapping, StorageFilesGetTheMappingBeforeTheirUnit) {
  // inDegrees applies to the mapped columns (they are angles once named), not to the others.
  const std::string text = "inDegrees=yes\nendheader\ntime\tpro_sup_r\twrist_flex_r\twrist_dev_r\tpelvis_tx\n"
                           "0\t90\t-45\t30\t0.75\n";
  StorageReadOptions o;
  o.mapping.opensim_coordinates = true;
  o.mapping.opensim_model = OpenSimModel::kFullBody;
  o.mapping.side = BodySide::kRight;
  o.mapping.offsets_deg.alpha = -90;
  std::istringstream in(text);
  const CsvTable t = read_storage(in, "ik.mot", o);
  EXPECT_EQ(t.header, (std::vector<std::string>{"time", "alpha", "beta", "gamma", "pelvis_tx"}));
  EXPECT_NEAR(t.number(0, 1), 0.0, 1e-16);  // 90 - 90 deg, in degrees, then converted
  EXPECT_NEAR(t.number(0, 2), -std::numbers::pi / 4, 2e-16);
  EXPECT_EQ(t.rows[0][4], "0.75");  // a translation, as written
}

}  // namespace
}  // namespace wristlab
