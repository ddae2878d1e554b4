#include "wristlab/model/frequency_response.hpp"

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "wristlab/common/error.hpp"

namespace wristlab {

Eigen::Matrix3cd joint_receptance(const LinearizedModel& lin, double frequency_hz) {
  const double w = 2.0 * 3.14159265358979323846 * frequency_hz;
  const Eigen::Matrix3cd Z = (lin.K - w * w * lin.M).cast<std::complex<double>>() +
                             std::complex<double>(0.0, w) * lin.B.cast<std::complex<double>>();
  return Z.partialPivLu().inverse();
}

double peak_excursion(const Eigen::Vector3cd& z) {
  // |a cos t - b sin t|^2 with a = Re z, b = Im z peaks at the largest eigenvalue of the Gram
  // matrix [a.a a.b; a.b b.b].
  const Eigen::Vector3d a = z.real(), b = z.imag();
  const double aa = a.squaredNorm(), bb = b.squaredNorm(), ab = a.dot(b);
  const double mean = 0.5 * (aa + bb), half = 0.5 * (aa - bb);
  return std::sqrt(mean + std::sqrt(half * half + ab * ab));
}

std::vector<FrequencyResponsePoint> frequency_response(const LinearizedModel& lin,
                                                       const std::vector<double>& frequencies_hz) {
  std::vector<FrequencyResponsePoint> out;
  out.reserve(frequencies_hz.size());
  const Eigen::Matrix3cd P = lin.pointing.cast<std::complex<double>>();
  for (double f : frequencies_hz) {
    FrequencyResponsePoint r;
    r.frequency_hz = f;
    r.joint = joint_receptance(lin, f);
    const Eigen::Matrix3cd pointing = P * r.joint;
    for (int i = 0; i < 3; ++i) r.pointing[i] = peak_excursion(pointing.col(i));
    out.push_back(r);
  }
  return out;
}

std::vector<double> log_spaced_frequencies(double from_hz, double to_hz, int points) {
  if (!std::isfinite(from_hz) || !std::isfinite(to_hz) || !(from_hz > 0.0) || !(to_hz > from_hz))
    throw InputError("frequency range from " + std::to_string(from_hz) + " to " + std::to_string(to_hz) +
                     " Hz is empty or not positive (need 0 < from < to)");
  if (points < 2) throw InputError("a frequency range needs at least 2 points, not " + std::to_string(points));
  std::vector<double> f(static_cast<std::size_t>(points));
  const double ratio = std::log(to_hz / from_hz);
  for (int i = 0; i < points; ++i)
    f[static_cast<std::size_t>(i)] = from_hz * std::exp(ratio * i / (points - 1));
  f.back() = to_hz;
  return f;
}

}  // namespace wristlab
