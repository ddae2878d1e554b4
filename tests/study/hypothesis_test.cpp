// The hypothesis registry: registration at start-up and while the program runs, replacing,
// refusals, and predict_target() (the study's never-throwing prediction).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include "study_fixture.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {
namespace {

// Predicts a constant Delta-PS (and that posture), named by the value.
class ConstantHypothesis : public Hypothesis {
 public:
  explicit ConstantHypothesis(double delta_ps) : delta_ps_(delta_ps) {}
  Prediction predict(const Parameters&, const Target&) const override {
    if (std::isinf(delta_ps_)) throw NumericalError("infinite on purpose");
    Prediction p;
    p.delta_ps = delta_ps_;
    p.posture = Eigen::Vector3d(delta_ps_, 0.0, 0.0);
    return p;
  }

 private:
  double delta_ps_;
};

HypothesisInfo constant(const std::string& name, double value) {
  return declared_hypothesis<NoOptions>(
      name, "constant " + std::to_string(value) + " (test)", NoOptions{},
      [value](const NoOptions&) -> std::unique_ptr<Hypothesis> { return std::make_unique<ConstantHypothesis>(value); });
}

double predicted_delta_ps(const std::string& name) {
  return make_hypothesis(name)->predict(mean_parameters(), make_target(0.0, 15.0)).delta_ps;
}

bool is_registered(const std::string& name) {
  for (const HypothesisInfo& h : registered_hypotheses())
    if (h.name == name) return true;
  return false;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(HypothesisRegistry, RuntimeRegistrationIsListedAndBuilt) {
  EXPECT_FALSE(is_registered("test_runtime_a"));
  register_hypothesis(constant("test_runtime_a", 0.25));
  EXPECT_TRUE(is_registered("test_runtime_a"));
  EXPECT_EQ(predicted_delta_ps("test_runtime_a"), 0.25);
}

using RegistryStudyTest = test::StudyConfigTest;

TEST_F(RegistryStudyTest, RuntimeHypothesisRunsInAStudyConfig) {
  register_hypothesis(constant("test_runtime_study", 0.125));
  const StudyConfig c = load("study = \"r\"\n[targets]\ncount = 4\n[hypotheses]\nrun = [\"test_runtime_study\"]\n");
  EXPECT_EQ(c.hypotheses[0].description, "constant 0.125000 (test)");
  const StudyResult r = run_study(c, {});
  for (const TargetResult& t : r.points[0].hypotheses[0].targets) EXPECT_EQ(t.prediction.delta_ps, 0.125);
}

TEST(HypothesisRegistry, DuplicateNamesAreRefusedUnlessReplacingARuntimeOne) {
  register_hypothesis(constant("test_runtime_b", 1.0));
  EXPECT_EQ(error_of([] { register_hypothesis(constant("test_runtime_b", 2.0)); }),
            "hypothesis 'test_runtime_b' is already registered (pass replace to register it again)");
  EXPECT_EQ(predicted_delta_ps("test_runtime_b"), 1.0);
  register_hypothesis(constant("test_runtime_b", 2.0), /*replace=*/true);
  EXPECT_EQ(predicted_delta_ps("test_runtime_b"), 2.0);
  // Hypotheses registered at start-up are never replaced.
  EXPECT_EQ(error_of([] { register_hypothesis(constant("potential_energy", 0.0), true); }),
            "hypothesis 'potential_energy' is already registered (a built-in one)");
  EXPECT_EQ(error_of([] { register_hypothesis(constant("", 0.0)); }), "a hypothesis needs a name");
  EXPECT_EQ(error_of([] { register_hypothesis({"test_runtime_c", "no builder", nullptr, nullptr}); }),
            "hypothesis 'test_runtime_c' needs a builder");
}

TEST(HypothesisRegistry, ConcurrentRegistrationsAndLookupsAllLand) {
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k)
    threads.emplace_back([k] {
      register_hypothesis(constant("test_concurrent_" + std::to_string(k), k));
      for (int i = 0; i < 50; ++i) registered_hypotheses();
    });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < 8; ++k) EXPECT_EQ(predicted_delta_ps("test_concurrent_" + std::to_string(k)), k);
}

TEST(HypothesisRegistry, UnknownNameListsTheRegisteredOnes) {
  const std::string m = error_of([] { make_hypothesis("no_such_hypothesis"); });
  EXPECT_EQ(m.rfind("unknown hypothesis 'no_such_hypothesis' (registered: ", 0), 0u) << m;
  EXPECT_NE(m.find("potential_energy"), std::string::npos) << m;
}

TEST(PredictTarget, ExceptionsAndNonFiniteAnswersBecomeFailedStatuses) {
  const Target t = make_target(0.0, 15.0);
  const Prediction thrown = predict_target(ConstantHypothesis(INFINITY), mean_parameters(), t);
  EXPECT_EQ(thrown.status, PredictionStatus::kFailed);
  EXPECT_EQ(thrown.reason, "exception: infinite on purpose");
  const Prediction nan = predict_target(ConstantHypothesis(std::nan("")), mean_parameters(), t);
  EXPECT_EQ(nan.status, PredictionStatus::kFailed);
  EXPECT_EQ(nan.reason, "non-finite prediction");
  const Prediction ok = predict_target(ConstantHypothesis(0.5), mean_parameters(), t);
  EXPECT_EQ(ok.status, PredictionStatus::kOk);
  EXPECT_EQ(ok.delta_ps, 0.5);
}

}  // namespace
}  // namespace wristlab
