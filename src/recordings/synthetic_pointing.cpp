/// \file recordings/synthetic_pointing.cpp
/// The synthetic pointing experiment; see synthetic_pointing.hpp.

#include "wristlab/recordings/synthetic_pointing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab {
namespace {

constexpr double kPi = std::numbers::pi;

// One planned piece of a session: a minimum-jerk movement from q0 to q1 starting at t0.
struct Piece {
  double t0 = 0.0, duration = 0.0;
  Eigen::Vector3d q0, q1;
};

std::string radius_label(double r) {
  std::ostringstream s;
  s << r << "deg";
  return s.str();
}

}  // namespace

std::string SyntheticPointingOptions::validate() const {
  std::ostringstream s;
  if (!(sample_rate_hz > 0.0 && sample_rate_hz <= 10000.0))
    s << "sample_rate_hz = " << sample_rate_hz << " must be in (0, 10000]";
  else if (target_count < 3 || target_count > 360)
    s << "target_count = " << target_count << " must be in [3, 360]";
  else if (radii_deg.empty() || radii_deg.size() != repetitions.size())
    s << "radii_deg (" << radii_deg.size() << " values) and repetitions (" << repetitions.size()
      << " values) must be non-empty and of the same length";
  else if (std::any_of(radii_deg.begin(), radii_deg.end(), [](double r) { return !(r > 0.0 && r <= 45.0); }))
    s << "radii_deg: every radius must be in (0, 45]";
  else if (std::any_of(repetitions.begin(), repetitions.end(), [](int n) { return n < 1 || n > 1000; }))
    s << "repetitions: every count must be in [1, 1000]";
  else if (!(comfortable_duration_s > 0.0 && comfortable_duration_s <= 10.0))
    s << "comfortable_duration_s = " << comfortable_duration_s << " must be in (0, 10]";
  else if (!(fast_duration_s > 0.0 && fast_duration_s <= 10.0))
    s << "fast_duration_s = " << fast_duration_s << " must be in (0, 10]";
  else if (!(duration_jitter >= 0.0 && duration_jitter <= 0.9))
    s << "duration_jitter = " << duration_jitter << " must be in [0, 0.9]";
  else if (!(still_s > 0.0 && still_s <= 10.0))
    s << "still_s = " << still_s << " must be in (0, 10]";
  else if (!(still_jitter >= 0.0 && still_jitter <= 0.9))
    s << "still_jitter = " << still_jitter << " must be in [0, 0.9]";
  else if (!(ps_variability_deg >= 0.0 && ps_variability_deg <= 30.0))
    s << "ps_variability_deg = " << ps_variability_deg << " must be in [0, 30]";
  else if (!(endpoint_scatter_deg >= 0.0 && endpoint_scatter_deg <= 5.0))
    s << "endpoint_scatter_deg = " << endpoint_scatter_deg << " must be in [0, 5]";
  else if (!(drift_start_sd_deg >= 0.0 && drift_start_sd_deg <= 45.0))
    s << "drift_start_sd_deg = " << drift_start_sd_deg << " must be in [0, 45]";
  else if (!(drift_sd_deg >= 0.0 && drift_sd_deg <= 45.0))
    s << "drift_sd_deg = " << drift_sd_deg << " must be in [0, 45]";
  else if (!(drift_wobble_deg >= 0.0 && drift_wobble_deg <= 45.0))
    s << "drift_wobble_deg = " << drift_wobble_deg << " must be in [0, 45]";
  else if (!(drift_period_s > 0.0 && drift_period_s <= 1e5))
    s << "drift_period_s = " << drift_period_s << " must be in (0, 1e5]";
  else if (!(noise_deg >= 0.0 && noise_deg <= 5.0))
    s << "noise_deg = " << noise_deg << " must be in [0, 5]";
  else if (prediction_points < 8 || prediction_points > 3600)
    s << "prediction_points = " << prediction_points << " must be in [8, 3600]";
  return s.str();
}

double PredictedCurve::operator()(double theta) const {
  const std::size_t n = delta_ps.size();
  const double x = wrap_to_two_pi(theta) / (2.0 * kPi) * static_cast<double>(n);
  const std::size_t i = std::min(static_cast<std::size_t>(x), n - 1);
  const double f = x - static_cast<double>(i);
  return (1.0 - f) * delta_ps[i] + f * delta_ps[(i + 1) % n];
}

std::vector<PredictedCurve> predict_curves(const Hypothesis& hypothesis, const Parameters& p,
                                           const SyntheticPointingOptions& o) {
  if (const std::string e = o.validate(); !e.empty()) throw InputError("synthetic pointing: " + e);
  std::vector<PredictedCurve> out;
  for (double radius : o.radii_deg) {
    PredictedCurve c;
    c.radius_deg = radius;
    std::vector<double> theta, y;
    for (int k = 0; k < o.prediction_points; ++k) {
      const double angle = 360.0 * k / o.prediction_points;
      const Prediction pred = hypothesis.predict(p, make_target(angle, radius));
      if (pred.status == PredictionStatus::kFailed) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "prediction failed at target %.3g deg, radius %.3g deg: ", angle, radius);
        throw NumericalError(buf + pred.reason);
      }
      c.delta_ps.push_back(pred.delta_ps);
      theta.push_back(angle * kDeg);
      y.push_back(pred.delta_ps / kDeg);
    }
    c.fit = fit_sine(theta, y);
    out.push_back(std::move(c));
  }
  return out;
}

