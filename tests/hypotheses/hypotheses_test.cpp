// Physics and solver checks of the seven hypotheses of the redundancy study (Section 3.2.2).

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <thread>
#include <toml++/toml.h>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/interaction_plan.hpp"
#include "wristlab/study/movement_cost.hpp"
#include "wristlab/study/static_posture.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {
namespace {

using test::make_hypothesis_with;

std::vector<Target> every(double step_deg, double radius_deg = 15.0) {
  std::vector<Target> out;
  for (double a = 0.0; a < 360.0 - 1e-9; a += step_deg) out.push_back(make_target(a, radius_deg));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Static hypotheses: the curve minimum and the two NLP solutions agree
// ---------------------------------------------------------------------------------------------

// Brent resolves the curve minimum from cost values (x to ~sqrt(eps) relative, ~1e-6 deg);
// SLSQP and Ipopt stop on KKT tolerances 1e-10. 1e-5 deg is well above both, well below any
// physically meaningful difference.
constexpr double kStaticAgreementDeg = 1e-5;

TEST(StaticHypotheses, CurveMinimumSlsqpAndIpoptAgree) {
  const Parameters p = mean_parameters();
  for (const char* name : {"postural_effort", "potential_energy", "path_length"}) {
    const auto h = make_hypothesis_with(name, "cross_check = true\n");
    for (const Target& t : every(45.0)) {
      const Prediction pr = h->predict(p, t);
      SCOPED_TRACE(std::string(name) + " at " + std::to_string(t.angle_deg) + " deg");
      EXPECT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
      ASSERT_TRUE(pr.diagnostics.count("slsqp_delta_ps_deg"));
      ASSERT_TRUE(pr.diagnostics.count("ipopt_delta_ps_deg"));
      EXPECT_NEAR(pr.diagnostics.at("slsqp_delta_ps_deg"), pr.delta_ps / kDeg, kStaticAgreementDeg);
      EXPECT_NEAR(pr.diagnostics.at("ipopt_delta_ps_deg"), pr.delta_ps / kDeg, kStaticAgreementDeg);
      // The NLPs cannot beat the global curve minimum by more than their constraint tolerance
      // allows (cost gradients are O(1) per rad, constraints met to 1e-10).
      EXPECT_GE(pr.diagnostics.at("slsqp_cost"), pr.cost - 1e-9);
      EXPECT_GE(pr.diagnostics.at("ipopt_cost"), pr.cost - 1e-9);
      EXPECT_LT(pr.pointing_error, 1e-12);  // on the exact pointing curve
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Path length: analytic solution and symmetry
// ---------------------------------------------------------------------------------------------

// The smallest rotation that turns the neutral pointing direction u = (0, -1, 0) onto the target
// d is the rotation by angle(u, d) = R about u x d (any other rotation mapping u to d is longer),
// so the minimum of Eq. 3-9 is the target radius and its PS angle follows by inverse kinematics.
TEST(PathLength, IsTheSwingRotationOntoTheTarget) {
  const Parameters p = mean_parameters();
  const auto h = make_hypothesis("path_length");
  for (const Target& t : every(20.0)) {
    const Eigen::Vector3d u(0, -1, 0);
    const Eigen::Matrix3d swing =
        Eigen::AngleAxisd(angle_between(u, t.direction), u.cross(t.direction).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d q = joint_angles(swing);
    const Prediction pr = h->predict(p, t);
    EXPECT_NEAR(pr.cost, t.radius_deg * kDeg, 1e-12);
    EXPECT_NEAR(pr.delta_ps, q[0], 1e-7) << t.angle_deg;  // Brent on values: ~sqrt(eps)
  }
}

// Mirroring the world in x (S = diag(-1, 1, 1)) maps Ry(a) Rz(b) Rx(g) to Ry(-a) Rz(-b) Rx(g)
// and the target theta to -theta; mirroring in z maps it to Ry(-a) Rz(b) Rx(-g) and theta to
// 180 - theta. The rotation angle (trace) is unchanged by both. Hence
// Delta-PS(theta) = -Delta-PS(-theta) = -Delta-PS(180 - theta) = Delta-PS(theta + 180):
// zero at 0, 90, 180, 270 deg and two cycles per revolution.
TEST(PathLength, IsOddAboutBothScreenAxes) {
  const Parameters p = mean_parameters();
  const auto h = make_hypothesis("path_length");
  constexpr double kTol = 1e-6;  // Brent's resolution of each minimum, in degrees
  for (double th : {10.0, 35.0, 50.0, 80.0, 125.0}) {
    const double d = h->predict(p, make_target(th, 15.0)).delta_ps / kDeg;
    EXPECT_NEAR(h->predict(p, make_target(360.0 - th, 15.0)).delta_ps / kDeg, -d, kTol);
    EXPECT_NEAR(h->predict(p, make_target(180.0 - th, 15.0)).delta_ps / kDeg, -d, kTol);
    EXPECT_NEAR(h->predict(p, make_target(180.0 + th, 15.0)).delta_ps / kDeg, d, kTol);
  }
  for (double th : {0.0, 90.0, 180.0, 270.0})
    EXPECT_NEAR(h->predict(p, make_target(th, 15.0)).delta_ps / kDeg, 0.0, kTol);
}

// ---------------------------------------------------------------------------------------------
// Work and effort
// ---------------------------------------------------------------------------------------------

// Rest to rest, the inertial and velocity-product torques do no net work, so the work of the
// full inverse-dynamics torques equals V(q_f) - V(0) plus the damping dissipation. For the
// minimum-jerk profile the dissipation is also known in closed form: the integral of s'(t)^2
// is 10 / (7 T), so it equals 10 / (7 T) q_f^T B q_f.
TEST(MovementCost, WorkIsPotentialEnergyPlusDissipation) {
  const Parameters p = mean_parameters();
  MovementCostOptions gl, ms;
  gl.quadrature = MovementQuadrature::kGaussLegendre;
  ms.quadrature = MovementQuadrature::kThesis1ms;
  const MovementQuadratureRule rule_gl(gl), rule_ms(ms);
  for (const Eigen::Vector3d& qf : {Eigen::Vector3d(0.3, -0.2, 0.25), Eigen::Vector3d(-0.6, 0.1, -0.3),
                                   Eigen::Vector3d(1.0, 0.4, 0.4)}) {
    const double dV = potential_energy(DynamicsModel(p), qf) - potential_energy(DynamicsModel(p), Eigen::Vector3d::Zero());
    const double diss = movement_dissipation(p, qf, rule_gl);
    EXPECT_NEAR(diss, 10.0 / (7.0 * gl.duration_s) * qf.dot(p.B * qf), 1e-15);
    // Gauss-Legendre integrates these smooth integrands to rounding error.
    EXPECT_NEAR(movement_work(p, qf, rule_gl), dV + diss, 1e-13);
    // The 1 ms trapezoid has an O(h^2) error: about 1e-7 relative here.
    EXPECT_NEAR(movement_work(p, qf, rule_ms), dV + diss, 1e-6 * std::abs(dV + diss));
  }
}

// The exact gradients (dual numbers through the minimum-jerk path and the dynamics) against
// central differences of the cost, under each quadrature. Step h = 1e-6 rad: truncation
// ~h^2 |f'''| ~ 1e-12 and roundoff ~eps |f| / h ~ 1e-11 for costs ~0.1; 1e-8 leaves room.
TEST(MovementCost, ExactGradientsEqualCentralDifferences) {
  Parameters p = mean_parameters();
  p.orthosis.B(0, 0) = 0.05;  // the dissipation of an orthosis enters both costs
  const DynamicsModel m(p);
  MovementCostOptions options[3];
  options[1].quadrature = MovementQuadrature::kGaussLegendre;
  options[2].quadrature = MovementQuadrature::kThesis1ms;
  constexpr double h = 1e-6;
  for (const MovementCostOptions& o : options) {
    const MovementQuadratureRule rule(o);
    for (const Eigen::Vector3d& qf : {Eigen::Vector3d(0.3, -0.2, 0.25), Eigen::Vector3d(-0.6, 0.1, -0.3)}) {
      const CostAndGradient w = movement_work_and_gradient(m, qf, rule);
      const CostAndGradient e = movement_effort_and_gradient(m, qf, rule);
      EXPECT_NEAR(w.value, movement_work(p, qf, rule), 1e-15);
      EXPECT_NEAR(e.value, movement_effort(p, qf, rule), 1e-15);
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d up = qf, down = qf;
        up[i] += h;
        down[i] -= h;
        EXPECT_NEAR(w.gradient[i], (movement_work(m, up, rule) - movement_work(m, down, rule)) / (2 * h), 1e-8);
        EXPECT_NEAR(e.gradient[i], (movement_effort(m, up, rule) - movement_effort(m, down, rule)) / (2 * h), 1e-8);
      }
    }
  }
}

// The same with a tool off the pointing axis (a general body inertia and first moment) at postures
// across the joint range, for the default rule the effort hypothesis minimises. The costs are
// ~0.1-1, so the step and tolerance above hold.
TEST(MovementCost, ExactGradientsEqualCentralDifferencesWithATool) {
  Parameters p = mean_parameters();
  p.tool.mass_kg = 0.3;
  p.tool.com_m = Eigen::Vector3d(0.01, -0.09, 0.02);
  p.tool.inertia_kg_m2 << 4e-4, 3e-5, -2e-5, 3e-5, 1e-4, 4e-5, -2e-5, 4e-5, 3.6e-4;
  const DynamicsModel m(p);
  const MovementQuadratureRule rule{MovementCostOptions{}};
  constexpr double h = 1e-6;
  for (unsigned seed = 0; seed < 6; ++seed) {
    const Eigen::Vector3d qf = test::random_posture(seed).cwiseProduct(Eigen::Vector3d(0.8, 1.2, 1.2));
    const CostAndGradient w = movement_work_and_gradient(m, qf, rule);
    const CostAndGradient e = movement_effort_and_gradient(m, qf, rule);
    // Eigen may sum the double products in another order than the dual ones: a few ulps.
    EXPECT_NEAR(e.value, movement_effort(m, qf, rule), 1e-14);
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d up = qf, down = qf;
      up[i] += h;
      down[i] -= h;
      EXPECT_NEAR(w.gradient[i], (movement_work(m, up, rule) - movement_work(m, down, rule)) / (2 * h), 1e-8);
      EXPECT_NEAR(e.gradient[i], (movement_effort(m, up, rule) - movement_effort(m, down, rule)) / (2 * h), 1e-8)
          << "seed " << seed << ", component " << i;
    }
  }
}

// The default rule computes the work by the work-energy theorem; the 32-node Gauss-Legendre sum
// of tau . qdot integrates the same smooth integrand to rounding error (1e-13 J, as above),
// with a tool off the pointing axis and an orthosis too.
TEST(MovementCost, ClosedFormWorkEqualsTheQuadrature) {
  Parameters with_both = mean_parameters();
  with_both.tool.mass_kg = 0.3;
  with_both.tool.com_m = Eigen::Vector3d(0.01, -0.09, 0.02);
  with_both.tool.inertia_kg_m2 = 2e-4 * Eigen::Matrix3d::Identity();
  with_both.orthosis.K(1, 1) = 0.8;
  with_both.orthosis.B(2, 2) = 0.03;
  MovementCostOptions gl;
  gl.quadrature = MovementQuadrature::kGaussLegendre;
  const MovementQuadratureRule closed{MovementCostOptions{}}, quadrature(gl);
  for (const Parameters& p : {mean_parameters(), with_both})
    for (const Eigen::Vector3d& qf : {Eigen::Vector3d(0.3, -0.2, 0.25), Eigen::Vector3d(-0.6, 0.1, -0.3)})
      EXPECT_NEAR(movement_work(p, qf, closed), movement_work(p, qf, quadrature), 1e-13);
}

// The overloads on a model built once are the Parameters ones, bit for bit.
TEST(MovementCost, ModelOverloadsEqualTheParametersOnes) {
  const Parameters p = mean_parameters();
  const DynamicsModel m(p);
  const MovementQuadratureRule rule{MovementCostOptions{}};
  const Eigen::Vector3d qf(0.4, -0.3, 0.2);
  EXPECT_EQ(movement_work(m, qf, rule), movement_work(p, qf, rule));
  EXPECT_EQ(movement_effort(m, qf, rule), movement_effort(p, qf, rule));
}

TEST(MovementCost, EndpointTermReproducesTheTrapezoidRule) {
  // Effort: Gauss-Legendre (32 nodes) is the exact integral to ~1e-10 relative; the trapezoid
  // on a step h differs from it by (h^2/12)(f'(T) - f'(0)) + O(h^4). For h = 1 ms and 0.2 ms
  // the default rule (Gauss-Legendre + that term) must match the literal trapezoid rule.
  const Parameters p = mean_parameters();
  for (double h : {1e-3, 2e-4}) {
    MovementCostOptions literal, fast, exact;
    literal.quadrature = MovementQuadrature::kThesis1ms;
    literal.step_s = fast.step_s = h;
    exact.quadrature = MovementQuadrature::kGaussLegendre;
    for (const Eigen::Vector3d& qf : {Eigen::Vector3d(0.5, -0.2, 0.2), Eigen::Vector3d(-0.3, 0.25, -0.1)}) {
      const double a = movement_effort(p, qf, MovementQuadratureRule(literal));
      const double b = movement_effort(p, qf, MovementQuadratureRule(fast));
      const double c = movement_effort(p, qf, MovementQuadratureRule(exact));
      EXPECT_NEAR(b, a, 1e-9 * a);  // GL's own error ~1e-10 relative
      EXPECT_GT(std::abs(a - c), 10 * std::abs(a - b)) << h;  // the endpoint term is what matters
    }
  }
}

// The quadrature must not change the prediction: the default rule against the thesis's 1 ms
// rule, within 1e-6 deg of Delta-PS.
constexpr double kQuadratureDeltaPsDeg = 1e-6;

TEST(MovementHypotheses, GaussLegendreMatchesTheThesisRule) {
  const Parameters p = mean_parameters();
  for (const char* name : {"work", "effort"}) {
    const auto gl = make_hypothesis(name);
    const auto ms = make_hypothesis_with(name, "quadrature = \"thesis_1ms\"\n");
    for (double th : {0.0, 100.0, 225.0, 315.0}) {
      const Target t = make_target(th, 15.0);
      const Prediction a = gl->predict(p, t), b = ms->predict(p, t);
      SCOPED_TRACE(std::string(name) + " at " + std::to_string(th));
      ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
      ASSERT_EQ(b.status, PredictionStatus::kOk) << b.reason;
      EXPECT_NEAR(a.delta_ps / kDeg, b.delta_ps / kDeg, kQuadratureDeltaPsDeg);
    }
  }
}

// SLSQP and Ipopt from the same starts find the same optimum (the thesis used SQP and GRG for
// the same purpose). Effort is flat along the pointing curve near its optimum: a Delta-PS
// change of 3e-4 deg changes the cost by ~1e-12 relative, the resolution of central-difference
// gradients and of the solvers' stopping tests. 1e-3 deg covers that and is physically nil.
constexpr double kMovementSolversDeg = 1e-3;

TEST(MovementHypotheses, SlsqpAndIpoptAgree) {
  const Parameters p = mean_parameters();
  for (const char* name : {"work", "effort"}) {
    const auto h = make_hypothesis_with(name, "cross_check = true\nstarts = 3\n");
    for (const Target& t : every(40.0)) {
      const Prediction pr = h->predict(p, t);
      SCOPED_TRACE(std::string(name) + " at " + std::to_string(t.angle_deg));
      EXPECT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
      EXPECT_LT(pr.diagnostics.at("solver_spread_deg"), kMovementSolversDeg);
      std::printf("%s %5.1f deg: SLSQP-Ipopt Delta-PS spread %.2e deg\n", name, t.angle_deg,
                  pr.diagnostics.at("solver_spread_deg"));
      EXPECT_LT(pr.diagnostics.at("solver_posture_spread_deg"), kMovementSolversDeg);
      // The optimum lies on the pointing tolerance (the cost falls towards neutral).
      EXPECT_NEAR(pr.pointing_error / kDeg, 0.057, 1e-6);
    }
  }
}

TEST(MovementHypotheses, RespectTheJointBounds) {
  const Parameters p = mean_parameters();
  const auto h = make_hypothesis_with("effort", "ps_limit_deg = 20\n");
  for (const Target& t : every(30.0)) {
    const Prediction pr = h->predict(p, t);
    EXPECT_LE(std::abs(pr.delta_ps), 20.0 * kDeg + 1e-10);
    EXPECT_LE(std::abs(pr.posture[1]), 30.0 * kDeg + 1e-10);
    EXPECT_LE(std::abs(pr.posture[2]), 30.0 * kDeg + 1e-10);
  }
}

// ---------------------------------------------------------------------------------------------
// Interaction hypotheses
// ---------------------------------------------------------------------------------------------

TEST(Interaction, BaselineIsThePsRowOfTheNeutralStaticTorque) {
  const Parameters p = mean_parameters();
  EXPECT_EQ(ps_baseline_torque(DynamicsModel(p)), 0.0);  // g(0) = (0, 0, -g l m), K 0 = 0
  EXPECT_NEAR(static_torque(DynamicsModel(p), Eigen::Vector3d::Zero())[2], -p.g * p.l * p.m, 1e-15);
}

// Newton on K q + g(q) = tau with a central-difference Jacobian, independent of the simulator.
Eigen::Vector3d static_equilibrium(const Parameters& p, const Eigen::Vector3d& tau,
                                   Eigen::Vector3d q) {
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector3d r = static_torque(DynamicsModel(p), q) - tau;
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d h = Eigen::Vector3d::Zero();
      h[k] = 1e-6;
      J.col(k) = (static_torque(DynamicsModel(p), q + h) - static_torque(DynamicsModel(p), q - h)) / 2e-6;
    }
    const Eigen::Vector3d dq = J.fullPivLu().solve(r);
    q -= dq;
    if (dq.norm() < 1e-15) break;
  }
  return q;
}

TEST(Interaction, SettlesAtTheStaticEquilibriumOfTheHeldTorques) {
  const Parameters p = mean_parameters();
  const auto h = make_hypothesis("interaction");
  // The settling rule stops at 1e-5 deg/s; the slowest mode decays within ~0.1 s, so the
  // remaining distance to equilibrium is below ~1e-6 deg.
  constexpr double kEquilibriumDeg = 1e-5;
  for (const Target& t : every(30.0)) {
    const Prediction pr = h->predict(p, t);
    ASSERT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
    const Eigen::Vector3d tau(ps_baseline_torque(DynamicsModel(p)), pr.diagnostics.at("fe_torque_nm"),
                              pr.diagnostics.at("rud_torque_nm"));
    const Eigen::Vector3d q_eq = static_equilibrium(p, tau, Eigen::Vector3d::Zero());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(pr.posture[k] / kDeg, q_eq[k] / kDeg, kEquilibriumDeg);
  }
}

// The tight reference of the interaction tests: BDF, so that it is a second method beside the
// defaults' Adams, at tolerances 1e-12 / 1e-14.
const std::string kTightBdf = "relative_tolerance = 1e-12\nabsolute_tolerance = 1e-14\nmethod = \"bdf\"\n";

TEST(Interaction, DefaultIntegratorSettingsMatchTightOnes) {
  const Parameters p = mean_parameters();
  const auto fast = make_hypothesis("interaction");
  const auto tight =
      make_hypothesis_with("interaction", kTightBdf + "settle_speed_deg_s = 1e-9\noutput_dt_s = 0.001\n");
  for (const Target& t : every(45.0)) {
    const double a = fast->predict(p, t).delta_ps / kDeg, b = tight->predict(p, t).delta_ps / kDeg;
    EXPECT_NEAR(a, b, 1e-6) << t.angle_deg;  // the brief's bound on Delta-PS
  }
}

// The former defaults, BDF with CVODE's finite-difference Newton matrix: only the method and the
// Newton matrix differ, not the equations, so Delta-PS is within the same 1e-6 deg of the tight
// solution as the defaults (Adams, exact matrix).
TEST(Interaction, BdfWithFiniteDifferenceJacobianMatchesTightSettings) {
  const Parameters p = mean_parameters();
  const auto former =
      make_hypothesis_with("interaction", "method = \"bdf\"\njacobian = \"finite_differences\"\n");
  const auto tight =
      make_hypothesis_with("interaction", kTightBdf + "settle_speed_deg_s = 1e-9\noutput_dt_s = 0.001\n");
  for (const Target& t : every(45.0)) {
    const Prediction a = former->predict(p, t);
    ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
    EXPECT_NEAR(a.delta_ps / kDeg, tight->predict(p, t).delta_ps / kDeg, 1e-6) << t.angle_deg;
  }
}

// The closed-form settling (model/linear_settling.hpp) against CVODE integrating the settling
// to the end at tight tolerances, with the same rule for the settled sample. The difference is
// the movement's own integration error at the default tolerances and the linearisation's
// neglected quadratic terms, each of order 1e-9 deg here; 1e-8 deg is far inside the 1e-6 deg
// to which Delta-PS is resolved, and the old integration to the end differs by up to 6e-7.
TEST(Interaction, LinearSettlingMatchesIntegratingToTheEnd) {
  const auto fast = make_hypothesis("interaction");
  const auto integrated = make_hypothesis_with("interaction",
                                    "settle_linear_radius_deg = 0\n" + kTightBdf);
  for (const Parameters& p : {mean_parameters(), male_parameters(), female_parameters()}) {
    for (const Target& t : every(30.0)) {
      const Prediction a = fast->predict(p, t), b = integrated->predict(p, t);
      ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
      EXPECT_EQ(a.diagnostics.at("linear_settling_from_s"), 0.5);  // used, from the movement's end
      EXPECT_EQ(b.diagnostics.count("linear_settling_from_s"), 0u);
      EXPECT_NEAR(a.delta_ps / kDeg, b.delta_ps / kDeg, 1e-8) << t.angle_deg;
    }
  }
}

// As DefaultIntegratorSettingsMatchTightOnes, with the tight reference integrating the settling
// to the end instead of in closed form: the brief's 1e-6 deg on Delta-PS.
TEST(Interaction, DefaultSettingsMatchTightIntegrationToTheEnd) {
  const Parameters p = mean_parameters();
  const auto fast = make_hypothesis("interaction");
  const auto tight = make_hypothesis_with("interaction",
                               "settle_linear_radius_deg = 0\n" + kTightBdf +
                               "settle_speed_deg_s = 1e-9\noutput_dt_s = 0.001\n");
  for (const Target& t : every(45.0)) {
    const double a = fast->predict(p, t).delta_ps / kDeg, b = tight->predict(p, t).delta_ps / kDeg;
    EXPECT_NEAR(a, b, 1e-6) << t.angle_deg;
  }
}

TEST(Interaction, RefusesANegativeLinearRadius) {
  try {
    make_hypothesis_with("interaction", "settle_linear_radius_deg = -1\n");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inline.toml:1:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("key 'hypotheses.interaction.settle_linear_radius_deg'"),
              std::string::npos)
        << e.what();
  }
}

TEST(Interaction, PlanWithoutGravityLetsTheHandSag) {
  const Parameters p = mean_parameters();
  const auto with = make_hypothesis("interaction");
  const auto without = make_hypothesis_with("interaction", "plan_model = \"without_gravity\"\n");
  double err_with = 0, err_without = 0;
  for (const Target& t : every(30.0)) {
    err_with = std::max(err_with, with->predict(p, t).pointing_error / kDeg);
    err_without = std::max(err_without, without->predict(p, t).pointing_error / kDeg);
  }
  // Unplanned gravity (g l m = 0.24 N m against K_gg ~ 2.6 N m/rad) sags RUD by ~5 deg.
  EXPECT_GT(err_without, 2.0 * err_with);
  EXPECT_GT(err_without, 3.0);
}

TEST(CoupledInteraction, PointsExactlyWithThePsTorqueAtBaseline) {
  const Parameters p = mean_parameters();
  const auto h = make_hypothesis("coupled_interaction");
  for (const Target& t : every(30.0)) {
    const Prediction pr = h->predict(p, t);
    ASSERT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
    EXPECT_NEAR(static_torque(DynamicsModel(p), pr.posture)[0], ps_baseline_torque(DynamicsModel(p)), 1e-12);
    EXPECT_LT(pr.pointing_error, 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// Every hypothesis: continuity around the circle, determinism, thread safety, options
// ---------------------------------------------------------------------------------------------

// A continuous curve's largest neighbour jump halves when the spacing halves; a jump would not.
TEST(AllHypotheses, AreContinuousAroundTheCircle) {
  const Parameters p = mean_parameters();
  const std::vector<Target> fine = every(2.5);  // the 72 targets at 5 deg and their midpoints
  for (const std::string& name : test::project_hypotheses()) {
    const auto h = make_hypothesis(name);
    std::vector<double> d;
    for (const Target& t : fine) {
      const Prediction pr = h->predict(p, t);
      EXPECT_EQ(pr.status, PredictionStatus::kOk) << name << " " << t.angle_deg << ": " << pr.reason;
      d.push_back(pr.delta_ps / kDeg);
    }
    double jump_fine = 0, jump_coarse = 0;
    const std::size_t n = d.size();
    for (std::size_t i = 0; i < n; ++i) jump_fine = std::max(jump_fine, std::abs(d[(i + 1) % n] - d[i]));
    for (std::size_t i = 0; i < n; i += 2) jump_coarse = std::max(jump_coarse, std::abs(d[(i + 2) % n] - d[i]));
    EXPECT_LT(jump_fine, 0.7 * jump_coarse) << name;
  }
}

TEST(AllHypotheses, AreDeterministicAndThreadSafe) {
  const Parameters p = mean_parameters();
  const std::vector<Target> targets = every(10.0);
  for (const std::string& name : test::project_hypotheses()) {
    const auto h = make_hypothesis(name);
    std::vector<double> serial;
    for (const Target& t : targets) serial.push_back(h->predict(p, t).delta_ps);
    const std::vector<double> parallel = test::delta_ps_on_two_threads(*h, p, targets);
    for (std::size_t i = 0; i < targets.size(); ++i) EXPECT_EQ(serial[i], parallel[i]) << name;
  }
}

TEST(AllHypotheses, RefuseBadOptionsWithFileLineAndKey) {
  test::expect_options_refused({
      {"postural_effort", "\nscan_pts = 10\n", "inline.toml:2:1: unknown key 'hypotheses.postural_effort.scan_pts'"},
      {"path_length", "scan_points = 1\n", "inline.toml:1:15: key 'hypotheses.path_length.scan_points' must be an integer"},
      {"work", "\n\nquadrature = \"simpson\"\n", "inline.toml:3:14: key 'hypotheses.work.quadrature'"},
      {"effort", "pointing_tolerance_deg = -1\n", "key 'hypotheses.effort.pointing_tolerance_deg' must be a number"},
      {"effort", "gradient = \"forward\"\n", "inline.toml:1:12: key 'hypotheses.effort.gradient': 'forward' is not one of"},
      {"interaction", "plan_model = \"2dof\"\n", "key 'hypotheses.interaction.plan_model': '2dof' is not one of"},
      {"coupled_interaction", "alpha_max_deg = \"90\"\n", "key 'hypotheses.coupled_interaction.alpha_max_deg' must be a number"},
      {"potential_energy", "cross_check = 1\n", "key 'hypotheses.potential_energy.cross_check' must be true or false"},
  });
}

// ---------------------------------------------------------------------------------------------
// Sanity checks against what the thesis reports (Section 3.3.2; thesis-results.md). Loose on
// purpose: the thesis's numbers were read off its own simulation, not a law of physics.
// ---------------------------------------------------------------------------------------------

TEST(ThesisSanity, InteractionIsAOneCycleSineNearTheReportedAmplitudeAndPhase) {
  const Parameters p = mean_parameters();
  const auto h = make_hypothesis("interaction");
  double a = 0, b = 0, err_sum = 0, err_max = 0;
  const std::vector<Target> targets = every(5.0);
  for (const Target& t : targets) {
    const Prediction pr = h->predict(p, t);
    const double th = t.angle_deg * kDeg;
    a += 2.0 / 72 * pr.delta_ps / kDeg * std::cos(th);
    b += 2.0 / 72 * pr.delta_ps / kDeg * std::sin(th);
    err_sum += pr.pointing_error / kDeg;
    err_max = std::max(err_max, pr.pointing_error / kDeg);
  }
  const double amplitude = std::hypot(a, b), phase = std::atan2(a, b) / kDeg;
  EXPECT_NEAR(amplitude, 5.9, 1.0);   // thesis: 5.9 deg
  EXPECT_NEAR(phase, 131.0, 15.0);    // thesis: 131 deg
  EXPECT_NEAR(err_sum / 72, 1.2, 0.4);  // thesis: mean 1.2 deg
  EXPECT_NEAR(err_max, 2.7, 0.8);       // thesis: max 2.7 deg
}

}  // namespace
}  // namespace wristlab
