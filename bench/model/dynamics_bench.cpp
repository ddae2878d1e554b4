// Per-state cost of the model and the cost of one simulated pointing movement.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/simulator.hpp"
#include "wristlab/model/trajectory.hpp"

namespace {

using wristlab::Parameters;
using Vec = Eigen::Vector3d;
using wristlab::kDeg;

struct States {
  std::vector<Vec> q, qd, qdd;
  explicit States(std::size_t n) {
    std::mt19937 gen(42);
    std::uniform_real_distribution<double> a(-1.5, 1.5), w(-0.7, 0.7), v(-3, 3), acc(-40, 40);
    for (std::size_t i = 0; i < n; ++i) {
      const double qa = a(gen), qb = w(gen), qg = w(gen);
      q.emplace_back(qa, qb, qg);
      const double va = v(gen), vb = v(gen), vg = v(gen);
      qd.emplace_back(va, vb, vg);
      const double aa = acc(gen), ab = acc(gen), ag = acc(gen);
      qdd.emplace_back(aa, ab, ag);
    }
  }
};

const States& states() {
  static const States s(1024);
  return s;
}

// A 0.25 kg tool off the pointing axis with products of inertia (the full-tensor path).
wristlab::Tool tool_off_axis() {
  wristlab::Tool t;
  t.mass_kg = 0.25;
  t.com_m = Vec(0.012, -0.085, 0.02);
  t.inertia_kg_m2 << 4e-4, 3e-5, -2e-5, 3e-5, 1e-4, 4e-5, -2e-5, 4e-5, 3.6e-4;
  return t;
}

void BM_InverseDynamicsComponents(benchmark::State& state) {
  const wristlab::DynamicsModel model(wristlab::mean_parameters());
  const States& s = states();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wristlab::inverse_dynamics(model, s.q[i], s.qd[i], s.qdd[i]));
    i = (i + 1) & 1023;
  }
}
BENCHMARK(BM_InverseDynamicsComponents);

// The per-component inverse dynamics of N states read from and written to flat arrays, as the
// Python package's inverse_dynamics does (the C++ loop its benchmark compares with).
void BM_InverseDynamicsArrays(benchmark::State& state) {
  const wristlab::DynamicsModel model(wristlab::mean_parameters());
  const auto n = static_cast<std::size_t>(state.range(0));
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> q(3 * n), qd(3 * n), qdd(3 * n);
  for (std::size_t i = 0; i < 3 * n; ++i) q[i] = u(gen), qd[i] = 3 * u(gen), qdd[i] = 30 * u(gen);
  std::vector<std::vector<double>> out(6, std::vector<double>(3 * n));
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = 3 * i;
      const wristlab::TorqueComponents t = wristlab::inverse_dynamics(
          model, Vec(q[k], q[k + 1], q[k + 2]), Vec(qd[k], qd[k + 1], qd[k + 2]), Vec(qdd[k], qdd[k + 1], qdd[k + 2]));
      const Vec* parts[6] = {&t.acceleration, &t.velocity_product, &t.damping, &t.stiffness, &t.gravity, &t.total};
      for (int c = 0; c < 6; ++c)
        for (int j = 0; j < 3; ++j) out[c][k + j] = (*parts[c])[j];
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_InverseDynamicsArrays)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_InverseDynamicsTotal(benchmark::State& state) {
  const wristlab::DynamicsModel model(wristlab::mean_parameters());
  const States& s = states();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wristlab::inverse_dynamics_total(model, s.q[i], s.qd[i], s.qdd[i]));
    i = (i + 1) & 1023;
  }
}
BENCHMARK(BM_InverseDynamicsTotal);

// The same with a tool off the pointing axis with products of inertia (the full-tensor path).
void BM_InverseDynamicsTotalWithTool(benchmark::State& state) {
  Parameters p = wristlab::mean_parameters();
  p.tool = tool_off_axis();
  const wristlab::DynamicsModel model(p);
  const States& s = states();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wristlab::inverse_dynamics_total(model, s.q[i], s.qd[i], s.qdd[i]));
    i = (i + 1) & 1023;
  }
}
BENCHMARK(BM_InverseDynamicsTotalWithTool);

