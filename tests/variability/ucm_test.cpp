// The UCM analysis (variability/ucm.hpp) against known answers: Gaussian trials of a chosen
// covariance in the frame of the null and range spaces, the extremes dV = 3 and -1.5, the
// independence of the sign and basis of the subspaces, the pooling rule and the bad inputs.
#include "wristlab/variability/ucm.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "wristlab/common/error.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/random.hpp"
#include "wristlab/variability/trial_set.hpp"

namespace wristlab {
namespace {

const Eigen::Vector3d kUcmPosture(0.1, -0.2, 0.15);  // a posture in the wrist's range [rad]

// An orthonormal frame (e, r1, r2): e the null direction of the screen Jacobian at q, r1, r2 a
// basis of its orthogonal complement (the range of J^T) turned by `turn` about e.
struct UcmFrame {
  Eigen::Vector3d e, r1, r2;
};
UcmFrame ucm_frame(const Eigen::Vector3d& q, double turn = 0.0) {
  UcmFrame f;
  f.e = null_direction(screen_jacobian(q));
  const Eigen::Vector3d a = f.e.unitOrthogonal(), b = f.e.cross(a);
  f.r1 = std::cos(turn) * a + std::sin(turn) * b;
  f.r2 = -std::sin(turn) * a + std::cos(turn) * b;
  return f;
}

TEST(Ucm, NullDirectionIsInTheJacobiansNullSpace) {
  // Finite differences of screen_coordinates() check the Jacobian; e must be annihilated by it.
  const Eigen::Matrix<double, 2, 3> J = screen_jacobian(kUcmPosture);
  const double h = 1e-6;  // central differences: error ~h^2 = 1e-12, rounding ~1e-16/h = 1e-10
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dq = Eigen::Vector3d::Zero();
    dq[k] = h;
    const Eigen::Vector2d fd = (screen_coordinates(kUcmPosture + dq) - screen_coordinates(kUcmPosture - dq)) / (2 * h);
    EXPECT_NEAR((fd - J.col(k)).norm(), 0.0, 1e-8);
  }
  EXPECT_NEAR((J * null_direction(J)).norm(), 0.0, 1e-14);  // rounding of a unit vector
  EXPECT_NEAR(null_direction(J).norm(), 1.0, 1e-15);
}

TEST(Ucm, GaussianTrialsGiveTheirCovarianceWithinSamplingError) {
  const UcmFrame f = ucm_frame(kUcmPosture);
  const double su = 0.02, s1 = 0.005, s2 = 0.01;  // SDs along e, r1, r2 [rad]
  const int n = 4000;
  RandomStream rng(12345);
  std::vector<Eigen::Vector3d> q(n);
  for (auto& v : q) v = kUcmPosture + su * rng.normal() * f.e + s1 * rng.normal() * f.r1 + s2 * rng.normal() * f.r2;
  const UcmValues v = ucm_values(ucm_sums(q, 0));
  // Sampling SDs of the estimates for N Gaussian trials: var(s^2 chi2_N / N) = 2 s^4 / N; V_ORT
  // is the mean of two such. Four SDs: a chance of failure below 1e-4 for an unbiased estimate.
  const double sd_ucm = su * su * std::sqrt(2.0 / n);
  const double sd_ort = 0.5 * std::sqrt(2.0 * (std::pow(s1, 4) + std::pow(s2, 4)) / n);
  EXPECT_NEAR(v.v_ucm, su * su, 4 * sd_ucm);
  EXPECT_NEAR(v.v_ort, 0.5 * (s1 * s1 + s2 * s2), 4 * sd_ort);
  EXPECT_GT(v.dv, 0.0);  // the variance lies mostly along the manifold
}

TEST(Ucm, VarianceWhollyInTheNullSpaceGivesDvThree) {
  const UcmFrame f = ucm_frame(kUcmPosture);
  std::vector<Eigen::Vector3d> q;
  for (double z : {0.01, 0.02, 0.005, 0.03}) {  // pairs +-z: the mean is the posture itself
    q.push_back(kUcmPosture + z * f.e);
    q.push_back(kUcmPosture - z * f.e);
  }
  const UcmValues v = ucm_values(ucm_sums(q, 0));
  EXPECT_NEAR(v.dv, 3.0, 1e-12);  // rounding of the deviations (~1e-17 rad^2 against 1e-4)
  EXPECT_GT(v.dvz, 10.0);         // 0.5 ln(V_UCM / 2 V_ORT) with V_ORT at rounding level
  // With a null direction along a coordinate the split is exact: V_ORT = 0, dVz = +inf.
  const Eigen::Vector3d ez(0, 0, 1);
  const UcmValues exact = ucm_values(ucm_sums({{0, 0, 0.1}, {0, 0, -0.1}, {0, 0, 0.3}}, ez, 0));
  EXPECT_EQ(exact.dv, 3.0);
  EXPECT_EQ(exact.dvz, std::numeric_limits<double>::infinity());
}

TEST(Ucm, VarianceWhollyInTheRangeGivesDvMinusOneAndAHalf) {
  const UcmFrame f = ucm_frame(kUcmPosture);
  std::vector<Eigen::Vector3d> q;
  for (auto [a, b] : {std::pair{0.01, 0.02}, {-0.03, 0.01}, {0.005, -0.02}}) {
    q.push_back(kUcmPosture + a * f.r1 + b * f.r2);
    q.push_back(kUcmPosture - a * f.r1 - b * f.r2);
  }
  const UcmValues v = ucm_values(ucm_sums(q, 0));
  EXPECT_NEAR(v.dv, -1.5, 1e-12);  // rounding, as above
  const UcmValues exact = ucm_values(ucm_sums({{0.1, 0, 0}, {0, 0.2, 0}, {-0.1, 0.3, 0}}, Eigen::Vector3d(0, 0, 1), 0));
  EXPECT_EQ(exact.dv, -1.5);
  EXPECT_EQ(exact.dvz, -std::numeric_limits<double>::infinity());
}

TEST(Ucm, CoincidentTrialsGiveZeroVariancesAndNan) {
  const UcmValues v = ucm_values(ucm_sums({kUcmPosture, kUcmPosture, kUcmPosture}, 0));
  EXPECT_EQ(v.v_ucm, 0.0);
  EXPECT_EQ(v.v_ort, 0.0);
  EXPECT_EQ(v.v_tot, 0.0);
  EXPECT_TRUE(std::isnan(v.dv));
  EXPECT_TRUE(std::isnan(v.dvz));
}

TEST(Ucm, ResultDoesNotDependOnTheSignOrBasisOfTheSubspaces) {
  RandomStream rng(7);
  std::vector<Eigen::Vector3d> q(30);
  for (auto& v : q) v = kUcmPosture + 0.02 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : q) mean += v;
  mean /= 30.0;
  const Eigen::Vector3d e = null_direction(screen_jacobian(mean));
  const UcmSums plus = ucm_sums(q, e, 0), minus = ucm_sums(q, -e, 0);
  EXPECT_EQ(plus.ss_ucm, minus.ss_ucm);  // (-e . d)^2 = (e . d)^2 exactly
  EXPECT_EQ(plus.ss_ort, minus.ss_ort);
  // The range's sum of squares from two range bases turned by different angles, with signs.
  for (double turn : {0.0, 0.7, 2.1}) {
    const UcmFrame f = ucm_frame(mean, turn);
    double ss = 0.0;
    for (const auto& v : q) {
      const Eigen::Vector3d d = v - mean;
      ss += std::pow(f.r1.dot(d), 2) + std::pow(-f.r2.dot(d), 2);
    }
    EXPECT_NEAR(ss, plus.ss_ort, 1e-14 * plus.ss_tot + 1e-20);  // rounding of 30 squared sums
  }
}

