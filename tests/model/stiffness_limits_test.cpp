// The large-angle stiffness (model/stiffness_limits.hpp, docs/model.md#large-angle-stiffness):
// its energy, torque and stiffness against each other by independent means, energy
// conservation near a limit, and a closed-form static equilibrium.
#include "wristlab/model/stiffness_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/linear_settling.hpp"
#include "wristlab/model/linearization.hpp"
#include "wristlab/model/modes.hpp"
#include "wristlab/model/simulator.hpp"
#include "wristlab/numerics/dual.hpp"
#include "wristlab/numerics/local_function.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;

Parameters nonlinear(Parameters p = mean_parameters()) {
  p.stiffness_limits.emplace();
  return p;
}

// Limits of unequal sides and widths, so that no symmetry hides a sign or an index.
Parameters uneven() {
  Parameters p = nonlinear(male_parameters());
  p.stiffness_limits->theta_minus_deg = {-70.0, -60.0, -25.0};
  p.stiffness_limits->theta_plus_deg = {85.0, 75.0, 35.0};
  p.stiffness_limits->k_minus = {6.0, 12.0, 9.0};
  p.stiffness_limits->k_plus = {14.0, 8.0, 11.0};
  p.stiffness_limits->width_deg = {8.0, 12.0, 6.0};
  return p;
}

// Postures from neutral to the limits' neighbourhoods (the torque is steep there).
std::vector<Vec> postures() {
  return {Vec::Zero(), Vec(20, -30, 10) * kDeg, Vec(-60, 55, -18) * kDeg, Vec(75, -65, 28) * kDeg,
          Vec(-80, 80, 30) * kDeg};
}

// The Hessian of V_el by automatic differentiation nested in itself: exact to rounding, and
// independent of stiffness_matrix(), which writes phi'' out.
Eigen::Matrix3d energy_hessian(const DynamicsModel& m, const Vec& q) {
  const auto energy = [&m](const auto& z, auto& y) { y[0] = dynamics_kernel::elastic_energy(m, z); };
  const AutoDiffFunction<3, 1, decltype(energy)> f(energy);
  Eigen::Matrix3d H;
  const double weight = 1.0;
  EXPECT_TRUE(f.weighted_hessian(q.data(), &weight, H.data()));
  return H;
}

// At neutral phi and its first two derivatives vanish: the Hessian is the measured K. The
// terms are ~1 N m/rad and exact AD carries a few ulps: 1e-12.
TEST(StiffnessLimits, HessianOfTheEnergyAtNeutralIsK) {
  for (const Parameters& p : {nonlinear(), uneven()}) {
    const DynamicsModel m(p);
    EXPECT_LT((energy_hessian(m, Vec::Zero()) - p.K).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stiffness_matrix(m, Vec::Zero()) - p.K).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(stiffness_torque(m, Vec::Zero()).norm(), 1e-15);
    EXPECT_LT(std::abs(elastic_potential(m, Vec::Zero())), 1e-15);
  }
}

// tau_K = dV_el/dq and K(q) = d tau_K/dq by central differences, h = 1e-5 rad: truncation
// h^2 |f'''| / 6 with |f'''| <= k / s^2 ~ 1e3 gives ~2e-8 of a torque ~1 N m, rounding
// eps |V| / h ~ 1e-11; 1e-7 relative to the larger of the value and 1.
TEST(StiffnessLimits, TorqueIsTheEnergysGradientAndStiffnessTheTorquesJacobian) {
  constexpr double h = 1e-5;
  for (const Parameters& p : {nonlinear(), uneven()}) {
    const DynamicsModel m(p);
    for (const Vec& q : postures()) {
      const Vec tau = stiffness_torque(m, q);
      const Eigen::Matrix3d K = stiffness_matrix(m, q);
      for (int j = 0; j < 3; ++j) {
        const Vec dq = h * Vec::Unit(j);
        const double grad = (elastic_potential(m, q + dq) - elastic_potential(m, q - dq)) / (2 * h);
        EXPECT_NEAR(grad, tau[j], 1e-7 * std::max(1.0, std::abs(tau[j]))) << q.transpose() / kDeg;
        const Vec column = (stiffness_torque(m, q + dq) - stiffness_torque(m, q - dq)) / (2 * h);
        for (int i = 0; i < 3; ++i)
          EXPECT_NEAR(column[i], K(i, j), 1e-7 * std::max(1.0, std::abs(K(i, j)))) << q.transpose() / kDeg;
      }
      // The AD Hessian agrees to rounding everywhere, far from neutral too (the terms reach
      // ~20 N m/rad at the limits: 1e-11).
      EXPECT_LT((energy_hessian(m, q) - K).cwiseAbs().maxCoeff(), 1e-11) << q.transpose() / kDeg;
    }
  }
}

