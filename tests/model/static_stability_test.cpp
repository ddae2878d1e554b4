#include "wristlab/model/static_stability.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;

// A point tool on the pointing axis, `distance_m` out along the hand (hand axes: it points along -y).
Parameters with_point_tool(Parameters p, double mass_kg, double distance_m) {
  p.tool.mass_kg = mass_kg;
  p.tool.com_m = Vec(0.0, -distance_m, 0.0);
  return p;
}

// At neutral, the gravity stiffness of a body whose first moment lies along the hand (hand and
// point tool: L = m l + m_t d) is -g L between PS and FE and zero elsewhere: the potential is
// -g L (sin b sin a cos g + sin g cos a), whose Hessian at 0 has only d2/da db = 1.
Eigen::Matrix3d closed_form_kt_at_neutral(const Parameters& p, double first_moment) {
  Eigen::Matrix3d kt = p.K;
  kt(0, 1) -= p.g * first_moment;
  kt(1, 0) -= p.g * first_moment;
  return kt;
}

// The smallest first moment L > 0 at which det(K + G(L)) = 0: with x = K_ab - g L,
// det = K_aa (K_bb K_gg - K_bg^2) - K_gg x^2 + 2 K_ag K_bg x - K_ag^2 K_bb, a quadratic in x that is
// positive (K is positive definite) at x = K_ab between its two roots; as L grows from 0, x falls
// from K_ab and meets the smaller root first.
double collapse_first_moment(const Parameters& p) {
  const Eigen::Matrix3d& K = p.K;
  const double a = K(0, 0), b = K(0, 1), c = K(0, 2), d = K(1, 1), e = K(1, 2), f = K(2, 2);
  const double x = (c * e - std::sqrt(c * c * e * e + f * (a * (d * f - e * e) - c * c * d))) / f;
  EXPECT_LT(x, b);  // the root lies below K_ab: L > 0
  return (b - x) / p.g;
}

TEST(StaticStability, PointToolCollapsesNeutralAtTheClosedFormMass) {
  constexpr double kDistance = 0.10;  // [m], as configs/tool-use.toml
  for (const char* preset : {"male", "female", "mean"}) {
    const Parameters p = preset_parameters(preset);
    // Without a tool: the eigenvalue is that of the closed-form Kt (two eigensolvers of nearly the
    // same matrix: round-off, 1e-12).
    const double lambda0 =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(closed_form_kt_at_neutral(p, p.m * p.l)).eigenvalues()[0];
    EXPECT_NEAR(static_stability(linearize_at_rest(DynamicsModel(p), Vec::Zero())).min_stiffness_nm_per_rad, lambda0,
                1e-12)
        << preset;
    const double collapse_kg = (collapse_first_moment(p) - p.m * p.l) / kDistance;
    ASSERT_GT(collapse_kg, 0.0);
    // 1 % either side of the collapse: the eigenvalue moves by about 1e-2 N m/rad (it falls from
    // 0.6 to 0 over the 0.6 kg), far above round-off.
    for (const double f : {0.99, 1.01}) {
      const StaticStability s =
          static_stability(linearize_at_rest(DynamicsModel(with_point_tool(p, f * collapse_kg, kDistance)), Vec::Zero()));
      EXPECT_EQ(s.stable(), f < 1.0) << preset << " at " << f * collapse_kg << " kg: " << s.min_stiffness_nm_per_rad;
    }
    // At the collapse itself the eigenvalue is zero to the accuracy of the root (1e-12 relative).
    const StaticStability at =
        static_stability(linearize_at_rest(DynamicsModel(with_point_tool(p, collapse_kg, kDistance)), Vec::Zero()));
    EXPECT_NEAR(at.min_stiffness_nm_per_rad, 0.0, 1e-10) << preset;
  }
  // The mean subject's collapse with a tool 10 cm out: 0.638 kg (docs/model.md).
  const Parameters mean = mean_parameters();
  EXPECT_NEAR((collapse_first_moment(mean) - mean.m * mean.l) / kDistance, 0.638, 5e-4);
}

