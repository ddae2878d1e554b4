// The checks a study adds to each prediction (study/prediction_checks.hpp): the final posture's
// linearisation, the smallest eigenvalue of Kt, the stiffness along the pointing curve and the
// reasons, beside the cost of the prediction they check (an interaction target is ~0.3 ms).
#include <benchmark/benchmark.h>

#include "wristlab/common/units.hpp"
#include "wristlab/study/prediction_checks.hpp"

namespace {

void BM_CheckPrediction(benchmark::State& state) {
  const wristlab::DynamicsModel m(wristlab::mean_parameters());
  const wristlab::StaticStability start = wristlab::start_posture_stability(m);
  const wristlab::PredictionCheckOptions options;
  wristlab::Prediction base;
  base.posture = Eigen::Vector3d(4, -9, 11) * wristlab::kDeg;
  base.pointing_error = 1.2 * wristlab::kDeg;
  for (auto _ : state) {
    wristlab::Prediction p = base;
    wristlab::check_prediction(p, m, start, options);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_CheckPrediction)->Unit(benchmark::kMicrosecond);

}  // namespace
