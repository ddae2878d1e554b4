#include "wristlab/model/dynamics_kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "test_support.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/dual.hpp"
#include "wristlab/numerics/dual2.hpp"

namespace wristlab {
namespace {

using test::random_posture;
using test::random_velocity;
using Vec = Eigen::Vector3d;
using AutoDiff9 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;
using DualVec = Eigen::Matrix<AutoDiff9, 3, 1>;

Parameters with_tool() {
  Parameters p = mean_parameters();
  p.tool.mass_kg = 0.25;
  p.tool.com_m = Vec(0.012, -0.085, 0.02);
  p.tool.inertia_kg_m2 << 4e-4, 3e-5, -2e-5, 3e-5, 1e-4, 4e-5, -2e-5, 4e-5, 3.6e-4;
  return p;
}

// tau and its 3x9 Jacobian with respect to (q, qd, qdd) by forward-mode differentiation.
struct Linearised {
  Vec tau;
  Eigen::Matrix<double, 3, 9> jacobian;
};
Linearised differentiate(const DynamicsModel& m, const Vec& q, const Vec& qd, const Vec& qdd) {
  DualVec x[3];
  const Vec* v[3] = {&q, &qd, &qdd};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) x[k][i] = AutoDiff9((*v[k])[i], 9, 3 * k + i);
  const DualVec tau = inverse_dynamics_total(m, x[0], x[1], x[2]);
  Linearised out;
  for (int i = 0; i < 3; ++i) {
    out.tau[i] = tau[i].value();
    out.jacobian.row(i) = tau[i].derivatives().transpose();
  }
  return out;
}

class DynamicsKernel : public ::testing::TestWithParam<bool> {
 protected:
  Parameters params() const { return GetParam() ? with_tool() : mean_parameters(); }
};

// The kernel on a model built once is the Parameters overload, bit for bit. Dual numbers carry
// the same arithmetic through Eigen's unvectorised products, which may sum in another order:
// equal to a few ulps of the ~1 N m terms.
TEST_P(DynamicsKernel, ValuesEqualTheParametersOverloadAndTheDualNumbersValues) {
  const Parameters p = params();
  const DynamicsModel m(p);
  for (unsigned s = 0; s < 50; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s + 100), qdd = 10 * random_velocity(s + 200);
    const Vec tau = inverse_dynamics_total(m, q, qd, qdd);
    EXPECT_EQ(tau, inverse_dynamics_total(DynamicsModel(p), q, qd, qdd));
    EXPECT_LT((tau - differentiate(m, q, qd, qdd).tau).cwiseAbs().maxCoeff(), 1e-14);
  }
}

// The Newton-Euler kernel against the mass-matrix form M qdd + c + B qd + K q + g of
// full_dynamics(), a second summation of the same terms: equal to roundoff (torques ~1 N m,
// 1e-13 is a few hundred ulps of the largest term).
TEST_P(DynamicsKernel, EqualsTheMassMatrixForm) {
  const Parameters p = params();
  const DynamicsModel m(p);
  for (unsigned s = 0; s < 50; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s + 100), qdd = 10 * random_velocity(s + 200);
    EXPECT_LT((inverse_dynamics_total(m, q, qd, qdd) - full_dynamics(DynamicsModel(p), q, qd, qdd).torques.total)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-13);
  }
}

// Exact derivatives against closed forms: dtau/dqdd = M(q); at rest dtau/dqd = B + B_o (the
// velocity products are quadratic in qd) and dtau/dq = K + K_o + dg/dq (gravity_stiffness(),
// derived by hand). Same quantities by different arithmetic: 1e-13.
TEST_P(DynamicsKernel, DerivativesEqualTheClosedForms) {
  const Parameters p = params();
  const DynamicsModel m(p);
  for (unsigned s = 0; s < 20; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s + 100), qdd = 10 * random_velocity(s + 200);
    const Linearised moving = differentiate(m, q, qd, qdd);
    EXPECT_LT((moving.jacobian.rightCols<3>() - mass_matrix(DynamicsModel(p), q)).cwiseAbs().maxCoeff(), 1e-13);
    const Linearised rest = differentiate(m, q, Vec::Zero(), Vec::Zero());
    EXPECT_LT((rest.jacobian.middleCols<3>(3) - joint_damping(p)).cwiseAbs().maxCoeff(), 1e-13);
    const Eigen::Matrix3d stiffness = joint_stiffness(p) + gravity_stiffness(DynamicsModel(p), q);
    EXPECT_LT((rest.jacobian.leftCols<3>() - stiffness).cwiseAbs().maxCoeff(), 1e-13);
  }
}

