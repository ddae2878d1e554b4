#include "wristlab/numerics/slsqp.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <string>

namespace wristlab {
namespace {

using test::equality_problem;

TEST(Nlp, RefusesMismatchedBounds) {
  NlpProblem p = equality_problem(true);
  p.lower = NlpVector::Zero(2);
  const NlpResult r = solve_slsqp(p, NlpVector::Zero(3));
  EXPECT_EQ(r.summary.status, SolverStatus::kFailed);
  EXPECT_NE(r.summary.message.find("bounds"), std::string::npos);
}

}  // namespace
}  // namespace wristlab
