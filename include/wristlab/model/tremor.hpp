#pragma once
/// \file model/tremor.hpp
/// Tremor in the time domain: the full nonlinear model held at a rest posture and driven by an
/// oscillating torque at chosen joints, a sinusoid or a band-limited (seeded) signal, and the
/// steady-state excursion of each joint and of the pointing direction (docs/tremor.md).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wristlab/model/parameters.hpp"
#include "wristlab/model/simulator.hpp"

namespace wristlab {

/// The tremor torque added to the holding torque.
struct TremorInput {
  /// Per joint (alpha, beta, gamma): the sinusoid's amplitude, or for a band the amplitude of
  /// the sinusoid with the same RMS (RMS = amplitude / sqrt 2) [N m]; 0 leaves a joint undriven.
  Eigen::Vector3d amplitude_nm = Eigen::Vector3d::Zero();
  double frequency_hz = 6.0;  ///< the sinusoid's frequency (when no band is given) [Hz]
  double band_low_hz = 0.0;   ///< a band [low, high] when high > low: the sum of `components`
  double band_high_hz = 0.0;  ///< sinusoids evenly spaced in it, random phases [Hz]
  int components = 64;        ///< sinusoids in a band
  unsigned long long seed = 1;  ///< the phases' seed; each joint draws its own
  bool band() const { return band_high_hz > band_low_hz; }
};

/// "" when valid, else the option and the rule it breaks.
std::string validate(const TremorInput& in);

/// The tremor torque as a function of time, deterministic for a seed on every platform.
class TremorTorque {
 public:
  explicit TremorTorque(const TremorInput& in);  ///< throws InputError if invalid
  Eigen::Vector3d operator()(double t) const;    ///< [N m]

 private:
  struct Component {
    int joint;
    double amplitude, omega, phase;
  };
  std::vector<Component> components_;
};

/// Steady-state excursion from the rest posture.
struct TremorAmplitude {
  Eigen::Vector3d joint_peak = Eigen::Vector3d::Zero();  ///< max |q_i - q0_i| [rad]
  Eigen::Vector3d joint_rms = Eigen::Vector3d::Zero();   ///< RMS of q_i - q0_i [rad]
  double pointing_peak = 0.0;  ///< max angle between p(q) and p(q0) [rad]
  double pointing_rms = 0.0;   ///< RMS of that angle [rad]
};

/// A tremor simulation: the samples and the steady-state excursion after the transient.
struct TremorSimulation {
  SimulationResult simulation;
  TremorAmplitude steady;
  double transient_s = 0.0;
};

/// Simulates the model at rest at q0 (validate_rest_posture()) under static_torque(q0) plus the
/// tremor torque for transient_s + duration_s, measuring the excursion over the last
/// duration_s. output_dt defaults to a fiftieth of the shortest driven period.
TremorSimulation simulate_tremor(const Parameters& p, const Eigen::Vector3d& q0,
                                 const TremorInput& in, double duration_s, double transient_s,
                                 double output_dt = 0.0);

/// The excursion of samples at times >= from_s about q0.
TremorAmplitude tremor_amplitude(const SimulationResult& r, const Eigen::Vector3d& q0, double from_s);

}  // namespace wristlab