// The closed form of one joint alone, the formula typed out: phi_j'(q).
double phi_prime(double q, double lo, double hi, double k_lo, double k_hi, double s) {
  const auto f1 = [&](double x) { return s * (k_hi * std::exp((x - hi) / s) - k_lo * std::exp(-(x - lo) / s)); };
  const double f2_0 = k_hi * std::exp(-hi / s) + k_lo * std::exp(lo / s);
  return f1(q) - f1(0.0) - f2_0 * q;
}

TEST(StiffnessLimits, TorqueEqualsTheFormulaAndIsFarAboveLinearNearTheLimits) {
  const Parameters p = uneven();
  const DynamicsModel m(p);
  const StiffnessLimits& s = *p.stiffness_limits;
  for (const Vec& q : postures()) {
    const Vec tau = stiffness_torque(m, q);
    Vec expected = p.K * q;
    for (std::size_t j = 0; j < 3; ++j)
      expected[static_cast<int>(j)] += phi_prime(q[static_cast<int>(j)], s.theta_minus_deg[j] * kDeg,
                                                 s.theta_plus_deg[j] * kDeg, s.k_minus[j], s.k_plus[j],
                                                 s.width_deg[j] * kDeg);
    // The same operations in another order: a few ulps of torques up to ~5 N m.
    EXPECT_LT((tau - expected).cwiseAbs().maxCoeff(), 1e-13) << q.transpose() / kDeg;
  }
  // At the upper FE limit the limit adds about k^+ s = 8 N m/rad * 0.21 rad = 1.7 N m.
  const Vec at_limit(0, 75 * kDeg, 0);
  EXPECT_GT(stiffness_torque(m, at_limit)[1] - (p.K * at_limit)[1], 1.4);
  EXPECT_GT(stiffness_matrix(m, at_limit)(1, 1), p.K(1, 1) + 7.0);
}

// Dual numbers through the kernel: static_torque's derivatives are K(q) + dg/dq, its values the
// double kernel's; inverse dynamics' stiffness component is tau_K. Rounding only: 1e-12.
TEST(StiffnessLimits, DualNumbersCarryTheLimitTermsAndTheComponentsSumUp) {
  const Parameters p = uneven();
  const DynamicsModel m(p);
  for (const Vec& q : postures()) {
    Eigen::Matrix<Dual<3>, 3, 1> qx;
    for (int i = 0; i < 3; ++i) qx[i] = Dual<3>::variable(q[i], i);
    const Eigen::Matrix<Dual<3>, 3, 1> tau = static_torque(m, qx);
    const Eigen::Matrix3d Kt = stiffness_matrix(m, q) + gravity_stiffness(m, q);
    const Vec hold = static_torque(m, q);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(tau[i].value, hold[i], 1e-12);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(tau[i].derivative[j], Kt(i, j), 1e-11);
    }
    const TorqueComponents c = inverse_dynamics(m, q, Vec(0.3, -0.2, 0.1), Vec(1, 2, -1));
    EXPECT_LT((c.stiffness - stiffness_torque(m, q)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((c.total - inverse_dynamics_total(m, q, Vec(0.3, -0.2, 0.1), Vec(1, 2, -1))).cwiseAbs().maxCoeff(),
              1e-12);
    // The approximations of Section 2.3.3 keep their linear stiffness about neutral.
    EXPECT_EQ(stiffness_torque(m, q, Approximation::kLinearized), Vec(p.K * q));
  }
}

// The light dual numbers of the movement costs and Eigen's AutoDiffScalar of the transcriptions
// carry the exponentials by the same formula (numerics/dual.hpp): the same bits.
TEST(StiffnessLimits, LightDualNumbersEqualAutoDiffScalarBitForBit) {
  using Light = Dual<3>;
  using Eigen3 = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  const DynamicsModel m(uneven());
  for (const Vec& q : postures()) {
    Eigen::Matrix<Light, 3, 1> light;
    Eigen::Matrix<Eigen3, 3, 1> eigen;
    for (int i = 0; i < 3; ++i) {
      light[i] = Light::variable(q[i], i);
      eigen[i] = Eigen3(q[i], 3, i);
    }
    const Eigen::Matrix<Light, 3, 1> tau_light = inverse_dynamics_total(m, light, Eigen::Matrix<Light, 3, 1>(0.5 * light),
                                                                       Eigen::Matrix<Light, 3, 1>(-2.0 * light));
    const Eigen::Matrix<Eigen3, 3, 1> tau_eigen = inverse_dynamics_total(
        m, eigen, Eigen::Matrix<Eigen3, 3, 1>(0.5 * eigen), Eigen::Matrix<Eigen3, 3, 1>(-2.0 * eigen));
    const Light v_light = dynamics_kernel::potential_energy(m, light);
    const Eigen3 v_eigen = dynamics_kernel::potential_energy(m, eigen);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(tau_light[i].value, tau_eigen[i].value());
      EXPECT_EQ(v_light.derivative[i], v_eigen.derivatives()[i]);
      for (int j = 0; j < 3; ++j) EXPECT_EQ(tau_light[i].derivative[j], tau_eigen[i].derivatives()[j]);
    }
    EXPECT_EQ(v_light.value, v_eigen.value());
  }
}

