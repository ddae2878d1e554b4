#pragma once
/// \file model/motor_noise.hpp
/// Motor noise on the commanded joint torque, and open-loop trials of a planned torque under it.
///
/// The noisy torque of joint j at time t is
///     tau_j(t) + c_sdn |tau_j(t)| eta_jk + sigma_j xi_jk,   k = floor(t / noise_dt),
/// with eta_jk, xi_jk independent standard normals held over each interval
/// [k noise_dt, (k + 1) noise_dt): signal-dependent noise (Harris & Wolpert 1998) and constant
/// noise, both white noise held by a zero-order hold (not band-limited by a filter). The
/// variance of each held sample does not depend on noise_dt, so the noise's power at low
/// frequencies, and with it the variance of a posture that integrates the noise over a movement
/// much longer than noise_dt, grows about in proportion to noise_dt. The normals of a trial come
/// from its own seed (numerics/random.hpp), so a trial set does not depend on how its trials are
/// split over threads or processes.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"
#include "wristlab/model/movement_simulation.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/model/simulator.hpp"

namespace wristlab {

/// The motor noise's kind and size.
struct MotorNoise {
  double c_sdn = 0.0;  ///< signal-dependent coefficient: SD c_sdn |tau_j(t)| [-]; >= 0
  /// Constant SD sigma_j per joint (alpha, beta, gamma), or one value for all three [N m]; >= 0
  std::vector<double> sigma_nm{0.0};
  double noise_dt_s = 0.01;  ///< hold interval of each noise sample [s]; > 0

  template <class Fields>
  void fields(Fields& f) {
    f("c_sdn", c_sdn, Range{0.0, 10.0}, "", "signal-dependent noise: SD c_sdn |tau_j(t)| (Harris & Wolpert 1998)");
    f("sigma_nm", sigma_nm, Range{0.0, 100.0}, "N m", "constant noise SD per joint (alpha, beta, gamma), or one for all");
    f("noise_dt_s", noise_dt_s, Range{1e-5, 10.0}, "s", "each noise sample is held this long");
  }
  /// "" when valid, else what is wrong (sigma_nm has one or three values).
  std::string validate() const;
  /// sigma_j of joint j [N m].
  double sigma(int j) const { return sigma_nm.size() == 3 ? sigma_nm[static_cast<std::size_t>(j)] : sigma_nm.at(0); }
  /// No noise at all: c_sdn = 0 and every sigma 0.
  bool silent() const;
};

/// The noise of one trial of `duration` seconds from t = 0: the held normals of every interval.
class HeldNoise {
 public:
  HeldNoise(const MotorNoise& noise, double duration, std::uint64_t seed);
  /// The noisy torque at time t for the planned torque tau [N m].
  Eigen::Vector3d apply(double t, const Eigen::Vector3d& tau) const;

 private:
  MotorNoise noise_;
  std::vector<Eigen::Vector3d> eta_, xi_;  // per interval: signal-dependent and constant normals
};

/// The interval boundaries k noise_dt strictly inside (0, duration): the trial's breakpoints.
std::vector<double> noise_breakpoints(double noise_dt, double duration);

/// One open-loop trial: `plan` (interpolated linearly) plus the noise of `seed`, applied from
/// rest at q0 at t = 0 up to plan.t.back(), integrated by `simulator` with `options` (its t_start,
/// t_end and breakpoints are set here: the noise's interval boundaries, also when the noise is
/// silent, so that a silent trial is bit for bit the noise-free integration). Failures are in the
/// result's status.
SimulationResult simulate_noisy_trial(Simulator& simulator, const Parameters& p, const Eigen::Vector3d& q0,
                                      const TorqueSeries& plan, const MotorNoise& noise, std::uint64_t seed,
                                      SimulatorOptions options);

}  // namespace wristlab
