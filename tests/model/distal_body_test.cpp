#include "wristlab/model/distal_body.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "test_support.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/simulator.hpp"

namespace wristlab {
namespace {

using test::random_posture;
using test::random_velocity;
using Vec = Eigen::Vector3d;

// A screwdriver-like tool: 0.25 kg, off the pointing axis, with products of inertia.
Tool general_tool() {
  Tool t;
  t.mass_kg = 0.25;
  t.com_m = Vec(0.012, -0.085, 0.02);
  t.inertia_kg_m2 << 4e-4, 3e-5, -2e-5,  //
      3e-5, 1e-4, 4e-5,                   //
      -2e-5, 4e-5, 3.6e-4;
  return t;
}

// The tool's own Newton-Euler equations in the world frame, mapped to the joint axes: the
// torque the joints must add to the hand's to move the tool along (q, qd, qdd) against gravity.
Vec tool_newton_euler(const Parameters& p, const Vec& q, const Vec& qd, const Vec& qdd) {
  const Eigen::Matrix3d R = hand_orientation(q);  // hand axes in world components
  const Eigen::Matrix3d J = angular_velocity_jacobian(q);
  const Vec w = R * (J * qd);                                               // world
  const Vec wdot = R * (J * qdd + angular_velocity_jacobian_dot(q, qd) * qd);  // world
  const Vec r = R * p.tool.com_m;
  const Vec a = wdot.cross(r) + w.cross(w.cross(r));
  const Vec force = p.tool.mass_kg * (a + Vec(0.0, 0.0, p.g));  // gravity along -z
  const Eigen::Matrix3d Ic = R * p.tool.inertia_kg_m2 * R.transpose();
  const Vec moment = r.cross(force) + Ic * wdot + w.cross(Ic * w);  // about the wrist centre
  return J.transpose() * (R.transpose() * moment);                   // by virtual power
}

TEST(Tool, InverseDynamicsEqualsTheToolsNewtonEulerAddedToTheHands) {
  // Two derivations of the same rigid-body mechanics: a full inertia tensor about the wrist
  // (parallel axes) in the model, the tool's own momentum balance here. Torques ~0.1-1 N m;
  // they agree to a few hundred ulps.
  const Parameters hand = male_parameters();
  Parameters with = hand;
  with.tool = general_tool();
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const Vec q = random_posture(seed), qd = random_velocity(seed + 100), qdd = 20.0 * random_velocity(seed + 200);
    const Vec expected = inverse_dynamics(DynamicsModel(hand), q, qd, qdd).total + tool_newton_euler(with, q, qd, qdd);
    EXPECT_LT((inverse_dynamics(DynamicsModel(with), q, qd, qdd).total - expected).norm(), 1e-10) << seed;
    EXPECT_LT((inverse_dynamics_total(DynamicsModel(with), q, qd, qdd) - expected).norm(), 1e-10) << seed;
  }
}

TEST(Tool, OnAxisPrincipalToolEqualsALumpedHand) {
  // The closed form: m' = m + m_t, l' = (m l + m_t d) / m', I_Hx' = I_Hx + I_tx + m_t d^2,
  // I_Hy' = I_Hy + I_ty, I_Hz' = I_Hz + I_tz + m_t d^2. The same sums in another order: roundoff.
  const Parameters hand = mean_parameters();
  const double mt = 0.3, d = 0.1, Itx = 2e-4, Ity = 5e-5, Itz = 1.8e-4;
  Parameters with = hand;
  with.tool.mass_kg = mt;
  with.tool.com_m = Vec(0.0, -d, 0.0);
  with.tool.inertia_kg_m2 = Vec(Itx, Ity, Itz).asDiagonal();
  Parameters lumped = hand;
  lumped.m = hand.m + mt;
  lumped.l = (hand.m * hand.l + mt * d) / lumped.m;
  lumped.I_Hx = hand.I_Hx + Itx + mt * d * d;
  lumped.I_Hy = hand.I_Hy + Ity;
  lumped.I_Hz = hand.I_Hz + Itz + mt * d * d;
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const Vec q = random_posture(seed), qd = random_velocity(seed + 100), qdd = 20.0 * random_velocity(seed + 200);
    EXPECT_LT((inverse_dynamics_total(DynamicsModel(with), q, qd, qdd) - inverse_dynamics_total(DynamicsModel(lumped), q, qd, qdd)).norm(), 1e-12);
    EXPECT_LT((gravity_torque(DynamicsModel(with), q) - gravity_torque(DynamicsModel(lumped), q)).norm(), 1e-12);
    EXPECT_NEAR(kinetic_energy(DynamicsModel(with), q, qd), kinetic_energy(DynamicsModel(lumped), q, qd), 1e-12);
  }
  // lumped_hand() is the same fold.
  const Parameters folded = lumped_hand(with);
  EXPECT_NEAR(folded.m, lumped.m, 1e-15);
  EXPECT_NEAR(folded.l, lumped.l, 1e-15);
  EXPECT_NEAR(folded.I_Hx, lumped.I_Hx, 1e-15);
  EXPECT_NEAR(folded.I_Hy, lumped.I_Hy, 1e-15);
  EXPECT_NEAR(folded.I_Hz, lumped.I_Hz, 1e-15);
  EXPECT_FALSE(has_tool(folded));
}