// Without damping or torque the energy T + V_el + V_g is constant; released near the FE limit
// the hand swings between the steep ends. BDF at rtol 1e-10 keeps the drift below 1e-8 J of a
// ~0.7 J energy (as the linear model's test); the limit energy phi holds at the turns is
// ~0.1 J, so a wrong sign or factor in phi' against phi would show by orders of magnitude.
TEST(StiffnessLimits, EnergyIsConservedWithoutDampingNearALimit) {
  Parameters p = nonlinear();
  p.B.setZero();
  const DynamicsModel m(p);
  SimulatorOptions o;
  o.t_end = 1.0;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-12;
  const Vec q0(10 * kDeg, 68 * kDeg, -5 * kDeg), qd0(0.5, 2.0, -0.5);
  const SimulationResult r = simulate(p, q0, qd0, [](double, const Vec&, const Vec&) { return Vec::Zero(); }, o);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto energy = [&](const Vec& q, const Vec& qd) { return kinetic_energy(m, q, qd) + potential_energy(m, q); };
  const double e0 = energy(q0, qd0);
  double drift = 0.0, limit_energy = 0.0, beta_max = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    drift = std::max(drift, std::abs(energy(r.q[k], r.qd[k]) - e0));
    limit_energy = std::max(limit_energy, elastic_potential(m, r.q[k]) - 0.5 * r.q[k].dot(p.K * r.q[k]));
    beta_max = std::max(beta_max, r.q[k][1]);
  }
  EXPECT_GT(beta_max, 68 * kDeg);  // the swing turns in the limit's steep part
  EXPECT_GT(limit_energy, 0.05);   // where phi holds a good part of the energy
  EXPECT_LT(drift, 1e-8);
}

// Lambert's W, w e^w = x for x >= 0, by Halley's iteration to rounding.
double lambert_w(double x) {
  double w = std::log1p(x);
  for (int it = 0; it < 100; ++it) {
    const double e = std::exp(w), f = w * e - x;
    const double step = f / (e * (w + 1) - (w + 2) * f / (2 * w + 2));
    w -= step;
    if (std::abs(step) <= 1e-16 * (1 + std::abs(w))) break;
  }
  return w;
}

