#include "wristlab/io/storage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

CsvTable parse_storage(const std::string& text, const StorageReadOptions& o = {}) {
  std::istringstream s(text);
  return read_storage(s, "t.sto", o);
}

std::string storage_error(const std::string& text, const StorageReadOptions& o = {}) {
  try {
    parse_storage(text, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string written(const CsvTable& t, bool in_degrees) {
  std::ostringstream s;
  StorageWriteOptions o;
  o.name = "test table";
  o.in_degrees = in_degrees;
  write_storage(s, t, "out.sto", o);
  return s.str();
}

// Laid out as OpenSim 4 writes an inverse-kinematics result: a name, keys, free text, a blank
// line, `endheader`, then tab-separated cells padded with spaces.
const std::string kOpenSimMotion =
    "Coordinates\n"
    "version=1\n"
    "nRows=2\n"
    "nColumns=5\n"
    "inDegrees=yes\n"
    "\n"
    "Units are S.I. units (second, meters, Newtons, ...)\n"
    "Angles are in degrees.\n"
    "\n"
    "endheader\n"
    "time\talpha\tbeta\tgamma\ttau_alpha\n"
    "      0.00000000\t     90.00000000\t    -45.00000000\t      0.00000000\t      1.50000000\n"
    "      0.01000000\t    180.00000000\t     30.00000000\t     -1.00000000\t     -0.25000000\n";

TEST(Storage, ReadsAFileLaidOutAsOpenSimWritesItWithAnglesInRadians) {
  const CsvTable t = parse_storage(kOpenSimMotion);
  ASSERT_EQ(t.header, (std::vector<std::string>{"time", "alpha", "beta", "gamma", "tau_alpha"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.header_line, 11u);
  EXPECT_EQ(t.line_numbers, (std::vector<std::size_t>{12, 13}));
  // Degrees times pi/180 rounds once or twice: within 2 ulp of the exact radians.
  constexpr double kUlps = 4e-16;
  EXPECT_NEAR(t.number(0, 1), std::numbers::pi / 2, kUlps * std::numbers::pi);
  EXPECT_NEAR(t.number(0, 2), -std::numbers::pi / 4, kUlps * std::numbers::pi);
  EXPECT_NEAR(t.number(1, 1), std::numbers::pi, kUlps * std::numbers::pi);
  EXPECT_NEAR(t.number(1, 2), std::numbers::pi / 6, kUlps * std::numbers::pi);
  EXPECT_EQ(t.number(0, 3), 0.0);
  // Time and torques are not angles: as written.
  EXPECT_EQ(t.number(1, 0), 0.01);
  EXPECT_EQ(t.number(0, 4), 1.5);
  EXPECT_EQ(t.number(1, 4), -0.25);
}

TEST(Storage, ReadsTheSimmLinesOfOlderOpenSimMotionFiles) {
  // OpenSim's forward-dynamics states files carry the old SIMM header as free text.
  const CsvTable t = parse_storage(
      "arm_states\nversion=1\nnRows=1\nnColumns=3\ninDegrees=yes\n\n# SIMM Motion File Header:\n"
      "name arm_states\ndatacolumns 3\ndatarows 1\notherdata 1\nrange 0.000000 1.000000\nendheader\n"
      "time\tr_elbow_flex\tTRIlong.activation\n0\t90\t0.05\n");
  EXPECT_EQ(t.header, (std::vector<std::string>{"time", "r_elbow_flex", "TRIlong.activation"}));
  EXPECT_EQ(t.rows[0][1], "90");  // not an angle of this model: as written
}

TEST(Storage, RadiansAreReadAsTheyAre) {
  const CsvTable t = parse_storage("version=1\ninDegrees=no\nendheader\ntime\tbeta_dot\n0\t0.1\n");
  EXPECT_EQ(t.rows[0][1], "0.1");
}

CsvTable sample_table() {
  CsvTable t;
  t.header = {"time", "alpha", "beta_dot", "gamma_ddot", "tau_gamma"};
  const double values[][5] = {{0.0, 0.1, -1.0 / 3.0, 2.2250738585072014e-308, 6.02214076e23},
                              {1e-3, std::numbers::pi, -7.5, 1e-300, -0.0},
                              {2e-3, -1.2345678901234567, 123.456, -9.87654321e5, 3.0}};
  for (const auto& row : values) {
    std::vector<std::string> cells;
    for (double v : row) cells.push_back(format_double(v));
    t.rows.push_back(cells);
  }
  return t;
}

TEST(Storage, RoundTripInRadiansIsBitExact) {
  const CsvTable t = sample_table();
  const std::string text = written(t, false);
  EXPECT_NE(text.find("\ninDegrees=no\n"), std::string::npos);
  const CsvTable back = parse_storage(text);
  ASSERT_EQ(back.header, t.header);
  ASSERT_EQ(back.rows.size(), t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      double original = 0.0;
      ASSERT_TRUE(parse_number(t.rows[r][c], original));
      EXPECT_EQ(back.number(r, c), original) << t.header[c] << " row " << r;
    }
}

TEST(Storage, RoundTripThroughDegreesIsWithin1e12Radians) {
  const CsvTable t = sample_table();
  const std::string text = written(t, true);
  EXPECT_NE(text.find("\ninDegrees=yes\n"), std::string::npos);
  // The file holds degrees: pi rad is 180 deg.
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line) && line != "endheader") {}
  const CsvTable cells = read_delimited(lines, "out.sto", '\t', 0);
  EXPECT_EQ(cells.header, t.header);
  EXPECT_NEAR(cells.number(1, 1), 180.0, 1e-12);
  const CsvTable back = parse_storage(text);
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      double original = 0.0;
      ASSERT_TRUE(parse_number(t.rows[r][c], original));
      if (is_angle_column(t.header[c]))
        EXPECT_NEAR(back.number(r, c), original, 1e-12) << t.header[c] << " row " << r;
      else
        EXPECT_EQ(back.number(r, c), original) << t.header[c] << " row " << r;  // not converted
    }
}

TEST(Storage, WritingRefusesWhatAStorageFileCannotHold) {
  CsvTable t;
  t.header = {"alpha", "time"};
  t.rows = {{"0", "0"}};
  EXPECT_THROW(written(t, false), InputError);
  t.header = {"time", "alpha"};
  t.rows = {{"0", "0.1"}, {"0.1", "nan"}};
  try {
    written(t, false);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "out.sto: data row 2, column 'alpha': 'nan' is not a finite number (a Storage file holds numbers only)");
  }
}

TEST(Storage, EachMalformationIsRefusedWithItsLine) {
  const std::string body = "endheader\ntime\talpha\n0\t1\n";
  EXPECT_EQ(storage_error(""), "t.sto: empty file (no Storage header)");
  EXPECT_EQ(storage_error("name\nversion=1\ninDegrees=no\n"),
            "t.sto: no 'endheader' line: the header runs from line 1 to the end of the file (line 3)");
  EXPECT_EQ(storage_error("name\n=1\n" + body), "t.sto:2: header line '=1' has no key");
  EXPECT_EQ(storage_error("inDegrees=no\nversion=1\ninDegrees=yes\n" + body),
            "t.sto:3: header key 'inDegrees' repeats line 1");
  EXPECT_EQ(storage_error("version=2\ninDegrees=no\n" + body), "t.sto:1: version=2 (only version=1 is read)");
  EXPECT_EQ(storage_error("nRows=two\ninDegrees=no\n" + body), "t.sto:1: nRows=two is not a count");
  EXPECT_EQ(storage_error("nColumns=-2\ninDegrees=no\n" + body), "t.sto:1: nColumns=-2 is not a count");
  EXPECT_EQ(storage_error("inDegrees=maybe\n" + body), "t.sto:1: inDegrees=maybe (yes or no)");
  EXPECT_EQ(storage_error("inDegrees=no\nendheader\n\n"), "t.sto:2: no column header row after 'endheader'");
  EXPECT_EQ(storage_error("inDegrees=no\nnRows=2\n" + body), "t.sto:2: nRows=2 but the file has 1 data rows (lines 5-5)");
  EXPECT_EQ(storage_error("inDegrees=no\nnRows=1\n" + body.substr(0, body.size() - 4)),
            "t.sto:2: nRows=1 but the file has 0 data rows");
  EXPECT_EQ(storage_error("inDegrees=no\nnColumns=3\n" + body), "t.sto:2: nColumns=3 but the column header row has 2 columns");
  EXPECT_EQ(storage_error("inDegrees=no\n" + body + "0.1\t2\t3\n"), "t.sto:5 (data row 2): 3 columns, the header has 2");
  EXPECT_EQ(storage_error("inDegrees=no\nendheader\nalpha\ttime\n1\t0\n"), "t.sto:3: the first column is 'alpha', not 'time'");
  EXPECT_EQ(storage_error("inDegrees=no\nendheader\ntime alpha\n0 1\n"),
            "t.sto:3: column name 'time alpha' holds a space: columns are separated by tabs");
  EXPECT_EQ(storage_error("version=1\n" + body),
            "t.sto:2: the header (lines 1-2) has no inDegrees key and the table has angle column 'alpha': say "
            "inDegrees=yes or inDegrees=no");
  EXPECT_EQ(storage_error("inDegrees=yes\nendheader\ntime\talpha_deg\n0\t1\n"),
            "t.sto:3: column 'alpha_deg': a Storage file gives the unit of its angles with inDegrees, not in column names");
  EXPECT_EQ(storage_error("inDegrees=yes\nendheader\ntime\talpha\n0\tx\n"), "t.sto:4 (data row 1), column 'alpha': 'x' is not a number");
  EXPECT_EQ(storage_error("inDegrees=yes\nendheader\ntime\talpha\n0\tnan\n"), "t.sto:4 (data row 1), column 'alpha': 'nan' is not finite");
  EXPECT_EQ(storage_error("inDegrees=no\nwrist_coordinates=mobl\n" + body), "t.sto:2: wrist_coordinates=mobl (only 'opensim' is known)");
  EXPECT_EQ(storage_error("inDegrees=no\nendheader\ntime\ttime\n0\t0\n"), "t.sto:3: column 'time' appears twice in the header");
  // A torque file has no angles: no inDegrees needed.
  EXPECT_EQ(storage_error("endheader\ntime\ttau_alpha\n0\t1\n"), "");
}

TEST(Storage, OpenSimWristCoordinatesAreAliasesOnlyWhenAsked) {
  const std::string text = "inDegrees=yes\nendheader\ntime\tpro_sup\tflexion\tdeviation\tflexion_dot\televation\n"
                           "0\t90\t-90\t180\t0\t45\n";
  // Not asked: OpenSim's names are other columns (not angles of this model, so not converted).
  const CsvTable plain = parse_storage(text);
  EXPECT_EQ(plain.find_column("alpha"), std::string::npos);
  EXPECT_EQ(plain.rows[0][1], "90");
  StorageReadOptions o;
  o.mapping.opensim_coordinates = true;
  for (const CsvTable& t : {parse_storage(text, o), parse_storage("wrist_coordinates=opensim\n" + text)}) {
    EXPECT_EQ(t.header, (std::vector<std::string>{"time", "alpha", "beta", "gamma", "beta_dot", "elevation"}));
    // Same sign and zero: only the unit changes (within 2 ulp, as above).
    EXPECT_NEAR(t.number(0, 1), std::numbers::pi / 2, 4e-16 * std::numbers::pi);
    EXPECT_NEAR(t.number(0, 2), -std::numbers::pi / 2, 4e-16 * std::numbers::pi);
    EXPECT_NEAR(t.number(0, 3), std::numbers::pi, 4e-16 * std::numbers::pi);
    EXPECT_EQ(t.rows[0][5], "45");  // not a wrist coordinate: as written
  }
  EXPECT_EQ(storage_error("inDegrees=no\nendheader\ntime\talpha\tpro_sup\n0\t0\t0\n", o),
            "t.sto:3: opensim_coordinates (mobl: alpha) reads column 'pro_sup' as 'alpha', which the table has too");
}

TEST(Storage, AngleColumnsAreTheJointAnglesAndTheirDerivatives) {
  for (const char* yes : {"alpha", "beta", "gamma", "alpha_dot", "beta_ddot", "gamma_planned"})
    EXPECT_TRUE(is_angle_column(yes)) << yes;
  for (const char* no : {"time", "tau_alpha", "total_beta", "alphabet", "gamma2", "pro_sup", ""})
    EXPECT_FALSE(is_angle_column(no)) << no;
}

}  // namespace
}  // namespace wristlab
