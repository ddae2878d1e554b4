#include "wristlab/model/tremor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/linearization.hpp"

namespace wristlab {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// A uniform number in [0, 1) from the engine's bits, the same on every standard library
// (std::uniform_real_distribution is not specified bit for bit).
double unit_uniform(std::mt19937_64& gen) { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }

}  // namespace

std::string validate(const TremorInput& in) {
  std::ostringstream os;
  if (!in.amplitude_nm.allFinite() || (in.amplitude_nm.array() < 0.0).any())
    return "tremor amplitude must be finite and not negative (N m per joint)";
  if (in.amplitude_nm.isZero(0.0)) return "tremor amplitude is zero at every joint";
  if (in.band()) {
    if (!std::isfinite(in.band_low_hz) || !std::isfinite(in.band_high_hz) || !(in.band_low_hz > 0.0))
      return "tremor band must be finite with 0 < low < high (Hz)";
    if (in.components < 1) return "tremor band needs at least 1 component";
  } else if (in.band_low_hz != 0.0 || in.band_high_hz != 0.0) {
    os << "tremor band [" << in.band_low_hz << ", " << in.band_high_hz << "] Hz is empty (need low < high)";
    return os.str();
  } else if (!std::isfinite(in.frequency_hz) || !(in.frequency_hz > 0.0)) {
    os << "tremor frequency " << in.frequency_hz << " Hz must be positive";
    return os.str();
  }
  return {};
}

TremorTorque::TremorTorque(const TremorInput& in) {
  if (const std::string problem = validate(in); !problem.empty()) throw InputError(problem);
  for (int j = 0; j < 3; ++j) {
    if (in.amplitude_nm[j] == 0.0) continue;
    if (!in.band()) {
      components_.push_back({j, in.amplitude_nm[j], kTwoPi * in.frequency_hz, 0.0});
      continue;
    }
    // Equal amplitudes a with sum of a^2 / 2 = A^2 / 2: the band's RMS equals the sinusoid's.
    std::mt19937_64 gen(in.seed + 7919ull * static_cast<unsigned long long>(j));
    const int n = in.components;
    const double a = in.amplitude_nm[j] / std::sqrt(static_cast<double>(n));
    for (int k = 0; k < n; ++k) {
      const double f = n == 1 ? 0.5 * (in.band_low_hz + in.band_high_hz)
                              : in.band_low_hz + (in.band_high_hz - in.band_low_hz) * k / (n - 1);
      components_.push_back({j, a, kTwoPi * f, kTwoPi * unit_uniform(gen)});
    }
  }
}

Eigen::Vector3d TremorTorque::operator()(double t) const {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (const Component& c : components_) u[c.joint] += c.amplitude * std::sin(c.omega * t + c.phase);
  return u;
}

TremorAmplitude tremor_amplitude(const SimulationResult& r, const Eigen::Vector3d& q0, double from_s) {
  TremorAmplitude a;
  const Eigen::Vector3d p0 = pointing_direction(q0);
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  double pointing_sq = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] < from_s) continue;
    const Eigen::Vector3d x = r.q[i] - q0;
    a.joint_peak = a.joint_peak.cwiseMax(x.cwiseAbs());
    sum_sq += x.cwiseProduct(x);
    const double angle = angle_between(pointing_direction(r.q[i]), p0);
    a.pointing_peak = std::max(a.pointing_peak, angle);
    pointing_sq += angle * angle;
    ++n;
  }
  if (n == 0) throw InputError("tremor: no samples after the transient");
  a.joint_rms = (sum_sq / static_cast<double>(n)).cwiseSqrt();
  a.pointing_rms = std::sqrt(pointing_sq / static_cast<double>(n));
  return a;
}

double excursion_growth(const SimulationResult& r, const Eigen::Vector3d& q0, double from_s) {
  if (r.t.empty()) throw InputError("tremor: no samples");
  const double middle = 0.5 * (std::max(from_s, r.t.front()) + r.t.back());
  double first = 0.0, second = 0.0;  // sums of |q - q0|^2
  std::size_t n_first = 0, n_second = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] < from_s) continue;
    const double x2 = (r.q[i] - q0).squaredNorm();
    if (r.t[i] < middle) {
      first += x2;
      ++n_first;
    } else {
      second += x2;
      ++n_second;
    }
  }
  if (n_first == 0 || n_second == 0) throw InputError("tremor: too few samples to compare the window's halves");
  if (first == 0.0) return second == 0.0 ? 1.0 : std::numeric_limits<double>::infinity();
  return std::sqrt((second / static_cast<double>(n_second)) / (first / static_cast<double>(n_first)));
}

