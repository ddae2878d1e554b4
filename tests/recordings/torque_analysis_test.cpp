#include "wristlab/recordings/torque_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

// Closed-form cases evaluated in double precision.
constexpr double kExactTol = 1e-12;

// Processed signals of n samples at 100 Hz with the given state functions of t.
template <class Q, class QD, class QDD>
ProcessedSignals signals(std::size_t n, Q q, QD qd, QDD qdd) {
  ProcessedSignals s;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.01 * static_cast<double>(i);
    s.time.push_back(t);
    const Eigen::Vector3d a = q(t), b = qd(t), c = qdd(t);
    for (int j = 0; j < 3; ++j) {
      s.q[j].push_back(a[j]);
      s.qd[j].push_back(b[j]);
      s.qdd[j].push_back(c[j]);
    }
    s.speed.push_back(b.norm());
  }
  s.sample_rate_hz = 100.0;
  return s;
}

Parameters stiffness_only() {
  Parameters p = male_parameters();
  p.B.setZero();
  p.g = 0.0;
  return p;
}

// Held still in pure RUD with only K_gg and K_ag: main torque (0, 0, K_gg g), interaction
// (K_ag g, 0, 0); at beta = 0 the Eq. 2-3 magnitudes are plain norms, so R_stiffness =
// |K_ag| / K_gg and M_stiffness = |g| sqrt(K_gg^2 + K_ag^2).
TEST(TorqueAnalysis, StiffnessRatioOfAStillPosture) {
  Parameters p = stiffness_only();
  p.K.setZero();
  p.K(2, 2) = 2.0;
  p.K(0, 2) = p.K(2, 0) = 0.3;
  const double g = 0.2;
  const auto s = signals(11, [&](double) { return Eigen::Vector3d(0, 0, g); },
                         [](double) { return Eigen::Vector3d::Zero(); },
                         [](double) { return Eigen::Vector3d::Zero(); });
  const MovementTorques t = analyze_movement(p, s, {0, 11, 5});
  EXPECT_NEAR(t.R_element[2], 0.3 / 2.0, kExactTol);
  EXPECT_NEAR(t.R, 0.3 / 2.0, kExactTol);  // damping and inertia are zero
  EXPECT_NEAR(t.M[kStiffness], g * std::hypot(2.0, 0.3), kExactTol);
  EXPECT_NEAR(t.M[kInertia], 0.0, kExactTol);
  EXPECT_NEAR(t.duration_s, 0.1, kExactTol);
}

// A damping ramp qdot_alpha = c t: M_damping = B_aa c T / 2 (the trapezoid rule is exact for a
// line); with B diagonal, R_damping = 0.
TEST(TorqueAnalysis, MeanDampingTorqueOfARamp) {
  Parameters p = male_parameters();
  p.B.setZero();
  p.B(0, 0) = 0.05;
  const double c = 2.0;
  const auto s = signals(21, [](double) { return Eigen::Vector3d::Zero(); },
                         [&](double t) { return Eigen::Vector3d(c * t, 0, 0); },
                         [](double) { return Eigen::Vector3d::Zero(); });
  const MovementTorques t = analyze_movement(p, s, {0, 21, 20});
  EXPECT_NEAR(t.M[kDamping], 0.05 * c * 0.2 / 2.0, kExactTol);
  EXPECT_NEAR(t.R_element[1], 0.0, kExactTol);
}

// Still in RUD at gamma with K diagonal: the full gravity torque is glm (0, 0, -cos gamma) and
// Approximations 2 and 3 both use (0, 0, -glm) (their K is the same diagonal), so both err by
// glm (1 - cos gamma), relative to the peak |K_gg gamma - glm cos gamma|; Approximation 1 is
// exact at rest.
TEST(TorqueAnalysis, ApproximationErrorsOfAStillPosture) {
  Parameters p = male_parameters();
  p.K = p.K.diagonal().asDiagonal();
  const double g = 0.25, glm = p.g * p.l * p.m;
  const auto s = signals(6, [&](double) { return Eigen::Vector3d(0, 0, g); },
                         [](double) { return Eigen::Vector3d::Zero(); },
                         [](double) { return Eigen::Vector3d::Zero(); });
  const MovementTorques t = analyze_movement(p, s, {0, 6, 2});
  const double expected = 100.0 * glm * (1.0 - std::cos(g)) / std::abs(p.K(2, 2) * g - glm * std::cos(g));
  EXPECT_NEAR(t.error[0].mean_pct, 0.0, kExactTol);
  EXPECT_NEAR(t.error[1].mean_pct, expected, 1e-10);
  EXPECT_NEAR(t.error[1].max_pct, expected, 1e-10);
  EXPECT_NEAR(t.error[2].mean_pct, expected, 1e-10);
  EXPECT_NEAR(t.M[kGravity], glm * std::cos(g), kExactTol);
}

