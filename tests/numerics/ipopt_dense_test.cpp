#include "wristlab/numerics/ipopt_dense.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <string>

namespace wristlab {
namespace {

using test::equality_problem;

TEST(Nlp, IpoptIsQuiet) {
  testing::internal::CaptureStdout();
  const NlpResult r = solve_ipopt(equality_problem(true), NlpVector::Zero(3));
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_TRUE(r.summary.ok());
  EXPECT_EQ(out, "");
}

}  // namespace
}  // namespace wristlab
