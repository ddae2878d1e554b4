#include "wristlab/model/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

using test::random_posture;
using test::random_velocity;
using Vec = Eigen::Vector3d;

// Torques here are ~0.01-1 N m; two exact formulas for the same quantity agree to roundoff.
constexpr double kExact = 1e-14;
// Central differences, step h = 1e-6 rad: truncation h^2 |f'''| ~ 1e-12 and roundoff
// eps |f| / h ~ 1e-10 for |f| ~ 0.3 N m.
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-8;

// Table 2-1 as printed, transcribed term by term.
Eigen::Matrix3d table21_mass(const Parameters& p, const Vec& q) {
  const double sb = std::sin(q[1]), cb = std::cos(q[1]), sg = std::sin(q[2]), cg = std::cos(q[2]);
  const double A = p.I_Hx * sb * sb + p.I_Hy * cb * cb * cg * cg + p.I_Hz * sg * sg * cb * cb + p.I_Ay;
  const double B = cg * cb * sg * (p.I_Hy - p.I_Hz);
  const double C = p.I_Hx * sb;
  const double D = p.I_Hy * sg * sg + p.I_Hz * cg * cg;
  const double E = 0.0;
  const double F = p.I_Hx;
  Eigen::Matrix3d M;
  M << A, B, C, B, D, E, C, E, F;
  return M;
}

Vec table21_velocity_product(const Parameters& p, const Vec& q, const Vec& qd) {
  const double sb = std::sin(q[1]), cb = std::cos(q[1]), sg = std::sin(q[2]), cg = std::cos(q[2]);
  const double ad = qd[0], bd = qd[1], gd = qd[2];
  const double G =
      p.I_Hx * (bd * cb * (gd + 2 * ad * sb)) +
      p.I_Hy * (cb * cg * (bd * gd * cg - ad * bd * sb * cg - ad * gd * cb * sg) -
                (bd * sg + ad * cb * cg) * (bd * sb * cg + gd * cb * sg)) +
      p.I_Hz * (cb * sg * (bd * gd * sg + ad * gd * cb * cg - ad * bd * sb * sg) +
                (bd * cg - ad * cb * sg) * (bd * sb * sg - gd * cb * cg));
  const double H =
      -p.I_Hx * ad * cb * (gd + ad * sb) +
      p.I_Hy * (ad * sb * cg * (bd * sg + ad * cb * cg) + gd * cg * (2 * bd * sg + ad * cb * cg) -
                ad * sg * (bd * sb * cg + gd * cb * sg)) +
      p.I_Hz * (ad * sb * sg * (ad * cb * sg - bd * cg) + ad * cg * (bd * sb * sg - gd * cb * cg) -
                gd * sg * (2 * bd * cg - ad * cb * sg));
  const double I = p.I_Hx * (ad * bd * cb) +
                   (p.I_Hy - p.I_Hz) * (bd * sg + ad * cb * cg) * (ad * cb * sg - bd * cg);
  return {G, H, I};
}

// Eq. 2-32 with its erratum fixed (a sum, not a product, in the m l^2 term), in the
// centre-of-mass inertias I_hx = I_Hx - m l^2, I_hy = I_Hy, I_hz = I_Hz - m l^2.
double eq232_kinetic_energy(const Parameters& p, const Vec& q, const Vec& qd) {
  const double sb = std::sin(q[1]), cb = std::cos(q[1]), sg = std::sin(q[2]), cg = std::cos(q[2]);
  const double ad = qd[0], bd = qd[1], gd = qd[2];
  const double ml2 = p.m * p.l * p.l;
  const double wx = gd + ad * sb, wy = bd * sg + ad * cb * cg, wz = bd * cg - ad * cb * sg;
  return 0.5 * ml2 * (wx * wx + wz * wz) + 0.5 * (p.I_Hx - ml2) * wx * wx +
         0.5 * p.I_Hy * wy * wy + 0.5 * (p.I_Hz - ml2) * wz * wz + 0.5 * p.I_Ay * ad * ad;
}