double excursion_offset(const SimulationResult& r, const Eigen::Vector3d& q0, double from_s) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= from_s) {
      sum += r.q[i];
      ++n;
    }
  if (n == 0) throw InputError("tremor: no samples after the transient");
  const Eigen::Vector3d mean = sum / static_cast<double>(n);
  double spread = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= from_s) spread += (r.q[i] - mean).squaredNorm();
  const double rms = std::sqrt(spread / static_cast<double>(n)), offset = (mean - q0).norm();
  if (rms == 0.0) return offset == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return offset / rms;
}

std::string steady_state_problem(const TremorSimulation& s) {
  char buf[300];
  if (s.growth > kSteadyStateGrowthLimit) {
    std::snprintf(buf, sizeof buf,
                  "the excursion keeps growing: its RMS over the second half of the measured window is %.3g times "
                  "that over the first (the limit is %g)",
                  s.growth, kSteadyStateGrowthLimit);
    return buf;
  }
  if (s.offset > kSteadyStateOffsetLimit) {
    std::snprintf(buf, sizeof buf,
                  "the response has drifted from the rest: its mean over the measured window lies %.3g times the RMS "
                  "of its oscillation away from the rest posture (the limit is %g)",
                  s.offset, kSteadyStateOffsetLimit);
    return buf;
  }
  return {};
}

TremorSimulation simulate_tremor(const Parameters& p, const Eigen::Vector3d& q0,
                                 const TremorInput& in, double duration_s, double transient_s,
                                 double output_dt) {
  if (const std::string problem = validate_rest_posture(q0); !problem.empty()) throw InputError(problem);
  if (!std::isfinite(duration_s) || !(duration_s > 0.0))
    throw InputError("tremor duration must be positive (s)");
  if (!std::isfinite(transient_s) || transient_s < 0.0)
    throw InputError("tremor transient must not be negative (s)");
  const TremorTorque tremor(in);
  const Eigen::Vector3d hold = static_torque(DynamicsModel(p), q0);
  const double f_max = in.band() ? in.band_high_hz : in.frequency_hz;
  SimulatorOptions o;
  o.t_end = transient_s + duration_s;
  // 50 samples a period: a sampled peak is then within 1 - cos(pi / 50) = 0.2 % of the true one.
  o.output_dt = output_dt > 0.0 ? output_dt : 1.0 / (50.0 * f_max);
  o.max_step = 0.25 / f_max;  // the integrator must not step over a cycle of the input
  TremorSimulation s;
  s.transient_s = transient_s;
  s.simulation = simulate(p, q0, Eigen::Vector3d::Zero(),
                          [&](double t, const Eigen::Vector3d&, const Eigen::Vector3d&) {
                            return Eigen::Vector3d(hold + tremor(t));
                          },
                          o);
  if (!s.simulation.ok()) throw NumericalError("tremor simulation failed: " + s.simulation.message);
  s.steady = tremor_amplitude(s.simulation, q0, transient_s);
  // Each half of the window must hold enough of the response for the halves to be alike: one
  // period of a sinusoid (its RMS over n periods and a fraction is within 1 / (2 pi n) of the
  // true one, its mean within 1 / (pi n) of the amplitude); ten periods of a band's lowest
  // frequency, since a band's RMS varies from one short stretch to the next (over 100 seeds at
  // 4-12 Hz the growth reached 2.6 with halves of two cycles, at most 1.51 with ten).
  const double min_half_s = in.band() ? 10.0 / in.band_low_hz : 1.0 / in.frequency_hz;
  const bool judged = 0.5 * duration_s >= min_half_s;
  constexpr double kNotJudged = std::numeric_limits<double>::quiet_NaN();
  s.growth = judged ? excursion_growth(s.simulation, q0, transient_s) : kNotJudged;
  s.offset = judged ? excursion_offset(s.simulation, q0, transient_s) : kNotJudged;
  s.steady_state = steady_state_problem(s).empty();
  return s;
}

}  // namespace wristlab
