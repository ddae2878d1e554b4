// One recording in every format the readers take (CSV, .sto, .mot, .mat v5 and v7.3, a struct, a
// matrix through the column mapping), an OpenSim-written inverse-kinematics file of a full-body
// model read with the model's names, and recordings at variable steps resampled: each through
// the Chapter 2 torque analysis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/table_file.hpp"
#include "wristlab/recordings/recording.hpp"
#include "wristlab/recordings/torque_config.hpp"
#include "wristlab/recordings/torque_study.hpp"

namespace wristlab {
namespace {

std::string data(const std::string& path) { return std::string(WRISTLAB_SOURCE_DIR) + "/tests/data/" + path; }

std::vector<MovementRecord> torques_of(const std::string& path, const RecordingOptions& o = {}) {
  TorqueStudyConfig c = torque_study_of_recording(path, "mean", o);
  c.header.threads = 1;
  return run_torque_study(c).movements;
}

void expect_same_torques(const std::vector<MovementRecord>& a, const std::vector<MovementRecord>& b, double tol,
                         const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const MovementTorques &x = a[i].torques, &y = b[i].torques;
    EXPECT_EQ(x.start_s, y.start_s) << what;
    EXPECT_NEAR(x.mean_torque, y.mean_torque, tol) << what << " movement " << i;
    EXPECT_NEAR(x.peak_torque, y.peak_torque, tol) << what << " movement " << i;
    for (int e = 0; e < 4; ++e) EXPECT_NEAR(x.M[e], y.M[e], tol) << what << " movement " << i << " element " << e;
  }
}

TEST(RecordingFormats, OneRecordingInEveryFormatGivesTheSameTorques) {
  test::TempDir dir;
  const std::string csv = data("mat/recording.csv");
  const auto reference = torques_of(csv);
  ASSERT_EQ(reference.size(), 3u);  // the three movements of recording.csv
  const CsvTable table = read_csv_file(csv);
  write_table_file(dir.file("r.sto"), table, "recording");
  write_table_file(dir.file("r.mot"), table, "recording");
  // The same numbers: the same torques, bit for bit but for summation order (1e-12 N m).
  for (const std::string& path : {dir.file("r.sto"), data("mat/recording_v5.mat"), data("mat/recording_struct.mat"),
                                  data("mat/recording_v73.mat")})
    expect_same_torques(torques_of(path), reference, 1e-12, path);
  // Through degrees with 17 digits: angles within 1e-15 rad, torques within 1e-9 N m (the
  // second derivative of a 1e-15 rad rounding at 200 Hz is 1e-15 * 200^2 = 4e-11 rad/s^2).
  expect_same_torques(torques_of(dir.file("r.mot")), reference, 1e-9, "r.mot");
  // A matrix with its columns named by the mapping.
  RecordingOptions o;
  o.mapping.columns = {"data(:,1)", "data(:,2)", "data(:,3)", "data(:,4)"};
  expect_same_torques(torques_of(data("mat/recording_matrix.mat"), o), reference, 1e-12, "matrix");
}

TEST(RecordingFormats, OpenSimInverseKinematicsOfAFullBodyModelWithItsNames) {
  // An inverse-kinematics result OpenSim wrote (tests/data/README.md): 38 coordinates, the
  // arm's pro_sup_r, wrist_flex_r, wrist_dev_r and their _l twins, in degrees.
  const std::string mot = data("opensim/subject02_running_ik.mot");
  RecordingOptions o;
  o.mapping.opensim_coordinates = true;
  try {  // MoBL-ARMS's names: not in this file, and the message says what to give
    read_recording(mot, o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("give --side r|l"), std::string::npos) << e.what();
  }
  o.mapping.opensim_model = OpenSimModel::kFullBody;
  o.mapping.side = BodySide::kRight;
  const auto named = torques_of(mot, o);
  EXPECT_GE(named.size(), 3u);  // the arm swing's pronation and supination

  // The file renamed by hand gives the same movements and torques, exactly.
  test::TempDir dir;
  std::string text = test::read_text(mot);
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\tpro_sup_r\t", "\talpha\t"}, {"\twrist_flex_r\t", "\tbeta\t"}, {"\twrist_dev_r\t", "\tgamma\t"}}) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  expect_same_torques(torques_of(dir.write("renamed.mot", text)), named, 0.0, "renamed");
  // The left arm is another recording.
  o.mapping.side = BodySide::kLeft;
  const JointRecording left = read_recording(mot, o), right = read_recording(dir.file("renamed.mot"));
  EXPECT_NE(left.q[0][0], right.q[0][0]);
}

// The three minimum-jerk movements of recording.csv as a function of time [rad].
Eigen::Vector3d movement_at(double t) {
  struct Move { double t0, t1; Eigen::Vector3d d; };
  const Move moves[3] = {{0.2, 0.7, {0.3, -0.2, 0.1}}, {0.9, 1.3, {-0.2, 0.35, -0.15}}, {1.5, 1.85, {0.25, 0.1, 0.2}}};
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  for (const Move& m : moves) {
    const double s = std::clamp((t - m.t0) / (m.t1 - m.t0), 0.0, 1.0);
    q += m.d * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
  }
  return q;
}

std::string recording_text(const std::vector<double>& times) {
  std::string s = "time,alpha,beta,gamma\n";
  for (double t : times) {
    const Eigen::Vector3d q = movement_at(t);
    s += format_double(t) + "," + format_double(q[0]) + "," + format_double(q[1]) + "," + format_double(q[2]) + "\n";
  }
  return s;
}

TEST(RecordingFormats, VariableStepsResampledGiveTheTorquesOfUniformSampling) {
  // The movements written at an integrator's irregular steps (0.5 to 4.5 ms, so gaps over 1.5
  // times the median) and at 200 Hz.
  test::TempDir dir;
  std::mt19937 rng(28);
  std::uniform_real_distribution<double> step(0.5e-3, 4.5e-3);
  std::vector<double> irregular{0.0};
  while (irregular.back() < 2.0) irregular.push_back(irregular.back() + step(rng));
  irregular.back() = 2.0;
  std::vector<double> uniform;
  for (int k = 0; k <= 400; ++k) uniform.push_back(k / 200.0);
  const std::string variable = dir.write("variable.csv", recording_text(irregular));
  try {
    read_recording(variable);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a recording at variable steps is read with resample_hz"), std::string::npos)
        << e.what();
  }
  RecordingOptions o;
  o.resample_hz = 200;
  const JointRecording r = read_recording(variable, o);
  ASSERT_EQ(r.size(), 401u);
  EXPECT_EQ(r.time[200], 1.0);
  const auto resampled = torques_of(variable, o);
  const auto sampled = torques_of(dir.write("uniform.csv", recording_text(uniform)));
  ASSERT_EQ(resampled.size(), 3u);
  // The spline misses the minimum-jerk profile by O(h^3) where its jerk jumps (each movement's
  // start and end), about 1e-6 rad; after the 20 Hz filter and two derivatives the torques
  // (mean magnitudes 0.27-0.31 N m here) differ by 5e-8 N m at most (measured), within 5e-7.
  expect_same_torques(resampled, sampled, 5e-7, "resampled");
}

TEST(RecordingFormats, OpenSimsComputedMuscleControlOutputIsReadResampled) {
  const std::string sto = data("opensim/subject02_Kinematics_q.sto");
  RecordingOptions o;
  o.mapping.opensim_coordinates = true;
  o.mapping.opensim_model = OpenSimModel::kFullBody;
  o.mapping.side = BodySide::kRight;
  EXPECT_THROW(read_recording(sto, o), InputError);  // its steps: 0.8 to 6.5 ms
  o.resample_hz = 200;
  const JointRecording r = read_recording(sto, o);
  ASSERT_GT(r.size(), 50u);
  for (std::size_t i = 1; i < r.size(); ++i) EXPECT_NEAR(r.time[i] - r.time[i - 1], 5e-3, 1e-12);
  EXPECT_NEAR(r.q[0][0], 10.04742768 * std::numbers::pi / 180, 1e-12);  // pro_sup_r of the file's first row
}

}  // namespace
}  // namespace wristlab