// And against central differences at moving states: step 1e-6 gives truncation ~h^2 |tau'''|
// ~ 1e-10 and roundoff eps |tau| / h ~ 1e-10 for |tau| ~ 1 N m (accelerations ~30 rad/s^2).
TEST_P(DynamicsKernel, DerivativesEqualCentralDifferences) {
  const Parameters p = params();
  const DynamicsModel m(p);
  constexpr double h = 1e-6;
  for (unsigned s = 0; s < 20; ++s) {
    Vec x[3] = {random_posture(s), random_velocity(s + 100), 10 * random_velocity(s + 200)};
    const Linearised exact = differentiate(m, x[0], x[1], x[2]);
    for (int j = 0; j < 9; ++j) {
      Vec up[3] = {x[0], x[1], x[2]}, down[3] = {x[0], x[1], x[2]};
      up[j / 3][j % 3] += h;
      down[j / 3][j % 3] -= h;
      const Vec fd = (inverse_dynamics_total(m, up[0], up[1], up[2]) -
                      inverse_dynamics_total(m, down[0], down[1], down[2])) / (2 * h);
      EXPECT_LT((exact.jacobian.col(j) - fd).cwiseAbs().maxCoeff(), 1e-8) << "column " << j;
    }
  }
}

// The forward dynamics' Jacobian (CVODE's Newton matrix) against central differences of
// forward_acceleration(): step 1e-6, accelerations ~10-100 rad/s^2, so truncation ~1e-10 and
// roundoff ~eps 100 / 1e-6 ~ 1e-8; 1e-6 rad/s^2 per unit leaves room.
TEST_P(DynamicsKernel, ForwardAccelerationJacobianEqualsCentralDifferences) {
  const Parameters p = params();
  const DynamicsModel m(p);
  constexpr double h = 1e-6;
  for (unsigned s = 0; s < 20; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s + 100), tau = random_velocity(s + 300, 0.5);
    const Eigen::Matrix<double, 3, 6> exact = forward_acceleration_jacobian(m, q, qd, tau);
    for (int j = 0; j < 6; ++j) {
      Vec x[2][2] = {{q, qd}, {q, qd}};
      x[0][j / 3][j % 3] += h;
      x[1][j / 3][j % 3] -= h;
      const Vec fd = (forward_acceleration(m, x[0][0], x[0][1], tau) -
                      forward_acceleration(m, x[1][0], x[1][1], tau)) / (2 * h);
      EXPECT_LT((exact.col(j) - fd).cwiseAbs().maxCoeff(), 1e-6) << "column " << j;
    }
  }
}

// The Jacobian products with the zeros written out are Eigen's full products, bit for bit: each
// row has at most two nonzero terms, whose sum has one order.
// The potential's two forms (docs/model.md, One dynamics API): the kernel's g z . h of the
// general body and the double API's hand written out plus the tool's term agree to roundoff.
TEST_P(DynamicsKernel, PotentialEnergyEqualsTheDoubleApisToRoundoff) {
  const DynamicsModel m(params());
  for (unsigned s = 0; s < 50; ++s) {
    const Vec q = random_posture(s);
    const double v = potential_energy(m, q), vg = gravitational_potential(m, q);
    const double roundoff = 2e-15 * (std::abs(v) + std::abs(vg));  // a few ulps of the terms
    EXPECT_NEAR(dynamics_kernel::potential_energy(m, q), v, roundoff);
    EXPECT_NEAR(dynamics_kernel::gravitational_potential(m, q), vg, roundoff);
  }
}

TEST(DynamicsKernelProducts, JacobianTimesIsTheFullProduct) {
  namespace k = dynamics_kernel;
  for (unsigned s = 0; s < 50; ++s) {
    const k::Trig<double> t(random_posture(s));
    const Vec v = random_velocity(s + 100), qd = random_velocity(s + 200);
    const Eigen::Matrix3d J = k::jacobian(t);
    EXPECT_EQ(k::jacobian_times(J, v), Vec(J * v));
    EXPECT_EQ(k::jacobian_dot_times_velocity(t, qd), Vec(k::jacobian_dot(t, qd) * qd));
  }
}