std::uint64_t synthetic_subject_seed(std::uint64_t seed, std::size_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (static_cast<std::uint64_t>(index) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::vector<PointingTarget> pointing_task_targets(int count, double radius_deg) {
  std::vector<PointingTarget> out;
  for (int k = 0; k < count; ++k) {
    char label[16];
    std::snprintf(label, sizeof label, "T%02d", k);
    out.push_back({label, make_target(360.0 * k / count, radius_deg)});
  }
  return out;
}

std::vector<SyntheticPointingSession> synthesize_pointing_subject(
    const std::vector<PredictedCurve>& curves, const SyntheticPointingOptions& o, std::uint64_t seed) {
  if (const std::string e = o.validate(); !e.empty()) throw InputError("synthetic pointing: " + e);
  if (curves.size() != o.radii_deg.size())
    throw InputError("synthetic pointing: one predicted curve per radius is needed");
  std::vector<SyntheticPointingSession> out;
  for (std::size_t ri = 0; ri < o.radii_deg.size(); ++ri) {
    for (int speed = 0; speed < 2; ++speed) {
      const std::size_t index = 2 * ri + static_cast<std::size_t>(speed);
      std::mt19937_64 rng(synthetic_subject_seed(seed, index));
      std::normal_distribution<double> normal(0.0, 1.0);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      const auto jitter = [&](double j) { return 1.0 - j + 2.0 * j * unit(rng); };

      SyntheticPointingSession s;
      s.radius_deg = o.radii_deg[ri];
      s.session.speed = speed == 0 ? "comfortable" : "fast";
      s.session.label = radius_label(s.radius_deg) + "-" + s.session.speed;
      s.session.recording.source = s.session.label;
      s.session.targets = pointing_task_targets(o.target_count, s.radius_deg);
      const double nominal = speed == 0 ? o.comfortable_duration_s : o.fast_duration_s;
      const int moves = o.target_count * o.repetitions[ri];

      // The session's slow PS drift alpha_0(t).
      const double d0 = o.drift_start_sd_deg * kDeg * normal(rng);
      const double d1 = d0 + o.drift_sd_deg * kDeg * normal(rng);
      const double psi = 2.0 * kPi * unit(rng);
      const double span = 2.0 * moves * (nominal + o.still_s);  // expected length [s]
      const auto drift = [&](double t) {
        return d0 + (d1 - d0) * std::min(t / span, 1.0) +
               o.drift_wobble_deg * kDeg * std::sin(2.0 * kPi * t / o.drift_period_s + psi);
      };

      // Plan: per repetition the targets in a random order; still, outbound, still, inbound.
      // The recording starts with the calibration pose held at neutral (recording.hpp), then
      // PS turns to the session's initial drift at the centre.
      std::vector<Piece> pieces;
      double t = o.still_s;
      Eigen::Vector3d q(drift(t + nominal), 0.0, 0.0);
      pieces.push_back({t, nominal, Eigen::Vector3d::Zero(), q});
      t += nominal;
      std::vector<std::size_t> order(static_cast<std::size_t>(o.target_count));
      for (int rep = 0; rep < o.repetitions[ri]; ++rep) {
        for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
        std::shuffle(order.begin(), order.end(), rng);
        for (std::size_t k : order) {
          const Target& target = s.session.targets[k].target;
          t += o.still_s * jitter(o.still_jitter);
          SyntheticPointingTruth tr;
          tr.target = k;
          tr.start_s = t;
          tr.duration_s = nominal * jitter(o.duration_jitter);
          tr.drift = q[0];
          tr.intrinsic_angle = wrap_to_two_pi(target.angle_deg * kDeg + q[0]);
          tr.predicted_delta_ps = curves[ri](tr.intrinsic_angle);
          tr.delta_ps = tr.predicted_delta_ps + o.ps_variability_deg * kDeg * normal(rng);
          const Eigen::Vector2d scatter(normal(rng), normal(rng));
          const Eigen::Vector2d xy = target.screen + o.endpoint_scatter_deg * kDeg * scatter;
          const auto end = posture_for_screen_point(q[0] + tr.delta_ps, xy);
          if (!end) throw NumericalError("synthetic pointing: no posture reaches target " +
                                         s.session.targets[k].label + " with the drawn PS");
          pieces.push_back({t, tr.duration_s, q, *end});
          s.session.trials.push_back({k, t, t + tr.duration_s});
          s.truth.push_back(tr);
          t += tr.duration_s;
          q = *end;
          // Inbound: back to the centre, PS at the drift of the next onset.
          t += o.still_s * jitter(o.still_jitter);
          const double back = nominal * jitter(o.duration_jitter);
          const Eigen::Vector3d home(drift(t + back), 0.0, 0.0);
          pieces.push_back({t, back, q, home});
          t += back;
          q = home;
        }
      }
      t += o.still_s;

      // Sampling and sensor noise.
      const std::size_t n = static_cast<std::size_t>(std::floor(t * o.sample_rate_hz)) + 1;
      JointRecording& rec = s.session.recording;
      rec.time.resize(n);
      for (int c = 0; c < 3; ++c) rec.q[c].resize(n), s.q_true[c].resize(n);
      std::size_t piece = 0;
      const double sd = o.noise_deg * kDeg;
      Eigen::Vector3d qs = pieces.front().q0;
      for (std::size_t i = 0; i < n; ++i) {
        const double ti = static_cast<double>(i) / o.sample_rate_hz;
        while (piece < pieces.size() && ti >= pieces[piece].t0 + pieces[piece].duration) {
          qs = pieces[piece].q1;
          ++piece;
        }
        if (piece < pieces.size() && ti >= pieces[piece].t0) {
          const Piece& p = pieces[piece];
          const double sp = minimum_jerk_profile(ti - p.t0, p.duration).s;
          qs = p.q0 + sp * (p.q1 - p.q0);
        }
        rec.time[i] = ti;
        for (int c = 0; c < 3; ++c) {
          s.q_true[c][i] = qs[c];
          rec.q[c][i] = qs[c] + sd * normal(rng);
        }
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace wristlab