// One decoupled joint in closed form: K diagonal, a hand of negligible weight (gravity
// ~1e-15 N m), FE's lower limit so far (-180 deg, 4 deg wide) that its terms are ~1e-19 N m.
// Under a held FE torque tau the equilibrium solves (K_bb - c) b + a s e^(b/s) = tau + f'(0),
// a = k^+ e^(-theta^+/s), c = f''(0) = a, f'(0) = a s:  b = C/A - s W(a/A e^(C/(A s))) with
// A = K_bb - c, C = tau + f'(0). The model's Newton solve (linear_settling) converges to
// rounding and the closed form is exact to rounding: 1e-12 rad.
TEST(StiffnessLimits, StaticEquilibriumOfOneJointMatchesTheClosedForm) {
  Parameters p = nonlinear();
  p.K = Eigen::Vector3d(0.8, 0.9, 2.6).asDiagonal();
  p.m = 1e-15;
  StiffnessLimits& s = *p.stiffness_limits;
  s.theta_minus_deg[1] = -180.0;
  s.width_deg[1] = 4.0;
  const double w = s.width_deg[1] * kDeg, hi = s.theta_plus_deg[1] * kDeg, kp = s.k_plus[1];
  const double a = kp * std::exp(-hi / w);
  const double c2 = a, c1 = w * a;  // f''(0) and f'(0) of the upper limit alone
  const DynamicsModel m(p);
  for (double tau : {0.3, 1.5, 4.0}) {
    const double A = p.K(1, 1) - c2, C = tau + c1;
    const double beta = C / A - w * lambert_w(a / A * std::exp(C / (A * w)));
    // From a degree away, as the simulator's settling hands it a posture.
    const auto settled = linear_settling(m, Vec(0, tau, 0), Vec(0, beta + kDeg, 0), 0.01);
    ASSERT_TRUE(settled) << tau;
    EXPECT_NEAR(settled->equilibrium[1], beta, 1e-12) << tau;
    EXPECT_LT(std::abs(settled->equilibrium[0]) + std::abs(settled->equilibrium[2]), 1e-11);
    // Stiffer than linear: the linear equilibrium tau / K_bb lies beyond it.
    EXPECT_LT(beta, tau / p.K(1, 1));
  }
}

// The linearisation's stiffness is K(q0): toward a limit the modes' frequencies rise.
TEST(StiffnessLimits, ModesStiffenTowardALimit) {
  const Vec flexed(0, 60 * kDeg, 0);
  const LinearizedModel linear = linearize_at_rest(DynamicsModel(mean_parameters()), flexed);
  const LinearizedModel limited = linearize_at_rest(DynamicsModel(nonlinear()), flexed);
  const DynamicsModel m(nonlinear());
  EXPECT_LT((limited.K - linear.K - (stiffness_matrix(m, flexed) - mean_parameters().K)).norm(), 1e-14);
  const ModalAnalysis a = modal_analysis(linear), b = modal_analysis(limited);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  double highest_a = 0, highest_b = 0;
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    highest_a = std::max(highest_a, a.modes[i].undamped_frequency_hz);
    highest_b = std::max(highest_b, b.modes[i].undamped_frequency_hz);
  }
  EXPECT_GT(highest_b, highest_a);
}

TEST(StiffnessLimits, ValidationNamesTheKeyAndTheJoint) {
  StiffnessLimits s;
  EXPECT_EQ(s.validate(), "");
  s.theta_plus_deg[1] = -5;
  EXPECT_NE(s.validate().find("stiffness_limits.theta_plus_deg: beta = -5 deg"), std::string::npos) << s.validate();
  s = StiffnessLimits();
  s.width_deg[2] = 0;
  EXPECT_EQ(s.problem().key, "width_deg");
  EXPECT_EQ(s.problem().joint, 2);
  s = StiffnessLimits();
  s.k_minus[0] = std::nan("");
  EXPECT_NE(s.validate().find("not finite"), std::string::npos);
  s = StiffnessLimits();
  s.k_plus.pop_back();
  EXPECT_NE(s.validate().find("3 entries"), std::string::npos);
  EXPECT_EQ(stiffness_limit_entry("theta_plus_deg", 1), "theta_plus_beta_deg");
  EXPECT_EQ(stiffness_limit_entry("k_minus", 2), "k_minus_gamma");
}

TEST(StiffnessLimits, EntriesAreParameterFieldsThatTurnTheLimitsOn) {
  Parameters p = mean_parameters();
  EXPECT_EQ(fields_in_use(p).size(), parameter_fields().size());
  ASSERT_TRUE(apply_parameter_override(p, "stiffness_limits.k_plus_beta", 12.0));
  ASSERT_TRUE(p.stiffness_limits);
  EXPECT_EQ(p.stiffness_limits->k_plus[1], 12.0);
  EXPECT_EQ(p.stiffness_limits->k_plus[0], 10.0);
  ASSERT_TRUE(apply_parameter_override(p, "stiffness_limits.width_gamma_deg_scale", 2.0));
  EXPECT_EQ(p.stiffness_limits->width_deg[2], 20.0);
  EXPECT_EQ(fields_in_use(p).size(), parameter_fields().size() + 15);
  p.stiffness_limits->theta_minus_deg[0] = 5;
  EXPECT_NE(validate(p).find("theta_minus_deg"), std::string::npos);
}

}  // namespace
}  // namespace wristlab