// Kt at q by central second differences of the potential (model/dynamics.hpp), independent of
// gravity_stiffness(): h = 1e-4 rad gives O(h^2) ~ 1e-8 truncation and ~1e-16 / h^2 = 1e-8 round-off.
Eigen::Matrix3d potential_hessian(const DynamicsModel& m, const Vec& q) {
  constexpr double h = 1e-4;
  Eigen::Matrix3d H;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vec ei = Vec::Unit(i) * h, ej = Vec::Unit(j) * h;
      H(i, j) = (potential_energy(m, q + ei + ej) - potential_energy(m, q + ei - ej) - potential_energy(m, q - ei + ej) +
                 potential_energy(m, q - ei - ej)) /
                (4 * h * h);
    }
  return H;
}

TEST(StaticStability, SmallestEigenvalueIsThatOfThePotentialsHessian) {
  // With a 0.5 kg tool, neutral is stable and (30, -30, -30) deg is not (about -0.07 N m/rad).
  const DynamicsModel m(with_point_tool(mean_parameters(), 0.5, 0.10));
  for (const Vec& q_deg : {Vec(0, 0, 0), Vec(30, -30, -30), Vec(-20, 10, 15)}) {
    const Vec q = q_deg * kDeg;
    const StaticStability s = static_stability(linearize_at_rest(m, q));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> fd(potential_hessian(m, q));
    EXPECT_NEAR(s.min_stiffness_nm_per_rad, fd.eigenvalues()[0], 1e-6) << q_deg.transpose();
    EXPECT_NEAR(std::abs(s.softest_direction.dot(fd.eigenvectors().col(0))), 1.0, 1e-6);
    EXPECT_NEAR(s.softest_direction.norm(), 1.0, 1e-12);
  }
  EXPECT_FALSE(static_stability(linearize_at_rest(m, Vec(30, -30, -30) * kDeg)).stable());
  EXPECT_TRUE(static_stability(linearize_at_rest(m, Vec::Zero())).stable());
}

TEST(StaticStability, StiffnessAlongTheCurveIsTheSecondDerivativeOfThePotentialAlongIt) {
  // On the pointing curve of a target, a posture q(alpha0) held by its static torque tau: the
  // potential under the held torque, V(q(alpha)) - tau . q(alpha), has second derivative
  // q'^T Kt q' at alpha0 (its first-order term (grad V - tau) . q'' vanishes there), so
  // t^T Kt t = V'' / |q'|^2. Central differences in alpha, h = 1e-3 rad: O(h^2) truncation
  // ~1e-7 N m/rad, round-off ~1e-16 / h^2 = 1e-10.
  const DynamicsModel m(with_point_tool(mean_parameters(), 0.3, 0.10));
  const Eigen::Vector2d xy = screen_coordinates(Vec(5, 8, -6) * kDeg);  // a target about 10 deg out
  const double alpha0 = 12.0 * kDeg, h = 1e-3;
  const auto q = [&](double a) { return posture_for_screen_point(a, xy).value(); };
  const Vec tau = static_torque(m, q(alpha0));
  const auto v = [&](double a) { return potential_energy(m, q(a)) - tau.dot(q(a)); };
  const double v2 = (v(alpha0 + h) - 2 * v(alpha0) + v(alpha0 - h)) / (h * h);
  const double tangent = ((q(alpha0 + h) - q(alpha0 - h)) / (2 * h)).squaredNorm();
  EXPECT_NEAR(stiffness_along_pointing_curve(linearize_at_rest(m, q(alpha0))), v2 / tangent, 1e-5);
}

TEST(StaticStability, DescriptionNamesThePostureAndTheEigenvalue) {
  const DynamicsModel m(with_point_tool(mean_parameters(), 0.7, 0.10));
  const StaticStability s = static_stability(linearize_at_rest(m, Vec::Zero()));
  ASSERT_FALSE(s.stable());
  const std::string d = describe_static_stability(s);
  EXPECT_NE(d.find("the rest posture (0.00, 0.00, 0.00) deg is not a stable equilibrium"), std::string::npos) << d;
  char value[32];
  std::snprintf(value, sizeof value, "%.4g N m/rad", s.min_stiffness_nm_per_rad);
  EXPECT_NE(d.find(value), std::string::npos) << d;
}

}  // namespace
}  // namespace wristlab
