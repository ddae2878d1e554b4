#include "wristlab/recordings/recording.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <sstream>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

// Inverse kinematics of exact rotations: only rounding of a few 3x3 products.
constexpr double kIkTol = 1e-12;
// The CSV writer keeps 10 significant digits.
constexpr double kCsvTol = 1e-8;

Eigen::Matrix3d rot(double angle, Eigen::Vector3d axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Angles -> two sensor orientations (moving reference segment, arbitrary mountings, tracker
// frame not aligned with the anatomy) -> angles.
TEST(Orientations, InverseKinematicsRoundTripWithMountingsAndMovingReference) {
  const Eigen::Matrix3d C = rot(0.3, {0.2, 1, -0.4});  // stationary frame in tracker components
  const Eigen::Matrix3d Mf = rot(1.2, {1, -1, 2}), Mh = rot(-2.0, {0.5, 0.3, 1});
  OrientationRecording r;
  r.source = "round-trip";
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i < 50; ++i) {
    const double t = 0.01 * i;
    const Eigen::Vector3d q = i == 0 ? Eigen::Vector3d::Zero()
                                     : Eigen::Vector3d(0.8 * std::sin(3 * t), 0.6 * std::sin(5 * t + 1) - 0.5,
                                                       0.4 * std::cos(7 * t));
    const Eigen::Matrix3d S = C * rot(0.5 * t, {1, 2, 3});  // the reference segment moves too
    r.time.push_back(t);
    r.forearm.push_back(S * Mf);
    r.hand.push_back(S * hand_orientation(q) * Mh);
    truth.push_back(q);
  }
  RecordingOptions o;
  o.stationary_in_tracker = C;
  const JointRecording j = joint_angles_from_orientations(r, o);
  for (std::size_t i = 0; i < truth.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(j.q[k][i], truth[i][k], kIkTol) << i << "," << k;
}

TEST(Orientations, QuaternionCsvRoundTrip) {
  OrientationRecording r;
  r.source = "q";
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d q(0.2 * std::sin(0.1 * i), -0.1 * std::cos(0.2 * i) + 0.1, 0.15 * std::sin(0.3 * i));
    r.time.push_back(i / 300.0);
    r.forearm.push_back(rot(0.4, {1, 0, 0}));
    r.hand.push_back(rot(0.4, {1, 0, 0}) * hand_orientation(i == 0 ? Eigen::Vector3d::Zero() : q) * rot(1.0, {0, 1, 1}));
  }
  std::stringstream s;
  write_orientation_recording(s, r);
  const JointRecording j = recording_from_table(read_csv(s, "q.csv"));
  const JointRecording direct = joint_angles_from_orientations(r);
  ASSERT_EQ(j.size(), 40u);
  for (std::size_t i = 0; i < j.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(j.q[k][i], direct.q[k][i], kCsvTol);
}

TEST(JointAngles, DegreesFromHeaderOrOption) {
  std::string rows;
  for (int i = 0; i < 20; ++i) rows += std::to_string(i * 0.01) + ",90,0,-45\n";
  auto read = [](const std::string& text, AngleUnit u) {
    std::istringstream in(text);
    RecordingOptions o;
    o.angle_unit = u;
    return recording_from_table(read_csv(in, "a.csv"), o);
  };
  EXPECT_NEAR(read("time,alpha_deg,beta_deg,gamma_deg\n" + rows, AngleUnit::kRadians).q[0][3],
              std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(read("time,alpha,beta,gamma\n" + rows, AngleUnit::kDegrees).q[2][3], -std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(read("time,alpha,beta,gamma\n" + rows, AngleUnit::kRadians).q[0][3], 90.0, 1e-12);
}

TEST(JointAngles, OpenSimMotionFileOfAWholeArmModel) {
  // An OpenSim inverse-kinematics result in degrees with other coordinates of the arm and
  // OpenSim's wrist names: the joint angles in radians, the rest left out.
  test::TempDir dir;
  std::string mot = "ik\nversion=1\nnRows=20\nnColumns=5\ninDegrees=yes\nendheader\n"
                    "time\telbow_flexion\tpro_sup\tdeviation\tflexion\n";
  for (int i = 0; i < 20; ++i) mot += format_double(i * 0.01) + "\t90\t" + std::to_string(i) + "\t-45\t30\n";
  const std::string file = dir.write("ik.mot", mot);
  RecordingOptions o;
  EXPECT_THROW(read_recording(file, o), InputError);  // OpenSim's names only when asked
  o.mapping.opensim_coordinates = true;
  const JointRecording r = read_recording(file, o);
  ASSERT_EQ(r.size(), 20u);
  // Degrees to radians: one or two roundings, 1e-15 rad.
  EXPECT_NEAR(r.q[0][7], 7 * std::numbers::pi / 180, 1e-15);
  EXPECT_NEAR(r.q[1][7], std::numbers::pi / 6, 1e-15);
  EXPECT_NEAR(r.q[2][7], -std::numbers::pi / 4, 1e-15);
  EXPECT_EQ(r.time[19], 0.19);
  // The unit is the file's: an angle-unit option would apply it twice.
  o.angle_unit = AngleUnit::kDegrees;
  try {
    read_recording(file, o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ik.mot: a Storage file's inDegrees key gives the unit"), std::string::npos) << e.what();
  }
}

// Bad files are refused with file, line (row) and column.
std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    recording_from_table(read_csv(in, "bad.csv"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string rows_from(int from, int to) {
  std::string s;
  for (int i = from; i < to; ++i) s += std::to_string(0.01 * i) + ",0.1,0.2,0.3\n";
  return s;
}

void expect_has(const std::string& e, const std::string& part) {
  EXPECT_NE(e.find(part), std::string::npos) << "message: " << e << "\nexpected: " << part;
}

TEST(BadRecordings, AreRefusedWithFileRowAndColumn) {
  const std::string h = "time,alpha,beta,gamma\n";
  // Header is line 1, data row r is line r + 1.
  std::string e = error_of(h + rows_from(0, 5) + "0.04,0.1,0.2,0.3\n" + rows_from(5, 20));
  expect_has(e, "bad.csv:7 (data row 6), column 'time'");
  expect_has(e, "duplicated");
  e = error_of(h + rows_from(0, 5) + "0.02,0.1,0.2,0.3\n" + rows_from(5, 20));
  expect_has(e, "bad.csv:7 (data row 6), column 'time'");
  expect_has(e, "backwards");
  e = error_of(h + rows_from(0, 10) + rows_from(11, 25));  // sample at 0.10 s missing
  expect_has(e, "bad.csv:12 (data row 11), column 'time'");
  expect_has(e, "gap");
  e = error_of(h + rows_from(0, 2) + "0.02,0.1,nan,0.3\n" + rows_from(3, 20));
  expect_has(e, "bad.csv:4 (data row 3), column 'beta'");
  e = error_of(h + rows_from(0, 5));
  expect_has(e, "too few");
  e = error_of(h + rows_from(0, 3) + "0.03,0.1,0.2\n" + rows_from(4, 20));
  expect_has(e, "bad.csv:5");
  e = error_of("time,alpha,beta\n0,1,2\n");
  expect_has(e, "unknown recording header");
  std::string q = "time,forearm_qw,forearm_qx,forearm_qy,forearm_qz,hand_qw,hand_qx,hand_qy,hand_qz\n";
  for (int i = 0; i < 20; ++i) q += std::to_string(0.01 * i) + ",1,0,0,0," + (i == 4 ? "0.9" : "1") + ",0,0,0\n";
  e = error_of(q);
  expect_has(e, "bad.csv:6 (data row 5), column 'hand_qw'");
  expect_has(e, "norm");
}

}  // namespace
}  // namespace wristlab