TEST(Dynamics, MassMatrixEqualsTable21) {
  const Parameters p = mean_parameters();
  for (unsigned s = 0; s < 100; ++s) {
    const Vec q = random_posture(s);
    EXPECT_LT((mass_matrix(DynamicsModel(p), q) - table21_mass(p, q)).cwiseAbs().maxCoeff(), kExact);
  }
}

TEST(Dynamics, VelocityProductEqualsPrintedTable21) {
  for (const Parameters& p : {male_parameters(), female_parameters()}) {
    for (unsigned s = 0; s < 100; ++s) {
      const Vec q = random_posture(s), qd = random_velocity(s);
      EXPECT_LT((velocity_product(DynamicsModel(p), q, qd) - table21_velocity_product(p, q, qd)).cwiseAbs().maxCoeff(),
                kExact)
          << "q = " << q.transpose() << " qd = " << qd.transpose();
    }
  }
}

TEST(Dynamics, VelocityProductEqualsChristoffelFormOfMassMatrix) {
  // c_i = sum_jk Gamma_ijk qd_j qd_k, Gamma_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i),
  // with the derivatives of M taken by central differences: independent of the compact form.
  const Parameters p = male_parameters();
  for (unsigned s = 0; s < 30; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s);
    Eigen::Matrix3d dM[3];
    for (int k = 0; k < 3; ++k) {
      Vec h = Vec::Zero();
      h[k] = kFdStep;
      dM[k] = (mass_matrix(DynamicsModel(p), q + h) - mass_matrix(DynamicsModel(p), q - h)) / (2 * kFdStep);
    }
    Vec c = Vec::Zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          c[i] += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd[j] * qd[k];
    EXPECT_LT((velocity_product(DynamicsModel(p), q, qd) - c).cwiseAbs().maxCoeff(), kFdTol * qd.squaredNorm());
  }
}

TEST(Dynamics, MassMatrixDotMinusTwoCIsSkewSymmetric) {
  // Passivity identity: qd^T (Mdot - 2 C) qd = 0, i.e. qd . c = 1/2 qd^T Mdot qd.
  const Parameters p = female_parameters();
  for (unsigned s = 0; s < 30; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s);
    const Eigen::Matrix3d Mdot =
        (mass_matrix(DynamicsModel(p), q + kFdStep * qd) - mass_matrix(DynamicsModel(p), q - kFdStep * qd)) / (2 * kFdStep);
    EXPECT_NEAR(qd.dot(velocity_product(DynamicsModel(p), q, qd)), 0.5 * qd.dot(Mdot * qd), kFdTol * qd.squaredNorm());
  }
}

TEST(Dynamics, MassMatrixSymmetricPositiveDefiniteOverTheJointRange) {
  for (const Parameters& p : {male_parameters(), female_parameters(), mean_parameters()}) {
    for (double a = -90; a <= 90; a += 15)
      for (double b = -40; b <= 40; b += 5)
        for (double g = -40; g <= 40; g += 5) {
          const Eigen::Matrix3d M = mass_matrix(DynamicsModel(p), {a * kDeg, b * kDeg, g * kDeg});
          EXPECT_EQ(M, M.transpose());
          const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues().minCoeff();
          // Bounded below by the smallest of I_Ay and the hand's principal inertias' share.
          EXPECT_GT(lmin, 1e-5) << a << " " << b << " " << g;
        }
  }
}

TEST(Dynamics, KineticEnergyEqualsCorrectedEq232) {
  const Parameters p = male_parameters();
  for (unsigned s = 0; s < 50; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s);
    EXPECT_NEAR(kinetic_energy(DynamicsModel(p), q, qd), eq232_kinetic_energy(p, q, qd), 1e-15);
    EXPECT_NEAR(kinetic_energy(DynamicsModel(p), q, qd), 0.5 * qd.dot(mass_matrix(DynamicsModel(p), q) * qd), 1e-15);
  }
}

