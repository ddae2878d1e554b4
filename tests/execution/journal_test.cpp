#include "wristlab/execution/journal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

Prediction sample_prediction(double x) {
  Prediction p;
  p.posture = {x, -x / 3.0, 1.0 / 7.0};
  p.delta_ps = x;
  p.cost = std::nan("");
  p.pointing_error = 1e-300;
  p.status = PredictionStatus::kWarning;
  p.reason = "solvers disagree by 2 deg\nsee log";
  p.diagnostics["solver spread deg"] = 0.1 + x;
  return p;
}

void expect_same(const Prediction& a, const Prediction& b) {
  EXPECT_EQ(a.posture, b.posture);
  EXPECT_EQ(a.delta_ps, b.delta_ps);
  EXPECT_EQ(std::isnan(a.cost), std::isnan(b.cost));
  if (!std::isnan(a.cost)) {
    EXPECT_EQ(a.cost, b.cost);
  }
  EXPECT_EQ(a.pointing_error, b.pointing_error);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.diagnostics, b.diagnostics);
  ASSERT_EQ(a.solver.has_value(), b.solver.has_value());
  if (a.solver) {
    EXPECT_EQ(a.solver->status, b.solver->status);
    EXPECT_EQ(a.solver->message, b.solver->message);
    EXPECT_EQ(a.solver->iterations, b.solver->iterations);
    EXPECT_EQ(a.solver->evaluations, b.solver->evaluations);
  }
}

TEST(Journal, PredictionsRoundTripExactly) {
  for (double x : {0.0, 0.1, -1.0 / 3.0, 123.456e-9}) {
    const Prediction p = sample_prediction(x);
    expect_same(parse_prediction(serialize_prediction(p), "here"), p);
  }
  EXPECT_THROW(parse_prediction("0 1 2", "here"), InputError);
  EXPECT_THROW(parse_prediction("7 1 2 3 4 5 6 x 0", "here"), InputError);
}

TEST(Journal, SolverSummariesRoundTripBeforeTheMovement) {
  Prediction p = sample_prediction(0.5);
  p.solver = SolverSummary{SolverStatus::kMaxIterations, "Maximum_Iterations_Exceeded after 500", 500, 1234};
  expect_same(parse_prediction(serialize_prediction(p), "here"), p);
  p.solver->message.clear();  // an empty message is a token too
  p.movement = std::make_shared<PredictedMovement>(PredictedMovement{
      MovementPath::kMinimumJerk, {0.0, 1.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()},
      {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}});
  const Prediction back = parse_prediction(serialize_prediction(p), "here");
  expect_same(back, p);
  EXPECT_TRUE(back.movement);
  // A status outside SolverStatus, or a fractional count: refused.
  for (const char* bad : {" solver 4 1 1 x", " solver 0 1.5 1 x", " solver 0 -1 1 x"})
    EXPECT_THROW(parse_prediction(serialize_prediction(sample_prediction(0.5)) + bad, "here"), InputError);
}

TEST(Journal, MovementsRoundTripExactly) {
  Prediction p = sample_prediction(0.25);
  auto m = std::make_shared<PredictedMovement>();
  m->path = MovementPath::kFree;
  for (int k = 0; k < 3; ++k) {
    m->t.push_back(k / 3.0);
    m->q.push_back(Eigen::Vector3d(k, -1.0 / 7.0, 1e-300));
    m->qd.push_back(Eigen::Vector3d(0.1 * k, 2.0 / 3.0, -5e10));
    m->tau.push_back(Eigen::Vector3d(-k, 1.0 / 9.0, 0.0));
  }
  p.movement = m;
  const Prediction back = parse_prediction(serialize_prediction(p), "here");
  expect_same(back, p);
  ASSERT_TRUE(back.movement);
  EXPECT_EQ(back.movement->path, MovementPath::kFree);
  EXPECT_EQ(back.movement->t, m->t);
  EXPECT_EQ(back.movement->q, m->q);
  EXPECT_EQ(back.movement->qd, m->qd);
  EXPECT_EQ(back.movement->tau, m->tau);
  EXPECT_FALSE(parse_prediction(serialize_prediction(sample_prediction(0.25)), "here").movement);
  // Cut short, a bad path or count, or text after it: refused.
  const std::string line = serialize_prediction(p);
  EXPECT_THROW(parse_prediction(line.substr(0, line.size() - 4), "here"), InputError);
  for (const char* bad : {" movement curved 2 0 0 0 0 0 0 0 0 0 0", " movement free 1 0 0 0 0 0 0 0 0 0 0"})
    EXPECT_THROW(parse_prediction(serialize_prediction(sample_prediction(0.25)) + bad, "here"), InputError);
  EXPECT_THROW(parse_prediction(line + " 1", "here"), InputError);
}

TEST(Journal, ResumeReadsFinishedItemsAndIgnoresACutLastLine) {
  test::TempDir dir;
  const std::string path = dir.file("study.journal");
  {
    Journal j(path, "abc", false);
    j.record(3, sample_prediction(0.3));
    j.record(0, sample_prediction(0.0));
  }
  std::ofstream(path, std::ios::app) << "5 1 0.5 0.1";  // killed mid-write
  {
    Journal j(path, "abc", true);
    ASSERT_EQ(j.finished().size(), 2u);
    expect_same(j.finished().at(3), sample_prediction(0.3));
    j.record(5, sample_prediction(0.5));
  }
  Journal j(path, "abc", true);
  ASSERT_EQ(j.finished().size(), 3u);
  expect_same(j.finished().at(5), sample_prediction(0.5));
}

TEST(Journal, AJournalOfAnotherConfigIsRefused) {
  test::TempDir dir;
  const std::string path = dir.file("j");
  { Journal j(path, fingerprint("config A"), false); }
  try {
    Journal j(path, fingerprint("config B"), true);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("written for another config"), std::string::npos) << e.what();
  }
  // Without resume it starts afresh.
  Journal fresh(path, fingerprint("config B"), false);
  EXPECT_TRUE(fresh.finished().empty());
}

TEST(Journal, FingerprintDependsOnEveryByte) {
  EXPECT_EQ(fingerprint("abc"), fingerprint("abc"));
  EXPECT_NE(fingerprint("abc"), fingerprint("abd"));
  EXPECT_EQ(fingerprint("").size(), 16u);
}

}  // namespace
}  // namespace wristlab
