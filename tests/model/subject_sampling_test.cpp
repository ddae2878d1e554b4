#include "wristlab/model/subject_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

TEST(Sampling, SampleKDependsOnlyOnSeedAndK) {
  MonteCarloDesign d;
  d.samples = 50;
  d.seed = 7;
  d.draws = {{"K_aa_scale", ParameterDraw::Kind::kLognormal, 1.0, 0.3}};
  const auto all = sample_subjects(mean_parameters(), d);
  EXPECT_EQ(sample_subject(mean_parameters(), d, 31).K, all[31].K);
  d.seed = 8;
  EXPECT_NE(sample_subject(mean_parameters(), d, 31).K(0, 0), all[31].K(0, 0));
}

TEST(Sampling, MomentsMatchTheDistributions) {
  // 20000 draws: the sample mean's standard error is sd / sqrt(n) = 0.7 % of sd; 5 SE bounds.
  MonteCarloDesign d;
  d.samples = 20000;
  d.draws = {{"B_aa", ParameterDraw::Kind::kNormal, 0.03, 0.005},
             {"K_gg", ParameterDraw::Kind::kUniform, 2.0, 3.0},
             {"K_aa_scale", ParameterDraw::Kind::kLognormal, 2.0, 0.25}};
  const auto s = sample_subjects(mean_parameters(), d);
  double m_b = 0, m_k = 0, m_log = 0, v_b = 0;
  for (const Parameters& p : s) {
    m_b += p.B(0, 0);
    m_k += p.K(2, 2);
    m_log += std::log(p.K(0, 0) / mean_parameters().K(0, 0));
  }
  const double n = static_cast<double>(s.size());
  m_b /= n;
  m_k /= n;
  m_log /= n;
  for (const Parameters& p : s) v_b += (p.B(0, 0) - m_b) * (p.B(0, 0) - m_b);
  EXPECT_NEAR(m_b, 0.03, 5 * 0.005 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(v_b / (n - 1)), 0.005, 0.005 * 0.05);
  EXPECT_NEAR(m_k, 2.5, 5 * (1.0 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(m_log, std::log(2.0), 5 * 0.25 / std::sqrt(n));
}

TEST(Sampling, BetweenPresetsStaysOnTheSegmentAndValid) {
  MonteCarloDesign d;
  d.samples = 200;
  d.between_presets = true;
  const Parameters male = male_parameters(), female = female_parameters();
  for (const Parameters& p : sample_subjects(mean_parameters(), d)) {
    const double u = (p.m - male.m) / (female.m - male.m);
    EXPECT_GE(u, 0.0);
    EXPECT_LE(u, 1.0);
    EXPECT_NEAR(p.K(1, 2), male.K(1, 2) + u * (female.K(1, 2) - male.K(1, 2)), 1e-15);
    EXPECT_EQ(validate(p), "");
  }
}

TEST(Sampling, InvalidDrawsAreRedrawnOrRefused) {
  MonteCarloDesign d;
  d.samples = 20;
  d.draws = {{"m", ParameterDraw::Kind::kNormal, 0.01, 0.02}};  // often negative: redrawn
  for (const Parameters& p : sample_subjects(mean_parameters(), d)) EXPECT_GT(p.m, 0.0);
  d.draws = {{"m", ParameterDraw::Kind::kUniform, -2.0, -1.0}};  // never valid
  EXPECT_THROW(sample_subjects(mean_parameters(), d), InputError);
  d.draws = {{"K_zz", ParameterDraw::Kind::kUniform, 0, 1}};
  EXPECT_NE(validate(d).find("unknown parameter 'K_zz'"), std::string::npos);
}

}  // namespace
}  // namespace wristlab
