#include "wristlab/variability/ucm.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "wristlab/common/error.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/random.hpp"

namespace wristlab {

Eigen::Matrix<double, 2, 3> screen_jacobian(const Eigen::Vector3d& q) {
  // (x_s, y_s) = (-p_x, p_z): rows of the pointing Jacobian, the first negated.
  const Eigen::Matrix3d P = pointing_jacobian(q);
  Eigen::Matrix<double, 2, 3> J;
  J.row(0) = -P.row(0);
  J.row(1) = P.row(2);
  return J;
}

Eigen::Vector3d null_direction(const Eigen::Matrix<double, 2, 3>& J) {
  const Eigen::Vector3d n = Eigen::Vector3d(J.row(0)).cross(Eigen::Vector3d(J.row(1)));
  const double norm = n.norm();
  if (!(norm > 0.0)) throw NumericalError("UCM: the task Jacobian has rank below 2; no one-dimensional null space");
  return n / norm;
}

UcmValues ucm_values(const UcmSums& s) {
  UcmValues v;
  if (!(s.dof > 0.0)) return v;
  v.v_ucm = s.ss_ucm / s.dof;
  v.v_ort = s.ss_ort / (2.0 * s.dof);
  v.v_tot = s.ss_tot / (3.0 * s.dof);
  if (!(v.v_tot > 0.0)) return v;  // all trials coincide: dV and dVz NaN
  v.dv = (v.v_ucm - v.v_ort) / v.v_tot;
  // 0.5 ln((dV + 1.5) / (3 - dV)) = 0.5 ln(V_UCM / (2 V_ORT)): +-inf at the bounds, never NaN.
  v.dvz = 0.5 * std::log(v.v_ucm / (2.0 * v.v_ort));
  return v;
}

namespace {

// The mean as the first posture plus the mean offset from it: exact for coincident postures
// (whose deviations are then exactly 0, not rounding), and more accurate for small spreads.
Eigen::Vector3d mean_of(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : x) offset += v - x.front();
  return x.front() + offset / static_cast<double>(x.size());
}

}  // namespace

UcmSums ucm_sums(const std::vector<Eigen::Vector3d>& postures, const Eigen::Vector3d& e, int ddof) {
  UcmSums s;
  s.dof = static_cast<double>(postures.size()) - ddof;
  if (postures.empty()) return s;
  const Eigen::Vector3d m = mean_of(postures);
  for (const Eigen::Vector3d& q : postures) {
    const Eigen::Vector3d d = q - m;
    const double along = e.dot(d);
    s.ss_ucm += along * along;
    s.ss_ort += (d - along * e).squaredNorm();
    s.ss_tot += d.squaredNorm();
  }
  return s;
}

UcmSums ucm_sums(const std::vector<Eigen::Vector3d>& postures, int ddof) {
  return ucm_sums(postures, null_direction(screen_jacobian(mean_of(postures))), ddof);
}

UcmSums operator+(const UcmSums& a, const UcmSums& b) {
  return {a.ss_ucm + b.ss_ucm, a.ss_ort + b.ss_ort, a.ss_tot + b.ss_tot, a.dof + b.dof};
}

namespace {

// The percentile interval of `values` (NaNs dropped) at `confidence`.
ConfidenceInterval percentile_ci(std::vector<double> values, double confidence) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return std::isnan(x); }), values.end());
  ConfidenceInterval ci;
  if (values.empty()) return ci;
  std::sort(values.begin(), values.end());
  const auto at = [&](double p) {
    const double pos = p * static_cast<double>(values.size() - 1);
    const std::size_t k = static_cast<std::size_t>(std::floor(pos));
    const double frac = pos - static_cast<double>(k);
    return k + 1 < values.size() ? values[k] + frac * (values[k + 1] - values[k]) : values[k];
  };
  ci.low = at(0.5 * (1.0 - confidence));
  ci.high = at(1.0 - 0.5 * (1.0 - confidence));
  return ci;
}

