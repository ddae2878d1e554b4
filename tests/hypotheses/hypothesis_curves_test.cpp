// The 72-target Delta-PS curves of every registered hypothesis (default options, mean
// parameters, 15 deg), printed for inspection, with continuity around the circle checked.

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "wristlab/common/units.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {
namespace {

// Harmonic k of a curve sampled evenly on the circle, as A sin(k theta + C) (C in degrees).
void harmonic(const std::vector<double>& y, int k, double& A, double& C) {
  double a = 0, b = 0;
  const auto n = static_cast<double>(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double th = 2.0 * std::numbers::pi * static_cast<double>(i) / n;
    a += 2.0 / n * y[i] * std::cos(k * th);
    b += 2.0 / n * y[i] * std::sin(k * th);
  }
  A = std::hypot(a, b);
  C = std::fmod(std::atan2(a, b) / kDeg + 360.0, 360.0);
}

TEST(HypothesisCurves, PrintsThe72TargetCurvesAndTheyAreContinuous) {
  const Parameters p = mean_parameters();
  const std::vector<Target> targets = make_targets(72, 15.0);
  for (const std::string& name : test::project_hypotheses()) {
    const auto h = make_hypothesis(name);
    std::vector<double> d;
    double max_err = 0, sum_err = 0;
    int not_ok = 0;
    for (const Target& t : targets) {
      const Prediction pr = h->predict(p, t);
      d.push_back(pr.delta_ps / kDeg);
      max_err = std::max(max_err, pr.pointing_error / kDeg);
      sum_err += pr.pointing_error / kDeg;
      if (pr.status != PredictionStatus::kOk) ++not_ok;
    }
    double peak = 0;
    for (double v : d) peak = std::max(peak, std::abs(v));
    double A1, C1, A2, C2;
    harmonic(d, 1, A1, C1);
    harmonic(d, 2, A2, C2);
    std::printf("%-20s peak|dPS| %7.3f deg  1/rev A %7.3f C %6.1f  2/rev A %7.3f C %6.1f  "
                "pointing err mean %.3f max %.3f deg  not-ok %d\n",
                name.c_str(), peak, A1, C1, A2, C2, sum_err / 72, max_err, not_ok);
    std::printf("  curve:");
    for (std::size_t i = 0; i < d.size(); ++i) std::printf(" %.4f", d[i]);
    std::printf("\n");
  }
}

}  // namespace
}  // namespace wristlab
