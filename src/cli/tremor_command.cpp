// wristlab tremor: the full nonlinear model held at a rest posture and driven by a sinusoidal
// or band-limited torque; the steady-state excursion of each joint and of the pointing
// direction, beside the linear prediction for a sinusoid (docs/tremor.md).
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "rest_options.hpp"
#include "wristlab/io/table_file.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/frequency_response.hpp"
#include "wristlab/model/tremor.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace tremor_command {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct Options {
  RestOptions rest;
  UnstableRestOption unstable;
  std::vector<double> amplitude_nm{0.0, 0.01, 0.01};
  double frequency_hz = 6.0;
  std::vector<double> band_hz;
  int components = 64;
  unsigned long long seed = 1;
  double duration = 5.0;
  double transient = 3.0;
  double dt = 0.0;
  std::string output;
};

void run(const Options& o) {
  const Parameters p = resolve_parameters(o.rest.params);
  const Eigen::Vector3d q0 = o.rest.posture();
  TremorInput in;
  if (o.amplitude_nm.size() != 3) throw InputError("--amplitude-nm takes three torques: alpha,beta,gamma [N m]");
  in.amplitude_nm = Eigen::Vector3d(o.amplitude_nm[0], o.amplitude_nm[1], o.amplitude_nm[2]);
  in.frequency_hz = o.frequency_hz;
  if (!o.band_hz.empty()) {
    if (o.band_hz.size() != 2) throw InputError("--band-hz takes two frequencies: low,high [Hz]");
    in.band_low_hz = o.band_hz[0];
    in.band_high_hz = o.band_hz[1];
    if (!(in.band_high_hz > in.band_low_hz))
      throw InputError("--band-hz: the band " + format_double(in.band_low_hz) + "," +
                       format_double(in.band_high_hz) + " Hz is empty (need low < high)");
  }
  in.components = o.components;
  in.seed = o.seed;
  if (const std::string problem = validate(in); !problem.empty())
    throw InputError("--amplitude-nm, --frequency-hz, --band-hz, --components: " + problem);
  if (!(o.duration > 0.0)) throw InputError("--duration must be positive [s]");
  if (!(o.transient >= 0.0)) throw InputError("--transient must not be negative [s]");
  if (!(o.dt >= 0.0)) throw InputError("--dt must not be negative [s] (0: a fiftieth of the shortest period)");

  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), q0);
  const StaticStability stability = o.unstable.check(lin, "a tremor steady state");
  const TremorSimulation s = simulate_tremor(p, q0, in, o.duration, o.transient, o.dt);
  if (!s.steady_state && !o.unstable.allow)
    throw InputError("not a steady state: " + steady_state_problem(s) + " (--allow-unstable reports it anyway)");
  const SimulationResult& r = s.simulation;
  if (!o.output.empty()) {
    const TremorTorque tremor(in);
    const Eigen::Vector3d hold = static_torque(DynamicsModel(p), q0);
    CsvTable table;
    table.header = {"time",     "alpha",     "beta",      "gamma",    "alpha_dot",
                    "beta_dot", "gamma_dot", "tau_alpha", "tau_beta", "tau_gamma"};
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      const Eigen::Vector3d tau = hold + tremor(r.t[k]);
      std::vector<std::string> row{format_double(r.t[k])};
      for (const Eigen::Vector3d* v : {&r.q[k], &r.qd[k], &tau})
        for (int j = 0; j < 3; ++j) row.push_back(format_double((*v)[j]));
      table.rows.push_back(std::move(row));
    }
    write_table_file(o.output, table, "wristlab tremor");
  }

  std::printf("tremor at rest at (%.1f, %.1f, %.1f) deg, parameters %s, torque (%g, %g, %g) N m ",
              o.rest.posture_deg[0], o.rest.posture_deg[1], o.rest.posture_deg[2], o.rest.params.c_str(), in.amplitude_nm[0],
              in.amplitude_nm[1], in.amplitude_nm[2]);
  if (in.band()) std::printf("band %g-%g Hz (%d components, seed %llu)\n", in.band_low_hz, in.band_high_hz, in.components, in.seed);
  else std::printf("at %g Hz\n", in.frequency_hz);
  if (!stability.stable()) std::printf("%s\n", unstable_rest_mark(stability).c_str());
  if (s.steady_state && std::isnan(s.growth))
    std::printf("steady state over %g s after a %g s transient (not checked for growth or drift: half the window "
                "holds less than a period, or than ten of a band's lowest frequency):\n", o.duration, o.transient);
  else if (s.steady_state)
    std::printf("steady state over %g s after a %g s transient (RMS growth from the first to the second half %.3f, "
                "mean offset %.3f of the RMS):\n",
                o.duration, o.transient, s.growth, s.offset);
  else
    std::printf("NOT A STEADY STATE: %s; the excursion over %g s after a %g s transient:\n",
                steady_state_problem(s).c_str(), o.duration, o.transient);
  std::printf("  %-9s %12s %12s", "", "peak [deg]", "rms [deg]");
  Eigen::Vector3d linear_joint = Eigen::Vector3d::Zero();
  double linear_pointing = 0.0;
  if (!in.band()) {
    // To first order the joints move as H u, the pointing direction on the ellipse dp/dq H u.
    const Eigen::Vector3cd x = joint_receptance(lin, in.frequency_hz) * in.amplitude_nm.cast<std::complex<double>>();
    linear_joint = x.cwiseAbs();
    linear_pointing = peak_excursion(lin.pointing.cast<std::complex<double>>() * x);
    std::printf(" %14s", "linear [deg]");
  }
  std::printf("\n");
  const char* names[3] = {"alpha", "beta", "gamma"};
  for (int j = 0; j < 3; ++j) {
    std::printf("  %-9s %12.5f %12.5f", names[j], s.steady.joint_peak[j] * kRadToDeg, s.steady.joint_rms[j] * kRadToDeg);
    if (!in.band()) std::printf(" %14.5f", linear_joint[j] * kRadToDeg);
    std::printf("\n");
  }
  std::printf("  %-9s %12.5f %12.5f", "pointing", s.steady.pointing_peak * kRadToDeg, s.steady.pointing_rms * kRadToDeg);
  if (!in.band()) std::printf(" %14.5f", linear_pointing * kRadToDeg);
  std::printf("\n");
}

}  // namespace tremor_command

