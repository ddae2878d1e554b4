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

/// A response whose RMS excursion grows by more than this factor from the first to the second
/// half of the measured window is not a steady state (docs/tremor.md#an-unstable-rest): a
/// periodic steady state repeats its RMS in each half (to the sampling and the fraction of a
/// period a half holds), a band's varies it (measured over 100 seeds at 4-12 Hz: 0.64 to 1.51 in
/// a 5 s window, whose halves hold ten cycles of the lowest frequency), a hand falling away
/// from an unstable rest grows without bound.
inline constexpr double kSteadyStateGrowthLimit = 2.0;
/// A response whose mean lies farther from the rest posture than the RMS of its oscillation
/// about that mean has drifted away from the rest (a hand that fell to another posture during
/// the transient): not a steady state about q0. An oscillation about q0 has a mean offset of
/// second order in its amplitude, and a window of n periods moves a sinusoid's mean by at most
/// 1 / (pi n) of its amplitude (docs/tremor.md#an-unstable-rest).
inline constexpr double kSteadyStateOffsetLimit = 1.0;

/// A tremor simulation: the samples and the steady-state excursion after the transient.
struct TremorSimulation {
  SimulationResult simulation;
  TremorAmplitude steady;  ///< the excursion over the measured window (a steady state only if steady_state)
  double transient_s = 0.0;
  /// excursion_growth() over the measured window; NaN when the window is too short to tell:
  /// each half must hold a period of a sinusoid, or ten periods of a band's lowest frequency.
  double growth = 0.0;
  double offset = 0.0;  ///< excursion_offset() over the measured window; NaN when growth is
  /// False when the excursion keeps growing (growth > kSteadyStateGrowthLimit) or has drifted
  /// from the rest (offset > kSteadyStateOffsetLimit).
  bool steady_state = true;
};

/// "" for a steady state, else why the simulation's response is not one, with the numbers.
std::string steady_state_problem(const TremorSimulation& s);

/// Simulates the model at rest at q0 (validate_rest_posture()) under static_torque(q0) plus the
/// tremor torque for transient_s + duration_s, measuring the excursion over the last
/// duration_s. output_dt defaults to a fiftieth of the shortest driven period.
TremorSimulation simulate_tremor(const Parameters& p, const Eigen::Vector3d& q0,
                                 const TremorInput& in, double duration_s, double transient_s,
                                 double output_dt = 0.0);

/// The excursion of samples at times >= from_s about q0.
TremorAmplitude tremor_amplitude(const SimulationResult& r, const Eigen::Vector3d& q0, double from_s);

/// How much the excursion grows over the samples at times >= from_s: the RMS of |q - q0| over
/// the second half of that window divided by its RMS over the first half (+inf when the first
/// half does not move at all and the second does).
double excursion_growth(const SimulationResult& r, const Eigen::Vector3d& q0, double from_s);

/// How far the samples at times >= from_s have drifted from q0: |mean(q) - q0| over the RMS of
/// |q - mean(q)| (+inf for a response that does not oscillate but is not at q0; 0 at q0).
double excursion_offset(const SimulationResult& r, const Eigen::Vector3d& q0, double from_s);

}  // namespace wristlab