// One bootstrap resample of `finals` with the stream.
std::vector<Eigen::Vector3d> resample(const std::vector<Eigen::Vector3d>& finals, RandomStream& rng) {
  std::vector<Eigen::Vector3d> out(finals.size());
  for (Eigen::Vector3d& v : out) v = finals[rng.below(finals.size())];
  return out;
}

}  // namespace

ConfidenceInterval bootstrap_dv(const std::vector<Eigen::Vector3d>& finals, const UcmOptions& o,
                                std::uint64_t stream) {
  if (o.bootstrap <= 0 || finals.size() < 2) return {};
  RandomStream rng(derive_seed(o.seed, stream));
  std::vector<double> dv(static_cast<std::size_t>(o.bootstrap));
  for (double& x : dv) x = ucm_values(ucm_sums(resample(finals, rng), o.ddof)).dv;
  return percentile_ci(std::move(dv), o.confidence);
}

TargetUcm analyse_ucm(const NormalisedTrials& trials, const UcmOptions& o, std::uint64_t stream) {
  if (trials.size() < 2)
    throw InputError("UCM analysis: " + std::to_string(trials.size()) + " trial(s); at least 2 are needed");
  const std::size_t T = trials[0].size();
  if (T < 2) throw InputError("UCM analysis: trials need at least 2 samples of normalised time");
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (trials[i].size() != T)
      throw InputError("UCM analysis: trial " + std::to_string(i) + " has " + std::to_string(trials[i].size()) +
                       " samples, trial 0 has " + std::to_string(T));
    for (std::size_t k = 0; k < T; ++k)
      if (!trials[i][k].allFinite())
        throw InputError("UCM analysis: trial " + std::to_string(i) + ", sample " + std::to_string(k) +
                         " is not finite");
  }
  TargetUcm r;
  r.trials = static_cast<int>(trials.size());
  r.time.resize(T);
  r.series.resize(T);
  std::vector<Eigen::Vector3d> at(trials.size());
  for (std::size_t k = 0; k < T; ++k) {
    r.time[k] = static_cast<double>(k) / static_cast<double>(T - 1);
    for (std::size_t i = 0; i < trials.size(); ++i) at[i] = trials[i][k];
    r.series[k] = ucm_sums(at, o.ddof);
  }
  r.end = r.series.back();
  for (std::size_t i = 0; i < trials.size(); ++i) at[i] = trials[i].back();
  r.dv_end_ci = bootstrap_dv(at, o, stream);
  return r;
}

PooledUcm pool_ucm(const std::vector<TargetUcm>& targets,
                   const std::vector<std::vector<Eigen::Vector3d>>& finals, const UcmOptions& o) {
  PooledUcm p;
  if (targets.empty()) return p;
  p.time = targets[0].time;
  p.series.assign(p.time.size(), UcmSums{});
  for (const TargetUcm& t : targets) {
    if (t.series.size() != p.series.size())
      throw InputError("UCM pooling: targets on different grids of normalised time");
    for (std::size_t k = 0; k < p.series.size(); ++k) p.series[k] = p.series[k] + t.series[k];
    p.end = p.end + t.end;
  }
  // Bootstrap of the pooled dV at the end: every target's trials resampled within the target.
  if (o.bootstrap > 0 && !finals.empty()) {
    std::vector<RandomStream> rngs;
    rngs.reserve(finals.size());
    for (std::size_t k = 0; k < finals.size(); ++k) rngs.emplace_back(derive_seed(o.seed, 1000003ull + k));
    std::vector<double> dv(static_cast<std::size_t>(o.bootstrap));
    for (double& x : dv) {
      UcmSums s;
      for (std::size_t k = 0; k < finals.size(); ++k)
        if (finals[k].size() >= 2) s = s + ucm_sums(resample(finals[k], rngs[k]), o.ddof);
      x = ucm_values(s).dv;
    }
    p.dv_end_ci = percentile_ci(std::move(dv), o.confidence);
  }
  return p;
}

}  // namespace wristlab
