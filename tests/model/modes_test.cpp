#include "wristlab/model/modes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;
constexpr double kRadPerCycle = 2.0 * std::numbers::pi;

// A decoupled joint: no gravity, diagonal K and B; at neutral M is diagonal too
// (Table 2-1: B = C = E = 0 at beta = gamma = 0), so each joint is its own oscillator.
Parameters decoupled() {
  Parameters p = mean_parameters();
  p.g = 0.0;
  p.K = Vec(0.8, 0.9, 2.6).asDiagonal();
  p.B = Vec(0.03, 0.03, 0.09).asDiagonal();
  return p;
}

TEST(Modes, DecoupledSystemEqualsTheClosedForm) {
  // omega_n = sqrt(k / m), zeta = b / (2 sqrt(k m)) per joint; eigen-solution roundoff ~1e-13.
  const Parameters p = decoupled();
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), Vec::Zero());
  ASSERT_TRUE(lin.M.isDiagonal(0.0));
  const ModalAnalysis a = modal_analysis(lin);
  ASSERT_EQ(a.modes.size(), 3u);
  std::vector<std::pair<double, double>> expected;  // (f_n, zeta)
  for (int i = 0; i < 3; ++i) {
    const double k = p.K(i, i), m = lin.M(i, i), b = p.B(i, i);
    expected.emplace_back(std::sqrt(k / m) / kRadPerCycle, b / (2.0 * std::sqrt(k * m)));
  }
  std::sort(expected.begin(), expected.end());
  for (std::size_t i = 0; i < 3; ++i) {
    const Mode& m = a.modes[i];
    EXPECT_EQ(m.kind, ModeKind::kUnderdamped);
    EXPECT_NEAR(m.natural_frequency_hz, expected[i].first, 1e-12 * expected[i].first);
    EXPECT_NEAR(m.damping_ratio, expected[i].second, 1e-12);
    EXPECT_NEAR(m.damped_frequency_hz, expected[i].first * std::sqrt(1 - std::pow(expected[i].second, 2)),
                1e-12 * expected[i].first);
    EXPECT_NEAR(m.undamped_frequency_hz, expected[i].first, 1e-12 * expected[i].first);
    // The shape is one joint, M-normalised: 1 / sqrt(m).
    Eigen::Index joint;
    m.shape.cwiseAbs().maxCoeff(&joint);
    EXPECT_NEAR(m.shape[joint], 1.0 / std::sqrt(lin.M(joint, joint)), 1e-12 / std::sqrt(lin.M(joint, joint)));
    EXPECT_NEAR(m.shape.norm(), std::abs(m.shape[joint]), 1e-12 * m.shape.norm());
  }
}

TEST(Modes, EigenSolutionsHaveTinyResidualsAndNormalisedShapes) {
  // Coupled, with gravity and at a posture away from neutral, for each preset.
  for (const std::string& preset : preset_names()) {
    const LinearizedModel lin = linearize_at_rest(DynamicsModel(preset_parameters(preset)), Vec(30, -20, 10) * kDeg);
    const ModalAnalysis a = modal_analysis(lin);
    EXPECT_LT(a.damped_residual, 1e-10) << preset;
    EXPECT_LT(a.undamped_residual, 1e-10) << preset;
    const Eigen::Matrix3d gram = a.undamped_shapes.transpose() * lin.M * a.undamped_shapes;
    EXPECT_LT((gram - Eigen::Matrix3d::Identity()).norm(), 1e-12) << preset;
    // Each complex pair is one row, each real eigenvalue one (the female wrist has an
    // overdamped mode at this posture: two real eigenvalues).
    std::size_t eigenvalues = 0;
    for (const Mode& m : a.modes) eigenvalues += m.kind == ModeKind::kUnderdamped ? 2 : 1;
    EXPECT_EQ(eigenvalues, 6u) << preset;
    for (std::size_t i = 1; i < a.modes.size(); ++i)
      EXPECT_LE(a.modes[i - 1].natural_frequency_hz, a.modes[i].natural_frequency_hz);
  }
}

TEST(Modes, HeavyDampingIsReportedOverdamped) {
  // Damping 100 times the joint's makes every mode overdamped: six real eigenvalues, each a
  // row with damping ratio 1 (-Re / |lambda|) and no damped frequency.
  Parameters p = decoupled();
  p.B *= 100.0;
  const ModalAnalysis a = modal_analysis(linearize_at_rest(DynamicsModel(p), Vec::Zero()));
  ASSERT_EQ(a.modes.size(), 6u);
  for (const Mode& m : a.modes) {
    EXPECT_EQ(m.kind, ModeKind::kOverdamped);
    EXPECT_DOUBLE_EQ(m.damping_ratio, 1.0);
    EXPECT_EQ(m.damped_frequency_hz, 0.0);
  }
}

TEST(Modes, TotalStiffnessIncludesGravity) {
  // Kt = K + dg/dq: at neutral, dg/dq has g m l in (alpha, beta) only (the Eq. 2-6 gravity
  // -g m l (beta, alpha, 1) differentiated, sign for the holding torque).
  const Parameters p = mean_parameters();
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), Vec::Zero());
  Eigen::Matrix3d expected = p.K;
  expected(0, 1) -= p.g * p.m * p.l;
  expected(1, 0) -= p.g * p.m * p.l;
  EXPECT_LT((lin.K - expected).norm(), 1e-15);
}

TEST(Modes, PosturesOutsideTheRangeAreRefused) {
  const Parameters p = mean_parameters();
  EXPECT_THROW(linearize_at_rest(DynamicsModel(p), Vec(0, 95 * kDeg, 0)), InputError);
  EXPECT_THROW(linearize_at_rest(DynamicsModel(p), Vec(0, 0, -91 * kDeg)), InputError);
  EXPECT_THROW(linearize_at_rest(DynamicsModel(p), Vec(181 * kDeg, 0, 0)), InputError);
  EXPECT_THROW(linearize_at_rest(DynamicsModel(p), Vec(std::nan(""), 0, 0)), InputError);
  EXPECT_NO_THROW(linearize_at_rest(DynamicsModel(p), Vec(180 * kDeg, 90 * kDeg, -90 * kDeg)));
}

}  // namespace
}  // namespace wristlab