TEST(Ucm, DvzIsTheFisherTransformOfDv) {
  for (auto [u, o] : {std::pair{1.0, 1.0}, {2.0, 1.0}, {0.1, 3.0}, {5.0, 0.01}}) {
    const UcmValues v = ucm_values({u, 2 * o, u + 2 * o, 1.0});
    EXPECT_NEAR(v.dvz, 0.5 * std::log((v.dv + 1.5) / (3.0 - v.dv)), 1e-12);  // rounding of dV near its bounds
    EXPECT_GE(v.dv, -1.5);
    EXPECT_LE(v.dv, 3.0);
  }
  // dVz = 0 at V_UCM = 2 V_ORT, where dV = 0.75.
  const UcmValues zero = ucm_values({2.0, 2.0, 4.0, 1.0});
  EXPECT_DOUBLE_EQ(zero.dv, 0.75);
  EXPECT_EQ(zero.dvz, 0.0);
}

TEST(Ucm, DdofOneDividesByNMinusOne) {
  const std::vector<Eigen::Vector3d> q{{0.1, 0, 0}, {0, 0.2, 0.1}, {-0.1, 0.1, 0.2}, {0.05, 0.0, -0.1}};
  const UcmValues v0 = ucm_values(ucm_sums(q, 0)), v1 = ucm_values(ucm_sums(q, 1));
  EXPECT_NEAR(v1.v_ucm, v0.v_ucm * 4.0 / 3.0, 1e-15);  // rounding
  EXPECT_NEAR(v1.v_ort, v0.v_ort * 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(v1.dv, v0.dv, 1e-14);                     // the ratio does not depend on it
}

TEST(Ucm, PoolingAddsSumsOfSquaresAndDegreesOfFreedom) {
  // Two targets, 3 and 5 trials, ddof = 1: pooled V_UCM = (SS_1 + SS_2) / ((3 - 1) + (5 - 1)).
  const Eigen::Vector3d ez(0, 0, 1);
  const std::vector<Eigen::Vector3d> a{{0, 0, 0.1}, {0, 0.1, 0}, {0.1, 0, 0}};
  const std::vector<Eigen::Vector3d> b{{0, 0, 0.2}, {0, 0, 0}, {0, 0, 0.1}, {0, 0, 0.3}, {0.1, 0.1, 0.1}};
  const UcmSums sa = ucm_sums(a, ez, 1), sb = ucm_sums(b, ez, 1);
  const UcmValues p = ucm_values(sa + sb);
  // By hand: deviations in z of a: mean 0.1/3; of b: mean 0.7/5.
  double ssz = 0.0;
  for (const auto& v : a) ssz += std::pow(v[2] - 0.1 / 3, 2);
  for (const auto& v : b) ssz += std::pow(v[2] - 0.7 / 5, 2);
  EXPECT_NEAR(p.v_ucm, ssz / 6.0, 1e-15);  // rounding
  // Not the average of the targets' dV.
  const double mean_dv = 0.5 * (ucm_values(sa).dv + ucm_values(sb).dv);
  EXPECT_GT(std::abs(p.dv - mean_dv), 0.01);
}

NormalisedTrials line_trials(int n, int points) {
  NormalisedTrials t(n);
  RandomStream rng(3);
  for (auto& trial : t) {
    const Eigen::Vector3d end = kUcmPosture + 0.01 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    for (int k = 0; k < points; ++k) trial.push_back(end * k / (points - 1.0));
  }
  return t;
}

TEST(Ucm, EndEqualsTheNormalisedTimeAnalysisAtOne) {
  // Trials of different durations and sample counts, normalised; the end from the last samples.
  TrialSet set;
  RandomStream rng(11);
  for (int i = 0; i < 6; ++i) {
    Trial t;
    const int samples = 50 + 7 * i;
    const double duration = 0.4 + 0.05 * i;
    const Eigen::Vector3d end = kUcmPosture + 0.01 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    for (int k = 0; k < samples; ++k) {
      const double s = k / (samples - 1.0);
      t.t.push_back(duration * s);
      t.q.push_back(end * s * s);
    }
    set.push_back(t);
  }
  UcmOptions o;
  o.bootstrap = 0;
  const TargetUcm a = analyse_ucm(normalise_trials(set, 101), o);
  std::vector<Eigen::Vector3d> finals;
  for (const Trial& t : set) finals.push_back(t.q.back());
  const UcmSums end = ucm_sums(finals, 0);
  EXPECT_EQ(a.series.back().ss_ucm, end.ss_ucm);  // the same postures, the same arithmetic
  EXPECT_EQ(a.series.back().ss_ort, end.ss_ort);
  EXPECT_EQ(a.time.back(), 1.0);
  // At t = 0 all trials start at rest at neutral: V's 0, dV NaN, without an error.
  EXPECT_EQ(ucm_values(a.series.front()).v_tot, 0.0);
  EXPECT_TRUE(std::isnan(ucm_values(a.series.front()).dv));
}

TEST(Ucm, BootstrapIsSeededAndBracketsTheEstimate) {
  const NormalisedTrials t = line_trials(40, 11);
  UcmOptions o;
  o.bootstrap = 400;
  const TargetUcm a = analyse_ucm(t, o, 5), b = analyse_ucm(t, o, 5);
  EXPECT_EQ(a.dv_end_ci.low, b.dv_end_ci.low);
  EXPECT_EQ(a.dv_end_ci.high, b.dv_end_ci.high);
  const double dv = ucm_values(a.end).dv;
  EXPECT_LT(a.dv_end_ci.low, dv);
  EXPECT_GT(a.dv_end_ci.high, dv);
  o.seed = 2;
  EXPECT_NE(analyse_ucm(t, o, 5).dv_end_ci.low, a.dv_end_ci.low);
}

TEST(Ucm, BadTrialSetsAreRefused) {
  UcmOptions o;
  EXPECT_THROW(analyse_ucm(line_trials(1, 11), o), InputError);
  NormalisedTrials uneven = line_trials(3, 11);
  uneven[1].pop_back();
  EXPECT_THROW(analyse_ucm(uneven, o), InputError);
  NormalisedTrials nan = line_trials(3, 11);
  nan[2][4][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(analyse_ucm(nan, o), InputError);
  Trial back{{0.0, 0.2, 0.1}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  try {
    normalise_trials({back}, 11);
    ADD_FAILURE() << "non-monotonic time accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trial 0: trial: time is not increasing at sample 2"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wristlab