TEST(Tool, GravityTorqueIsTheGradientOfThePotentialWithTheTool) {
  // Central differences, h = 1e-6 rad: truncation ~1e-12, roundoff eps |V| / h ~ 1e-10 N m.
  Parameters p = female_parameters();
  p.tool = general_tool();
  const double h = 1e-6;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Vec q = random_posture(seed);
    for (int i = 0; i < 3; ++i) {
      Vec e = Vec::Zero();
      e[i] = h;
      const double fd = (gravitational_potential(DynamicsModel(p), q + e) - gravitational_potential(DynamicsModel(p), q - e)) / (2 * h);
      EXPECT_NEAR(gravity_torque(DynamicsModel(p), q)[i], fd, 1e-8) << seed << " joint " << i;
    }
  }
}

TEST(Tool, GravityStiffnessIsTheJacobianOfTheGravityTorque) {
  // With and without a tool; central differences of an exact torque as above.
  for (bool tool : {false, true}) {
    Parameters p = mean_parameters();
    if (tool) p.tool = general_tool();
    const double h = 1e-6;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      const Vec q = random_posture(seed);
      const Eigen::Matrix3d G = gravity_stiffness(DynamicsModel(p), q);
      for (int j = 0; j < 3; ++j) {
        Vec e = Vec::Zero();
        e[j] = h;
        const Vec fd = (gravity_torque(DynamicsModel(p), q + e) - gravity_torque(DynamicsModel(p), q - e)) / (2 * h);
        EXPECT_LT((G.col(j) - fd).norm(), 1e-8) << "tool " << tool << " seed " << seed;
      }
      EXPECT_EQ(G, G.transpose());
    }
  }
}

TEST(Tool, EnergyIsConservedWithoutDamping) {
  // Free motion of hand + tool with B = 0: the drift is the integrator's, below 1e-8 J of an
  // energy ~0.1 J at rtol 1e-10 (as for the hand alone), and it falls as rtol tightens.
  Parameters p = mean_parameters();
  p.B.setZero();
  p.tool = general_tool();
  auto drift = [&](double rtol) {
    SimulatorOptions o;
    o.t_end = 2.0;
    o.relative_tolerance = rtol;
    o.absolute_tolerance = rtol * 1e-2;
    const Vec q0(20 * kDeg, -15 * kDeg, 10 * kDeg), qd0(1.0, -0.5, 2.0);
    const SimulationResult r = simulate(p, q0, qd0, [](double, const Vec&, const Vec&) { return Vec::Zero().eval(); }, o);
    EXPECT_TRUE(r.ok()) << r.message;
    const double e0 = kinetic_energy(DynamicsModel(p), q0, qd0) + potential_energy(DynamicsModel(p), q0);
    double worst = 0.0;
    for (std::size_t k = 0; k < r.t.size(); ++k)
      worst = std::max(worst, std::abs(kinetic_energy(DynamicsModel(p), r.q[k], r.qd[k]) + potential_energy(DynamicsModel(p), r.q[k]) - e0));
    return worst;
  };
  const double loose = drift(1e-6), tight = drift(1e-10);
  EXPECT_LT(tight, 1e-8);
  EXPECT_LT(tight, loose / 100.0) << "loose " << loose << " tight " << tight;
}

TEST(Tool, ForwardDynamicsInvertsInverseDynamicsWithTheTool) {
  // qdd -> tau -> qdd through a Cholesky solve of M (condition ~10): ~1e-13 rad/s^2 of ~20.
  Parameters p = male_parameters();
  p.tool = general_tool();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Vec q = random_posture(seed), qd = random_velocity(seed + 1), qdd = 20.0 * random_velocity(seed + 2);
    const Vec tau = inverse_dynamics_total(DynamicsModel(p), q, qd, qdd);
    EXPECT_LT((forward_acceleration(DynamicsModel(p), q, qd, tau) - qdd).norm(), 1e-10) << seed;
  }
}

TEST(Tool, NoToolLeavesTheHandExactlyAsBefore) {
  // A zero tool is no tool: the same bits as the Table 2-3 hand, not merely close.
  const Parameters p = mean_parameters();
  EXPECT_FALSE(has_tool(p));
  const DistalBody b = distal_body(p);
  EXPECT_EQ(b.mass, p.m);
  EXPECT_EQ(b.first_moment, Vec(0.0, -p.m * p.l, 0.0));
  EXPECT_EQ(b.inertia, Eigen::Matrix3d(Vec(p.I_Hx, p.I_Hy, p.I_Hz).asDiagonal()));
}

