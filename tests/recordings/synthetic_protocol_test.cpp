#include "wristlab/recordings/synthetic_protocol.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/recordings/recording.hpp"

namespace wristlab {
namespace {

// Rotations built and decomposed exactly: rounding only.
constexpr double kProtocolTol = 1e-12;

TEST(StarTargets, TwentySixDistinctTargetsAllAtFifteenDegrees) {
  const auto targets = star_targets();
  ASSERT_EQ(targets.size(), 26u);
  std::set<std::string> names;
  for (const StarTarget& t : targets) {
    names.insert(t.name);
    const Eigen::Vector3d q = target_posture(t, 15 * kDeg);
    // Eq. 3-9, an independent measure of the rotation from neutral.
    EXPECT_NEAR(rotation_angle_from_neutral(q), 15 * kDeg, kProtocolTol) << t.name;
    // Signs of the joint angles follow the target's directions (P, F, U positive).
    for (int j = 0; j < 3; ++j) {
      const int s = t.signs[static_cast<std::size_t>(j)];
      // A joint not in the target moves only at second order (the Euler sequence's
      // commutator term), at most theta^2 / 2 for a rotation theta.
      if (s == 0) EXPECT_NEAR(q[j], 0.0, 0.5 * std::pow(15 * kDeg, 2)) << t.name << " joint " << j;
      else EXPECT_GT(s * q[j], 0.0) << t.name << " joint " << j;
    }
  }
  EXPECT_EQ(names.size(), 26u);
}

TEST(StarTargets, PureTargetsAreSingleJointRotations) {
  for (const StarTarget& t : star_targets()) {
    const int nonzero = std::abs(t.signs[0]) + std::abs(t.signs[1]) + std::abs(t.signs[2]);
    if (nonzero != 1) continue;
    const Eigen::Vector3d q = target_posture(t, 15 * kDeg);
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(q[j], 15 * kDeg * t.signs[static_cast<std::size_t>(j)], kProtocolTol) << t.name;
  }
  // Pronation is +alpha, a positive turn about the forearm axis y.
  const auto targets = star_targets();
  const auto it = std::find_if(targets.begin(), targets.end(), [](const StarTarget& t) { return t.name == "P"; });
  ASSERT_NE(it, targets.end());
  const StarTarget& p = *it;
  EXPECT_EQ(p.signs, (std::array<int, 3>{1, 0, 0}));
  EXPECT_TRUE(hand_orientation(target_posture(p, 0.1)).isApprox(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix()));
}

TEST(Session, PlanStillPeriodsNoiseAndSeeding) {
  ProtocolOptions o;
  o.repetitions = 2;
  const SyntheticSession s = synthesize_session(o, "comfortable", 0.8, 42);
  ASSERT_EQ(s.plan.size(), 2u * 26u * 2u);
  for (std::size_t k = 1; k < s.plan.size(); ++k) {
    EXPECT_GT(s.plan[k].start_s, s.plan[k - 1].start_s + s.plan[k - 1].duration_s);  // still between
    EXPECT_NE(s.plan[k].outbound, s.plan[k - 1].outbound);                            // out, in, out, ...
  }
  // Noise: its SD over the recording is the configured one (about 50 000 samples: 1 % spread).
  double ss = 0.0;
  for (std::size_t i = 0; i < s.recording.size(); ++i) {
    const double d = s.recording.q[1][i] - s.q_true[1][i];
    ss += d * d;
  }
  EXPECT_NEAR(std::sqrt(ss / s.recording.size()), o.noise_deg * kDeg, 0.03 * o.noise_deg * kDeg);
  // Midway through a movement the fixed-axis rotation has covered half the angle.
  const PlannedMovement& m = s.plan[0];
  const auto i = static_cast<std::size_t>(std::lround((m.start_s + 0.5 * m.duration_s) * o.sample_rate_hz));
  const double tau = (s.recording.time[i] - m.start_s) / m.duration_s;
  const double frac = 10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5);
  const Eigen::Vector3d q(s.q_true[0][i], s.q_true[1][i], s.q_true[2][i]);
  EXPECT_NEAR(rotation_angle_from_neutral(q), frac * 15 * kDeg, 1e-12);
  // Seeded: the same seed gives the same recording, another seed another one.
  const SyntheticSession again = synthesize_session(o, "comfortable", 0.8, 42);
  const SyntheticSession other = synthesize_session(o, "comfortable", 0.8, 43);
  EXPECT_EQ(again.recording.q[0], s.recording.q[0]);
  EXPECT_NE(other.recording.q[0], s.recording.q[0]);
}

TEST(Session, OrientationRecordingRecoversTheAngles) {
  ProtocolOptions o;
  o.repetitions = 1;
  o.noise_deg = 0.0;
  const SyntheticSession s = synthesize_session(o, "fast", 0.3, 3);
  const JointRecording j = joint_angles_from_orientations(orientations_for_session(s, o, 5));
  for (std::size_t i = 0; i < j.size(); i += 7)
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(j.q[k][i], s.q_true[k][i], kProtocolTol);
}

}  // namespace
}  // namespace wristlab
