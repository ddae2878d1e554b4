#include "wristlab/model/motor_noise.hpp"

#include <algorithm>
#include <cmath>

#include "wristlab/numerics/random.hpp"

namespace wristlab {


std::string MotorNoise::validate() const {
  if (sigma_nm.size() != 1 && sigma_nm.size() != 3)
    return "sigma_nm: " + std::to_string(sigma_nm.size()) + " values; give one (all joints) or three (alpha, beta, gamma)";
  if (!(noise_dt_s > 0.0)) return "noise_dt_s must be > 0";
  return "";
}

bool MotorNoise::silent() const {
  return c_sdn == 0.0 && std::all_of(sigma_nm.begin(), sigma_nm.end(), [](double s) { return s == 0.0; });
}

HeldNoise::HeldNoise(const MotorNoise& noise, double duration, std::uint64_t seed) : noise_(noise) {
  const std::size_t intervals = static_cast<std::size_t>(std::max(1.0, std::ceil(duration / noise.noise_dt_s)));
  eta_.resize(intervals);
  xi_.resize(intervals);
  RandomStream rng(seed);
  for (std::size_t k = 0; k < intervals; ++k)
    for (int j = 0; j < 3; ++j) {
      eta_[k][j] = rng.normal();
      xi_[k][j] = rng.normal();
    }
}

Eigen::Vector3d HeldNoise::apply(double t, const Eigen::Vector3d& tau) const {
  const double k = std::floor(t / noise_.noise_dt_s);
  const std::size_t i = k <= 0.0 ? 0 : std::min(static_cast<std::size_t>(k), eta_.size() - 1);
  Eigen::Vector3d out = tau;
  for (int j = 0; j < 3; ++j) out[j] += noise_.c_sdn * std::abs(tau[j]) * eta_[i][j] + noise_.sigma(j) * xi_[i][j];
  return out;
}

std::vector<double> noise_breakpoints(double noise_dt, double duration) {
  std::vector<double> b;
  for (long k = 1;; ++k) {
    const double t = static_cast<double>(k) * noise_dt;
    if (!(t < duration * (1.0 - 1e-12))) break;
    b.push_back(t);
  }
  return b;
}

SimulationResult simulate_noisy_trial(Simulator& simulator, const Parameters& p, const Eigen::Vector3d& q0,
                                      const TorqueSeries& plan, const MotorNoise& noise, std::uint64_t seed,
                                      SimulatorOptions options) {
  const double duration = plan.t.back();
  options.t_start = 0.0;
  options.t_end = duration;
  options.breakpoints = noise_breakpoints(noise.noise_dt_s, duration);
  // The noise is applied also when it is silent (adding exact zeros): the test that a silent trial
  // is the noise-free integration bit for bit checks this path.
  const HeldNoise held(noise, duration, seed);
  const TorqueLaw law = [&plan, &held](double t, const Eigen::Vector3d&, const Eigen::Vector3d&) {
    return held.apply(t, plan.at(t));
  };
  return simulator.run(p, q0, Eigen::Vector3d::Zero(), law, options);
}

}  // namespace wristlab