// The shortcut for Approximation 1 (full total minus the velocity products) is the torque of
// inverse_dynamics(..., kNoVelocity), checked on general states.
TEST(TorqueAnalysis, NoVelocityShortcutEqualsTheApproximation) {
  const Parameters p = female_parameters();
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d q(0.3 * std::sin(k), 0.2 * std::cos(1.3 * k), -0.25 * std::sin(0.7 * k));
    const Eigen::Vector3d qd(2 * std::cos(k), -1.5 * std::sin(2.1 * k), 3 * std::cos(0.4 * k));
    const Eigen::Vector3d qdd(20 * std::sin(3 * k), 10 * std::cos(k), -15 * std::sin(k));
    const TorqueComponents full = inverse_dynamics(DynamicsModel(p), q, qd, qdd, Approximation::kFull);
    const Eigen::Vector3d nov = inverse_dynamics(DynamicsModel(p), q, qd, qdd, Approximation::kNoVelocity).total;
    EXPECT_LT((full.total - full.velocity_product - nov).norm(), 1e-14);
  }
}

// Velocity products count as inertial interaction: a pure-PS spin at beta = 0.3 with constant
// alpha-dot has no acceleration, so the inertia element is c alone and R_inertia has no main
// part (ratio 0 by definition when the main torque vanishes), while Approximation 1 errs by |c|.
TEST(TorqueAnalysis, VelocityProductsAreInertialInteraction) {
  Parameters p = male_parameters();
  p.B.setZero();
  const auto s = signals(5, [](double) { return Eigen::Vector3d(0, 0.3, 0); },
                         [](double) { return Eigen::Vector3d(2, 0, 0); },
                         [](double) { return Eigen::Vector3d::Zero(); });
  const MovementTorques t = analyze_movement(p, s, {0, 5, 2});
  const Eigen::Vector3d c = velocity_product(DynamicsModel(p), {0, 0.3, 0}, {2, 0, 0});
  const double c_mag = joint_torque_magnitude(c, 0.3);
  ASSERT_GT(c_mag, 0.0);
  EXPECT_NEAR(t.M[kInertia], c_mag, kExactTol);
  EXPECT_NEAR(t.R_element[0], 0.0, kExactTol);
  EXPECT_NEAR(t.error[0].mean_pct, 100.0 * c_mag / t.peak_torque, 1e-10);
}

// The fused per-sample kernel against the separate inverse_dynamics() calls of every model and
// the mass matrix's diagonal, on general states well away from neutral (where the
// approximations differ from the full model) and for both parameter sets.
TEST(TorqueAnalysis, SampleKernelEqualsInverseDynamicsOfEveryModel) {
  // The same terms in the same order; only the last bits of the products may differ [N m].
  constexpr double kKernelTol = 1e-14;
  for (const Parameters& p : {male_parameters(), female_parameters()}) {
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d q(0.9 * std::sin(k), 0.6 * std::cos(1.3 * k), -0.4 * std::sin(0.7 * k));
      const Eigen::Vector3d qd(4 * std::cos(k), -3 * std::sin(2.1 * k), 5 * std::cos(0.4 * k));
      const Eigen::Vector3d qdd(60 * std::sin(3 * k), 40 * std::cos(k), -50 * std::sin(k));
      const SampleTorques st = sample_torques(DynamicsModel(p), q, qd, qdd);
      const TorqueComponents full = inverse_dynamics(DynamicsModel(p), q, qd, qdd, Approximation::kFull);
      EXPECT_LT((st.full.acceleration - full.acceleration).norm(), kKernelTol);
      EXPECT_LT((st.full.velocity_product - full.velocity_product).norm(), kKernelTol);
      EXPECT_LT((st.full.damping - full.damping).norm(), kKernelTol);
      EXPECT_LT((st.full.stiffness - full.stiffness).norm(), kKernelTol);
      EXPECT_LT((st.full.gravity - full.gravity).norm(), kKernelTol);
      EXPECT_LT((st.full.total - full.total).norm(), kKernelTol);
      const Eigen::Vector3d main_i = mass_matrix(DynamicsModel(p), q).diagonal().cwiseProduct(qdd);
      EXPECT_LT((st.main_inertia - main_i).norm(), kKernelTol);
      EXPECT_EQ(st.sin_beta, std::sin(q[1]));
      const Approximation models[kApproximationCount] = {
          Approximation::kNoVelocity, Approximation::kLinearized, Approximation::kDecoupled};
      for (int a = 0; a < kApproximationCount; ++a) {
        const Eigen::Vector3d expected = inverse_dynamics(DynamicsModel(p), q, qd, qdd, models[a]).total;
        EXPECT_LT((st.approximation_total[static_cast<std::size_t>(a)] - expected).norm(), kKernelTol)
            << approximation_name(a) << " at k = " << k;
        // The approximation really differs here, so the check can fail.
        EXPECT_GT((expected - full.total).norm(), 1e3 * kKernelTol) << approximation_name(a);
      }
    }
  }
}

TEST(TorqueAnalysis, RefusesASegmentOutsideTheSignals) {
  const auto s = signals(5, [](double) { return Eigen::Vector3d::Zero(); },
                         [](double) { return Eigen::Vector3d::Zero(); },
                         [](double) { return Eigen::Vector3d::Zero(); });
  EXPECT_ANY_THROW(analyze_movement(male_parameters(), s, {2, 9, 3}));
}

}  // namespace
}  // namespace wristlab