TEST(Dynamics, GravityTorqueIsTheGradientOfThePotential) {
  const Parameters p = mean_parameters();
  for (unsigned s = 0; s < 50; ++s) {
    const Vec q = random_posture(s);
    Vec grad;
    for (int k = 0; k < 3; ++k) {
      Vec h = Vec::Zero();
      h[k] = kFdStep;
      grad[k] = (gravitational_potential(DynamicsModel(p), q + h) - gravitational_potential(DynamicsModel(p), q - h)) / (2 * kFdStep);
    }
    EXPECT_LT((gravity_torque(DynamicsModel(p), q) - grad).cwiseAbs().maxCoeff(), kFdTol);
  }
  // At neutral the hand needs -g l m in RUD and nothing in PS or FE (DESIGN.md).
  const Vec g0 = gravity_torque(DynamicsModel(p), Vec::Zero());
  EXPECT_EQ(g0[0], 0.0);
  EXPECT_EQ(g0[1], 0.0);
  EXPECT_DOUBLE_EQ(g0[2], -p.g * p.l * p.m);
}

TEST(Dynamics, StiffnessTorqueIsTheGradientOfTheElasticEnergyWithOneHalf) {
  // Eq. 2-33 has the factor 1/2 and Eq. 2-35 drops it: only with 1/2 is K q the gradient.
  const Parameters p = female_parameters();
  const Vec q(0.3, -0.2, 0.1);
  Vec grad;
  for (int k = 0; k < 3; ++k) {
    Vec h = Vec::Zero();
    h[k] = kFdStep;
    grad[k] = (elastic_potential(DynamicsModel(p), q + h) - elastic_potential(DynamicsModel(p), q - h)) / (2 * kFdStep);
  }
  EXPECT_LT((stiffness_torque(DynamicsModel(p), q) - grad).cwiseAbs().maxCoeff(), kFdTol);
}

TEST(Dynamics, GravityPotentialIsHeightOfTheHandCentreOfMass) {
  // V = g m z of the centre of mass at -l along the hand's y axis; z is up.
  const Parameters p = male_parameters();
  for (unsigned s = 0; s < 20; ++s) {
    const Vec q = random_posture(s);
    const double z = (hand_orientation(q) * Vec(0, -p.l, 0))[2];
    EXPECT_NEAR(gravitational_potential(DynamicsModel(p), q), p.g * p.m * z, 1e-15);
  }
}

TEST(Dynamics, InverseDynamicsComponentsSumAndMatchFastPath) {
  const Parameters p = mean_parameters();
  for (unsigned s = 0; s < 50; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s), qdd = random_velocity(s + 999, 40.0);
    const TorqueComponents t = inverse_dynamics(DynamicsModel(p), q, qd, qdd);
    EXPECT_LT((t.acceleration - mass_matrix(DynamicsModel(p), q) * qdd).norm(), kExact);
    EXPECT_LT((t.damping - p.B * qd).norm(), kExact);
    EXPECT_LT((t.stiffness - p.K * q).norm(), kExact);
    EXPECT_LT((t.total - (t.acceleration + t.velocity_product + t.damping + t.stiffness + t.gravity)).norm(),
              kExact);
    EXPECT_LT((inverse_dynamics_total(DynamicsModel(p), q, qd, qdd) - t.total).norm(), 1e-13);
  }
}

TEST(Dynamics, ForwardAccelerationInvertsInverseDynamics) {
  const Parameters p = female_parameters();
  for (unsigned s = 0; s < 50; ++s) {
    const Vec q = random_posture(s), qd = random_velocity(s), qdd = random_velocity(s + 5, 40.0);
    const Vec tau = inverse_dynamics(DynamicsModel(p), q, qd, qdd).total;
    // Condition number of M is ~10, so qdd ~ 40 rad/s^2 comes back to ~1e-12.
    EXPECT_LT((forward_acceleration(DynamicsModel(p), q, qd, tau) - qdd).norm(), 1e-11);
  }
}