TEST(Tool, ValidationRefusesImpossibleBodies) {
  Tool t = general_tool();
  EXPECT_EQ(validate(t), "");
  Tool negative = t;
  negative.mass_kg = -0.1;
  EXPECT_NE(validate(negative).find("tool.mass_kg"), std::string::npos);
  Tool asymmetric = t;
  asymmetric.inertia_kg_m2(0, 1) = 1e-4;
  EXPECT_NE(validate(asymmetric).find("symmetric"), std::string::npos);
  Tool indefinite = t;
  indefinite.inertia_kg_m2(0, 0) = -1e-4;
  EXPECT_NE(validate(indefinite).find("positive semi-definite"), std::string::npos);
  Tool triangle;  // principal moments 1, 1, 3: I1 + I2 < I3
  triangle.mass_kg = 0.1;
  triangle.inertia_kg_m2 = Vec(1e-4, 1e-4, 3e-4).asDiagonal();
  EXPECT_NE(validate(triangle).find("triangle inequality"), std::string::npos);
  Tool rod;  // a thin rod along y meets the bound, moments (1, 0, 1): 0 + 1 >= 1
  rod.mass_kg = 0.1;
  rod.inertia_kg_m2 = Vec(1e-4, 0.0, 1e-4).asDiagonal();
  EXPECT_EQ(validate(rod), "");
  Parameters p = mean_parameters();
  p.tool = triangle;
  EXPECT_NE(validate(p).find("triangle"), std::string::npos);
}

TEST(Orthosis, AddsItsImpedanceWhereverKAndBAct) {
  // An orthosis (K_o, B_o) is the joint with K + K_o and B + B_o, bit for bit.
  Parameters braced = mean_parameters();
  braced.orthosis.K << 0.5, 0.05, 0.0, 0.05, 0.8, 0.1, 0.0, 0.1, 1.2;
  braced.orthosis.B = 0.01 * Eigen::Matrix3d::Identity();
  Parameters stiffer = mean_parameters();
  stiffer.K += braced.orthosis.K;
  stiffer.B += braced.orthosis.B;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Vec q = random_posture(seed), qd = random_velocity(seed + 1), qdd = random_velocity(seed + 2);
    EXPECT_EQ(inverse_dynamics_total(DynamicsModel(braced), q, qd, qdd), inverse_dynamics_total(DynamicsModel(stiffer), q, qd, qdd));
    EXPECT_EQ(inverse_dynamics(DynamicsModel(braced), q, qd, qdd).stiffness, stiffer.K * q);
    EXPECT_EQ(static_torque(DynamicsModel(braced), q), static_torque(DynamicsModel(stiffer), q));
    EXPECT_EQ(elastic_potential(DynamicsModel(braced), q), elastic_potential(DynamicsModel(stiffer), q));
  }
  EXPECT_EQ(validate(braced), "");
}

TEST(Orthosis, FieldsAndValidation) {
  Parameters p = mean_parameters();
  find_parameter_field("orthosis.K_ab")->set(p, 0.2);
  EXPECT_EQ(p.orthosis.K(0, 1), 0.2);
  EXPECT_EQ(p.orthosis.K(1, 0), 0.2);
  EXPECT_TRUE(p.K.isApprox(mean_parameters().K, 0.0));
  ASSERT_TRUE(apply_parameter_override(p, "orthosis.B_gg", 0.05));
  EXPECT_EQ(p.orthosis.B(2, 2), 0.05);
  ASSERT_TRUE(apply_parameter_override(p, "tool.mass_kg", 0.2));
  EXPECT_EQ(p.tool.mass_kg, 0.2);
  ASSERT_TRUE(apply_parameter_override(p, "tool.I_xz", 1e-5));
  EXPECT_EQ(p.tool.inertia_kg_m2(2, 0), 1e-5);
  // A negative orthosis stiffness that makes K + K_o indefinite (K_aa ~ 0.79 N m/rad).
  Parameters soft = mean_parameters();
  soft.orthosis.K(0, 0) = -1.0;
  EXPECT_NE(validate(soft).find("K + orthosis.K must be positive definite"), std::string::npos);
  Parameters lopsided = mean_parameters();
  lopsided.orthosis.K(0, 2) = 0.1;  // (2, 0) left 0
  EXPECT_NE(validate(lopsided).find("orthosis.K must be symmetric"), std::string::npos);
  // parameter_fields() is still Table 2-3 and g; the attachments are their own list.
  EXPECT_EQ(parameter_fields().size(), 19u);
  EXPECT_EQ(attachment_fields().size(), 10u + 12u + 15u);  // tool, orthosis, stiffness limits
}

}  // namespace
}  // namespace wristlab
