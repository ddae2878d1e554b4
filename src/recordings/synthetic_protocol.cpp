#include "wristlab/recordings/synthetic_protocol.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "wristlab/common/error.hpp"
#include "wristlab/common/text.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab {
namespace {

Eigen::Matrix3d small_rotation(std::mt19937_64& rng, std::normal_distribution<double>& n, double sd) {
  const Eigen::Vector3d v(sd * n(rng), sd * n(rng), sd * n(rng));
  const double a = v.norm();
  if (a == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, v / a).toRotationMatrix();
}

}  // namespace

std::vector<StarTarget> star_targets() {
  std::vector<StarTarget> out;
  const char* pos[3] = {"P", "F", "U"};
  const char* neg[3] = {"S", "E", "R"};
  const char* dof[3] = {"PS", "FE", "RUD"};
  const Eigen::Vector3d joint_axis[3] = {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                         Eigen::Vector3d::UnitX()};
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        StarTarget t;
        t.signs = {a, b, c};
        Eigen::Vector3d axis = Eigen::Vector3d::Zero();
        for (int j = 0; j < 3; ++j) {
          const int s = t.signs[static_cast<std::size_t>(j)];
          if (s == 0) continue;
          t.name += s > 0 ? pos[j] : neg[j];
          if (!t.category.empty()) t.category.push_back('-');
          t.category.append(dof[j]);
          axis += s * joint_axis[j];
        }
        t.axis = axis.normalized();
        out.push_back(t);
      }
  return out;
}

Eigen::Vector3d target_posture(const StarTarget& t, double rotation) {
  return joint_angles(Eigen::AngleAxisd(rotation, t.axis).toRotationMatrix());
}

std::string ProtocolOptions::validate() const {
  auto bad = [](const std::string& k, double v, const std::string& rule) {
    return k + " = " + message_number(v) + ": must be " + rule;
  };
  if (!(sample_rate_hz > 0.0 && sample_rate_hz <= 10000.0))
    return bad("sample_rate_hz", sample_rate_hz, "in (0, 10000]");
  if (!(rotation_deg > 0.0 && rotation_deg < 90.0)) return bad("rotation_deg", rotation_deg, "in (0, 90)");
  if (repetitions < 1) return bad("repetitions", repetitions, ">= 1");
  if (!(comfortable_duration_s > 0.0 && comfortable_duration_s <= 10.0))
    return bad("comfortable_duration_s", comfortable_duration_s, "in (0, 10]");
  if (!(fast_duration_s > 0.0 && fast_duration_s <= 10.0))
    return bad("fast_duration_s", fast_duration_s, "in (0, 10]");
  if (!(duration_jitter >= 0.0 && duration_jitter <= 0.9))
    return bad("duration_jitter", duration_jitter, "in [0, 0.9]");
  if (!(still_s > 0.0 && still_s <= 10.0)) return bad("still_s", still_s, "in (0, 10]");
  if (!(still_jitter >= 0.0 && still_jitter <= 0.9)) return bad("still_jitter", still_jitter, "in [0, 0.9]");
  if (!(noise_deg >= 0.0 && noise_deg <= 5.0)) return bad("noise_deg", noise_deg, "in [0, 5]");
  return "";
}

SyntheticSession synthesize_session(const ProtocolOptions& o, const std::string& speed,
                                    double nominal_duration_s, std::uint64_t seed) {
  if (const std::string e = o.validate(); !e.empty()) throw InputError("protocol: " + e);
  if (!(nominal_duration_s > 0.0)) throw InputError("protocol: duration must be positive");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::vector<StarTarget> targets = star_targets();
  const double rotation = o.rotation_deg * kDeg;

  // The plan: per repetition a random order of the 26 targets, out and back.
  SyntheticSession s;
  s.speed = speed;
  double t = 0.0;
  std::vector<int> order(targets.size());
  for (int rep = 0; rep < o.repetitions; ++rep) {
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), rng);
    for (int target : order)
      for (bool outbound : {true, false}) {
        t += o.still_s * (1.0 + o.still_jitter * u(rng));
        const double d = nominal_duration_s * (1.0 + o.duration_jitter * u(rng));
        s.plan.push_back({t, d, target, outbound});
        t += d;
      }
  }
  t += o.still_s;

  // Sampling: still at neutral or at a target, or inside a movement.
  const double dt = 1.0 / o.sample_rate_hz;
  const auto n = static_cast<std::size_t>(std::floor(t / dt)) + 1;
  JointRecording& r = s.recording;
  r.source = "synthetic " + speed;
  r.time.resize(n);
  for (int j = 0; j < 3; ++j) {
    r.q[j].assign(n, 0.0);
    s.q_true[j].assign(n, 0.0);
  }
  std::vector<Eigen::Vector3d> posture(targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k) posture[k] = target_posture(targets[k], rotation);
  std::size_t m = 0;  // the current or next movement
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = static_cast<double>(i) * dt;
    r.time[i] = ti;
    while (m < s.plan.size() && ti >= s.plan[m].start_s + s.plan[m].duration_s) ++m;
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    if (m < s.plan.size() && ti >= s.plan[m].start_s) {
      // Inside movement m: the fraction of the way to the target.
      const PlannedMovement& pm = s.plan[m];
      const StarTarget& tg = targets[static_cast<std::size_t>(pm.target)];
      const double f = minimum_jerk_profile(ti - pm.start_s, pm.duration_s).s;
      const double frac = pm.outbound ? f : 1.0 - f;
      if (o.profile == MovementProfile::kFixedAxis)
        q = joint_angles(Eigen::AngleAxisd(rotation * frac, tg.axis).toRotationMatrix());
      else
        q = frac * posture[static_cast<std::size_t>(pm.target)];
    } else if (m > 0 && s.plan[m - 1].outbound) {
      q = posture[static_cast<std::size_t>(s.plan[m - 1].target)];  // holding at the target
    }
    for (int j = 0; j < 3; ++j) {
      s.q_true[j][i] = q[j];
      r.q[j][i] = q[j] + o.noise_deg * kDeg * normal(rng);
    }
  }
  return s;
}

OrientationRecording orientations_for_session(const SyntheticSession& s, const ProtocolOptions& o,
                                              std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sd = o.noise_deg * kDeg;
  // Arbitrary but fixed sensor mountings (the calibration removes them).
  const Eigen::Matrix3d forearm_mount =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d hand_mount =
      Eigen::AngleAxisd(-1.1, Eigen::Vector3d(-2, 1, 0.5).normalized()).toRotationMatrix();
  OrientationRecording out;
  out.source = s.recording.source;
  out.time = s.recording.time;
  const std::size_t n = out.time.size();
  out.forearm.resize(n);
  out.hand.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d q(s.q_true[0][i], s.q_true[1][i], s.q_true[2][i]);
    out.forearm[i] = forearm_mount * small_rotation(rng, normal, sd);
    out.hand[i] = hand_orientation(q) * hand_mount * small_rotation(rng, normal, sd);
  }
  return out;
}

}  // namespace wristlab