void add_tremor_command(CLI::App& app) {
  using namespace tremor_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "tremor",
      "Tremor in the time domain: the full model at rest at a posture, driven by a sinusoidal or "
      "band-limited torque; the steady-state excursion of each joint and of the pointing direction");
  o->rest.add_to(sub);
  o->unstable.add_to(sub);
  sub->add_option("--amplitude-nm", o->amplitude_nm,
                  "torque amplitude at alpha,beta,gamma [N m] (for a band: of the sinusoid with its RMS)")
      ->delimiter(',')->expected(3)->capture_default_str();
  sub->add_option("--frequency-hz", o->frequency_hz, "frequency of a sinusoidal torque [Hz]")->capture_default_str();
  sub->add_option("--band-hz", o->band_hz, "low,high: a band-limited torque instead of a sinusoid [Hz]")
      ->delimiter(',')->expected(2);
  sub->add_option("--components", o->components, "sinusoids summed in a band, random phases")->capture_default_str();
  sub->add_option("--seed", o->seed, "seed of the band's phases")->capture_default_str();
  sub->add_option("--duration", o->duration, "time measured after the transient [s]")->capture_default_str();
  sub->add_option("--transient", o->transient, "time simulated before measuring [s]")->capture_default_str();
  sub->add_option("--dt", o->dt, "output sample spacing [s]; 0: a fiftieth of the shortest period")
      ->capture_default_str();
  sub->add_option("--output", o->output,
                  "time series: time, angles, velocities, torques; CSV or .sto (radians) / .mot (degrees)");
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli
