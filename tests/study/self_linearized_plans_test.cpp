// The minimum-variance plans along their own movements (study/self_linearized_plans.hpp): a plan
// is a fixed point of the plan map, and where the continuation stops the fixed points fold (the
// smallest singular value of I - G' falls to zero at the square-root rate of a saddle-node).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/study/self_linearized_plans.hpp"

namespace wristlab {
namespace {

// minimum_variance's defaults: 0.5 s and 0.1 s of hold at 10 ms, c_sdn = 0.1.
constexpr int kT = 61, kHold = 11;
constexpr double kNoise = 0.01;

NewtonKrylovOptions tight() {
  NewtonKrylovOptions o;
  o.relative_tolerance = 1e-10;
  return o;
}

// A ray from the start along which the plans fold near PS = -36.45 deg (found by the
// continuation; docs/hypotheses.md): q(a) = a (1, -0.1934, 0.0511) deg, a the PS angle.
Eigen::Vector3d on_ray(double ps_deg) { return ps_deg * kDeg * Eigen::Vector3d(1.0, -0.1934, 0.0511); }

// The smallest singular value of I - G'(v) at the plan v to rest at q, G' by forward
// differences (h = 1e-6 against commands of ~1 N m: truncation ~1e-6, rounding ~1e-10 of G').
double smallest_singular_value(const SelfLinearizedPlans& plans, const Eigen::Vector3d& q, const Eigen::VectorXd& v) {
  const Eigen::Index n = v.size();
  const Eigen::VectorXd g = *plans.plan_map(q, v);
  Eigen::MatrixXd I_minus_J = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd vp = v;
  for (Eigen::Index j = 0; j < n; ++j) {
    vp[j] += 1e-6;
    I_minus_J.col(j) -= (*plans.plan_map(q, vp) - g) / 1e-6;
    vp[j] = v[j];
  }
  return Eigen::JacobiSVD<Eigen::MatrixXd>(I_minus_J).singularValues().minCoeff();
}

TEST(SelfLinearizedPlans, APlanIsAFixedPointOfThePlanMap) {
  const Parameters p = mean_parameters();
  const DynamicsModel model(p);
  const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), 0.01, 0.04);
  SelfLinearizedPlans plans(model, plant, kNoise, kT, kHold, 5.0 * kDeg, tight());
  const Eigen::Vector3d q = on_ray(-20.0);
  const auto lp = plans.plan(q);
  ASSERT_TRUE(lp);
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(lp->plan.u.data(), lp->plan.u.size());
  // G(v) = v to the tolerance, 1e-10 of |v|_inf (x10 for the rounding of the plan's solve).
  EXPECT_LT((*plans.plan_map(q, v) - v).cwiseAbs().maxCoeff(), 1e-9 * v.cwiseAbs().maxCoeff());
  // The plan holds the goal's rest state (the constraints, to 1e-8 as minimum_variance checks).
  EXPECT_LT((lp->plan.mean.col(kT - 1) - nonlinear_rest_state(model, plant, q)).cwiseAbs().maxCoeff(), 1e-8);
  // The map is not the identity: a wrong set of commands is not a fixed point.
  EXPECT_GT((*plans.plan_map(q, 0.5 * v) - 0.5 * v).cwiseAbs().maxCoeff(), 1e-2 * v.cwiseAbs().maxCoeff());
}

TEST(SelfLinearizedPlans, FoldWhereTheContinuationStops) {
  // Along the ray the continuation reaches PS -36.4 deg and not -37 deg. At a saddle-node fold
  // at a* the smallest singular value of I - G' goes as sqrt(a* - a): with a* ~ -36.45, from -35
  // to -36.4 deg it falls to 0.19 of its value; measured 2.7e-2 -> 4.0e-3 (0.15), and 8.6e-2 at
  // -15 deg, a regular point. The bounds: above 0.05 there, and a fall by 5x over the last
  // 1.4 deg, to below a tenth of the regular value.
  const Parameters p = mean_parameters();
  const DynamicsModel model(p);
  const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), 0.01, 0.04);
  SelfLinearizedPlans plans(model, plant, kNoise, kT, kHold, 5.0 * kDeg, NewtonKrylovOptions{});
  std::vector<double> smin;
  for (double a : {-15.0, -35.0, -36.4}) {
    const auto lp = plans.plan(on_ray(a));
    ASSERT_TRUE(lp) << "PS " << a;
    smin.push_back(smallest_singular_value(
      plans, on_ray(a), Eigen::Map<const Eigen::VectorXd>(lp->plan.u.data(), lp->plan.u.size())));
  }
  EXPECT_GT(smin[0], 0.05);
  EXPECT_LT(smin[2], 0.2 * smin[1]);
  EXPECT_LT(smin[2], 0.1 * smin[0]);
  EXPECT_FALSE(plans.plan(on_ray(-37.0)));
}

}  // namespace
}  // namespace wristlab