// The kernel on a DynamicsModel built once per parameter set (as the movement costs call it),
// Table 2-3's hand alone (Arg 0) and with the tool above (Arg 1): the cost a tool adds per state.
// The total torque of the 1024 states in turn on a model built once.
void total_torque_loop(benchmark::State& state, const wristlab::DynamicsModel& model) {
  const States& s = states();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wristlab::inverse_dynamics_total(model, s.q[i], s.qd[i], s.qdd[i]));
    i = (i + 1) & 1023;
  }
}

void BM_InverseDynamicsKernel(benchmark::State& state) {
  Parameters p = wristlab::mean_parameters();
  if (state.range(0) == 1) p.tool = tool_off_axis();
  total_torque_loop(state, wristlab::DynamicsModel(p));
}
BENCHMARK(BM_InverseDynamicsKernel)->ArgName("tool")->Arg(0)->Arg(1);

// The same with the large-angle stiffness at its defaults (Arg 1; Arg 0 the linear K q): the
// cost of the six exponentials per state.
void BM_InverseDynamicsKernelStiffnessLimits(benchmark::State& state) {
  Parameters p = wristlab::mean_parameters();
  if (state.range(0) == 1) p.stiffness_limits.emplace();
  total_torque_loop(state, wristlab::DynamicsModel(p));
}
BENCHMARK(BM_InverseDynamicsKernelStiffnessLimits)->ArgName("limits")->Arg(0)->Arg(1);

void BM_ForwardAcceleration(benchmark::State& state) {
  const wristlab::DynamicsModel model(wristlab::mean_parameters());
  const States& s = states();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wristlab::forward_acceleration(model, s.q[i], s.qd[i], s.qdd[i] * 0.01));
    i = (i + 1) & 1023;
  }
}
BENCHMARK(BM_ForwardAcceleration);

// A 0.5 s minimum-jerk movement's inverse-dynamics torques, then 1 s of settling.
void simulate_movement(benchmark::State& state, wristlab::IntegrationMethod method, double rtol) {
  const Parameters p = wristlab::mean_parameters();
  const wristlab::DynamicsModel model(p);
  const wristlab::MinimumJerkMovement plan(Vec::Zero(), Vec(5 * kDeg, -12 * kDeg, 8 * kDeg), 0.5);
  const wristlab::TorqueLaw law = [&](double t, const Vec&, const Vec&) {
    const wristlab::JointSample js = plan.sample(t);
    return wristlab::inverse_dynamics_total(model, js.q, js.qd, js.qdd);
  };
  wristlab::SimulatorOptions o;
  o.t_end = 1.5;
  o.breakpoints = {0.5};
  o.method = method;
  o.relative_tolerance = rtol;
  o.absolute_tolerance = rtol * 1e-2;
  wristlab::Simulator sim;
  long steps = 0;
  for (auto _ : state) {
    const wristlab::SimulationResult r = sim.run(p, Vec::Zero(), Vec::Zero(), law, o);
    steps = r.steps;
    benchmark::DoNotOptimize(r.q.back());
  }
  state.counters["steps"] = static_cast<double>(steps);
}

void BM_SimulateMovementBdf(benchmark::State& state) {
  simulate_movement(state, wristlab::IntegrationMethod::kBdf, 1e-8);
}
BENCHMARK(BM_SimulateMovementBdf)->Unit(benchmark::kMicrosecond);

void BM_SimulateMovementAdams(benchmark::State& state) {
  simulate_movement(state, wristlab::IntegrationMethod::kAdams, 1e-8);
}
BENCHMARK(BM_SimulateMovementAdams)->Unit(benchmark::kMicrosecond);

}  // namespace