TEST(Approximations, CoincideWithTheFullModelAtNeutralAndRest) {
  // At q = 0, qd = 0, M(0) is diagonal and gravity is (0, 0, -g l m) in all four forms.
  const Parameters p = mean_parameters();
  const Vec qdd(3.0, -2.0, 5.0);
  const Vec full = inverse_dynamics(DynamicsModel(p), Vec::Zero(), Vec::Zero(), qdd).total;
  for (Approximation a : all_approximations())
    EXPECT_LT((inverse_dynamics(DynamicsModel(p), Vec::Zero(), Vec::Zero(), qdd, a).total - full).norm(), kExact)
        << to_string(a);
}

TEST(Approximations, DifferElsewhereAsEachDropsItsTerms) {
  const Parameters p = mean_parameters();
  const Vec q(0.2, 0.15, -0.1), qd(2.0, -1.5, 1.0), qdd(10.0, 5.0, -8.0);
  const TorqueComponents full = inverse_dynamics(DynamicsModel(p), q, qd, qdd);
  const TorqueComponents nv = inverse_dynamics(DynamicsModel(p), q, qd, qdd, Approximation::kNoVelocity);
  const TorqueComponents lin = inverse_dynamics(DynamicsModel(p), q, qd, qdd, Approximation::kLinearized);
  const TorqueComponents dec = inverse_dynamics(DynamicsModel(p), q, qd, qdd, Approximation::kDecoupled);
  // No-velocity drops exactly G, H, I.
  EXPECT_LT((full.total - nv.total - full.velocity_product).norm(), kExact);
  EXPECT_GT(full.velocity_product.norm(), 1e-4);
  // Linearised keeps K, B; changes M and gravity by second-order terms.
  EXPECT_GT((nv.total - lin.total).norm(), 1e-4);
  EXPECT_EQ(lin.stiffness, nv.stiffness);
  EXPECT_EQ(lin.damping, nv.damping);
  // Decoupled drops the off-diagonal terms (Eq. 2-7).
  EXPECT_GT((lin.total - dec.total).norm(), 1e-3);
  EXPECT_NEAR(dec.total[0], qdd[0] * (p.I_Hy + p.I_Ay) + qd[0] * p.B(0, 0) + q[0] * p.K(0, 0), kExact);
  EXPECT_NEAR(dec.total[1], qdd[1] * p.I_Hz + qd[1] * p.B(1, 1) + q[1] * p.K(1, 1), kExact);
  EXPECT_NEAR(dec.total[2], qdd[2] * p.I_Hx + qd[2] * p.B(2, 2) + q[2] * p.K(2, 2) - p.g * p.l * p.m,
              kExact);
}

TEST(Approximations, LinearizedIsTheFirstOrderExpansionAboutNeutral) {
  // The error of Eq. 2-6 against Approximation 1 is second order in the posture: halving the
  // posture must divide it by about four.
  const Parameters p = male_parameters();
  const Vec dir(0.3, -0.2, 0.25), qdd(8.0, -6.0, 4.0);
  auto err = [&](double eps) {
    const Vec q = eps * dir;
    return (inverse_dynamics(DynamicsModel(p), q, Vec::Zero(), qdd, Approximation::kNoVelocity).total -
            inverse_dynamics(DynamicsModel(p), q, Vec::Zero(), qdd, Approximation::kLinearized).total)
        .norm();
  };
  const double r1 = err(0.1) / err(0.05), r2 = err(0.05) / err(0.025);
  EXPECT_NEAR(r1, 4.0, 0.2);  // O(eps^3) corrections shift the ratio by a few percent
  EXPECT_NEAR(r2, 4.0, 0.1);
}

TEST(Approximations, NamesRoundTripAndUnknownIsRefused) {
  for (Approximation a : all_approximations()) EXPECT_EQ(approximation_from_string(to_string(a)), a);
  EXPECT_THROW(approximation_from_string("linear"), InputError);
}

}  // namespace
}  // namespace wristlab