// The kernel on the light dual numbers (numerics/dual.hpp) gives bit for bit what it gives on
// Eigen's AutoDiffScalar, values and derivatives with respect to a final posture q_f along
// q = s q_f (as the movement costs seed them), for each function the movement costs use.
TEST_P(DynamicsKernel, LightDualNumbersEqualAutoDiffScalarBitForBit) {
  using Light = wristlab::Dual<3>;
  using Eigen3 = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  const DynamicsModel m(params());
  const auto expect_same = [](const Light& a, const Eigen3& b) {
    EXPECT_EQ(a.value, b.value());
    for (int i = 0; i < 3; ++i) EXPECT_EQ(a.derivative[i], b.derivatives()[i]);
  };
  for (unsigned s = 0; s < 20; ++s) {
    const Vec qf = random_posture(s);
    Eigen::Matrix<Light, 3, 1> light;
    Eigen::Matrix<Eigen3, 3, 1> eigen;
    for (int i = 0; i < 3; ++i) {
      light[i] = Light::variable(qf[i], i);
      eigen[i] = Eigen3(qf[i], 3, i);
    }
    const double ps = 0.3, psd = 2.1, psdd = -7.5;  // s(t), s'(t), s''(t) at some instant
    const Eigen::Matrix<Light, 3, 1> tau_light =
        inverse_dynamics_total(m, Eigen::Matrix<Light, 3, 1>(ps * light), Eigen::Matrix<Light, 3, 1>(psd * light),
                               Eigen::Matrix<Light, 3, 1>(psdd * light));
    const Eigen::Matrix<Eigen3, 3, 1> tau_eigen =
        inverse_dynamics_total(m, Eigen::Matrix<Eigen3, 3, 1>(ps * eigen), Eigen::Matrix<Eigen3, 3, 1>(psd * eigen),
                               Eigen::Matrix<Eigen3, 3, 1>(psdd * eigen));
    const Eigen::Matrix<Light, 3, 1> static_light = static_torque(m, light);
    const Eigen::Matrix<Eigen3, 3, 1> static_eigen = static_torque(m, eigen);
    const Eigen::Matrix<Light, 3, 3> mass_light = mass_matrix(m, light);
    const Eigen::Matrix<Eigen3, 3, 3> mass_eigen = mass_matrix(m, eigen);
    for (int i = 0; i < 3; ++i) {
      expect_same(tau_light[i], tau_eigen[i]);
      expect_same(static_light[i], static_eigen[i]);
      for (int j = 0; j < 3; ++j) expect_same(mass_light(i, j), mass_eigen(i, j));
    }
    expect_same(joint_torque_magnitude(tau_light, light[1]), joint_torque_magnitude(tau_eigen, eigen[1]));
    expect_same(dynamics_kernel::potential_energy(m, light), dynamics_kernel::potential_energy(m, eigen));
  }
}

// The Hessian of w . tau(q, qd, qdd) by the second-order dual number (what the transcriptions'
// Hessians use) against AutoDiffScalar nested in itself (what they used before) and against
// central differences of the forward-mode Jacobian.
TEST_P(DynamicsKernel, SecondOrderDualHessianEqualsNestedAutoDiffAndCentralDifferences) {
  const Parameters p = params();
  const DynamicsModel m(p);
  using Inner = AutoDiff9;
  using Nested = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, 9, 1>>;
  const Vec w(0.7, -1.2, 0.4);
  for (unsigned s = 0; s < 5; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s + 100), qdd = random_velocity(s + 200);
    Eigen::Matrix<double, 9, 1> z;
    z << q, qd, qdd;
    Eigen::Matrix<Dual2<9>, 3, 1> d[3];
    Eigen::Matrix<Nested, 3, 1> n[3];
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) {
        const int idx = 3 * k + i;
        d[k][i] = Dual2<9>::variable(z[idx], idx);
        n[k][i].value() = Inner(z[idx], 9, idx);
        n[k][i].derivatives() = Eigen::Matrix<Inner, 9, 1>::Zero();
        n[k][i].derivatives()[idx] = Inner(1.0, Eigen::Matrix<double, 9, 1>::Zero());
      }
    const Eigen::Matrix<Dual2<9>, 3, 1> td = inverse_dynamics_total(m, d[0], d[1], d[2]);
    const Eigen::Matrix<Nested, 3, 1> tn = inverse_dynamics_total(m, n[0], n[1], n[2]);
    Eigen::Matrix<double, 9, 9> Hd = Eigen::Matrix<double, 9, 9>::Zero(), Hn = Hd, Hf = Hd;
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 9; ++j) {
        for (int i = 0; i < 9; ++i) Hd(i, j) += w[r] * td[r].second(i, j);
        if (tn[r].derivatives()[j].derivatives().size() == 9) Hn.col(j) += w[r] * tn[r].derivatives()[j].derivatives();
      }
    const double h = 1e-5;
    for (int j = 0; j < 9; ++j) {
      Eigen::Matrix<double, 9, 1> zp = z, zm = z;
      zp[j] += h;
      zm[j] -= h;
      const Linearised a = differentiate(m, zp.segment<3>(0), zp.segment<3>(3), zp.segment<3>(6));
      const Linearised b = differentiate(m, zm.segment<3>(0), zm.segment<3>(3), zm.segment<3>(6));
      Hf.col(j) = ((a.jacobian - b.jacobian) / (2.0 * h)).transpose() * w;
    }
    const double scale = Hn.cwiseAbs().maxCoeff();
    // Both exact: the same products summed in another order, roundoff of the largest entry.
    EXPECT_LT((Hd - Hn).cwiseAbs().maxCoeff(), 1e-13 * scale + 1e-15) << s;
    // Central differences: truncation h^2 |tau''''| / 6 and roundoff eps |J| / h, both far
    // under 1e-6 of the entries' scale here.
    EXPECT_LT((Hd - Hf).cwiseAbs().maxCoeff(), 1e-6 * scale + 1e-9) << s;
  }
}

INSTANTIATE_TEST_SUITE_P(HandAndTool, DynamicsKernel, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "WithTool" : "HandAlone"; });

}  // namespace
}  // namespace wristlab
