#include "wristlab/study/parameter_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

TEST(ParameterFit, RecoversAKnownScaleInOneDimension) {
  // Misfit with its minimum at K_aa = 3 x the mean value: the fit must find the factor 3.
  const double k0 = mean_parameters().K(0, 0);
  const MisfitFunction misfit = [&](const Parameters& p) {
    const double r = p.K(0, 0) / k0 - 3.0;
    return r * r + 0.5;
  };
  const ParameterFitResult r = fit_parameters(misfit, mean_parameters(), {{"K_aa_scale", 1.0, 0.2, 10.0}});
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.best[0], 3.0, 1e-3);  // xtol_rel 1e-4 on a quadratic bowl
  EXPECT_NEAR(r.misfit, 0.5, 1e-6);
  EXPECT_NEAR(r.parameters.K(0, 0), 3.0 * k0, 1e-3 * k0);
  ASSERT_EQ(r.profiles.size(), 1u);
  // The profile's lowest point is the optimum (the middle one).
  const auto& m = r.profiles[0].misfit;
  EXPECT_EQ(std::min_element(m.begin(), m.end()) - m.begin(), 10);
}

TEST(ParameterFit, TwoCoupledParameters) {
  // A curved valley (Rosenbrock in log-scale factors) with its minimum at (2, 4).
  const double k0 = mean_parameters().K(0, 0), b0 = mean_parameters().B(0, 0);
  const MisfitFunction misfit = [&](const Parameters& p) {
    const double x = p.K(0, 0) / k0, y = p.B(0, 0) / b0;
    return (2 - x) * (2 - x) + 10 * (y - x * x) * (y - x * x);
  };
  ParameterFitOptions o;
  o.relative_tolerance = 1e-6;
  o.max_evaluations = 2000;
  const ParameterFitResult r =
      fit_parameters(misfit, mean_parameters(), {{"K_aa_scale", 1, 0.1, 10}, {"B_aa_scale", 1, 0.1, 20}}, o);
  EXPECT_NEAR(r.best[0], 2.0, 1e-3);
  EXPECT_NEAR(r.best[1], 4.0, 4e-3);
}

TEST(ParameterFit, ProfileOfANegativeParameterStaysWithinItsBounds) {
  // K_bg is negative in Table 2-3; its profile must run from low to high inside the bounds.
  const MisfitFunction misfit = [](const Parameters& p) { return (p.K(1, 2) + 0.08) * (p.K(1, 2) + 0.08); };
  const ParameterFitResult r = fit_parameters(misfit, mean_parameters(), {{"K_bg", -0.05, -0.1, -0.01}});
  EXPECT_NEAR(r.best[0], -0.08, 1e-4);
  const auto& v = r.profiles[0].values;
  EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
  EXPECT_GE(v.front(), -0.1);
  EXPECT_LE(v.back(), -0.01);
}

TEST(ParameterFit, BadSpecificationsAreRefused) {
  const MisfitFunction m = [](const Parameters&) { return 0.0; };
  EXPECT_THROW(fit_parameters(m, mean_parameters(), {}), InputError);
  EXPECT_THROW(fit_parameters(m, mean_parameters(), {{"K_zz", 1, 0, 2}}), InputError);
  EXPECT_THROW(fit_parameters(m, mean_parameters(), {{"K_aa", 5, 0, 2}}), InputError);
}

}  // namespace
}  // namespace wristlab
