#include "wristlab/study/sensitivity.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"

namespace wristlab {
namespace {

TEST(Sensitivity, PowerLawsHaveTheirExponentsAsElasticities) {
  // y1 = K_aa^2 / m, y2 = sqrt(K_gg) * l: the elasticities are the exponents n. The central
  // difference gives ((1+h)^n - (1-h)^n) / 2h = n + O(n^3 h^2), ~1e-4 at h = 1e-2.
  const OutputFunction f = [](const Parameters& p) {
    return std::vector<double>{p.K(0, 0) * p.K(0, 0) / p.m, std::sqrt(p.K(2, 2)) * p.l};
  };
  const auto e = elasticities(f, mean_parameters(), {"K_aa", "m", "K_gg", "l", "B_bb"});
  ASSERT_EQ(e.size(), 5u);
  EXPECT_NEAR(e[0].values[0], 2.0, 1e-3);
  EXPECT_NEAR(e[1].values[0], -1.0, 1e-3);
  EXPECT_NEAR(e[2].values[1], 0.5, 1e-3);
  EXPECT_NEAR(e[3].values[1], 1.0, 1e-9);  // linear: exact
  EXPECT_NEAR(e[4].values[0], 0.0, 1e-12);
}

TEST(Sensitivity, CoupledOutputMatchesItsAnalyticDerivative) {
  // The posture a constant RUD torque holds without gravity, q = K^-1 tau: the elasticity of
  // its RUD angle to K_gg is -K_gg (K^-1)_22, less than 1 in size because of the couplings.
  const OutputFunction f = [](const Parameters& p) {
    const Eigen::Vector3d posture = p.K.ldlt().solve(Eigen::Vector3d(0.0, 0.0, 0.1));
    return std::vector<double>{posture[2]};
  };
  const Parameters base = mean_parameters();
  const auto e = elasticities(f, base, {"K_gg"});
  // Analytic: d ln (K^-1)_22 / d ln K_gg = -K_gg (K^-1)_22 .
  const Eigen::Matrix3d Kinv = base.K.inverse();
  EXPECT_NEAR(e[0].values[0], -base.K(2, 2) * Kinv(2, 2), 1e-3);
}

TEST(Sensitivity, InvalidPerturbationIsNamed) {
  Parameters p = mean_parameters();
  // K_ag near the edge of positive definiteness: +50 % makes K indefinite.
  p.K(0, 2) = p.K(2, 0) = 0.99 * std::sqrt(p.K(0, 0) * p.K(2, 2) - 0.0);
  ElasticityOptions o;
  o.relative_step = 0.5;
  const OutputFunction f = [](const Parameters& q) { return std::vector<double>{q.K(0, 0)}; };
  EXPECT_THROW(elasticities(f, p, {"K_ag"}, o), InputError);
  EXPECT_THROW(elasticities(f, mean_parameters(), {"K_zz"}), InputError);
}

}  // namespace
}  // namespace wristlab
