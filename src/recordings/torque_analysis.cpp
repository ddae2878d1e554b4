#include "wristlab/recordings/torque_analysis.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

Eigen::Vector3d diagonal_times(const Eigen::Matrix3d& A, const Eigen::Vector3d& x) {
  return A.diagonal().cwiseProduct(x);
}

// Trapezoidal time integral of samples f over times t.
struct Integrator {
  double sum = 0.0, prev = 0.0, prev_t = 0.0;
  bool first = true;
  void add(double t, double f) {
    if (!first) sum += 0.5 * (f + prev) * (t - prev_t);
    first = false;
    prev = f;
    prev_t = t;
  }
};

}  // namespace

const char* element_name(int e) {
  static const char* names[4] = {"inertia", "damping", "stiffness", "gravity"};
  return (e >= 0 && e < 4) ? names[e] : "?";
}

const char* approximation_name(int i) {
  static const char* names[kApproximationCount] = {"no-velocity", "linearized", "decoupled"};
  return (i >= 0 && i < kApproximationCount) ? names[i] : "?";
}

SampleTorques sample_torques(const DynamicsModel& m, const Eigen::Vector3d& q,
                             const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd) {
  SampleTorques out;
  out.sin_beta = std::sin(q[1]);
  const StateDynamics d = full_dynamics(m, q, qd, qdd);
  const Eigen::Matrix3d& M = d.mass_matrix;
  const TorqueComponents& f = out.full = d.torques;
  out.main_inertia = diagonal_times(M, qdd);

  // Approximation 1 differs from the full model by c alone (same M, B, K, g).
  out.approximation_total[0] = f.total - f.velocity_product;
  // Approximation 2 (Eq. 2-6): linearised M, g and stiffness (K q), the full B.
  const Eigen::Vector3d linear_stiffness =
      m.limits.active ? stiffness_torque(m, q, Approximation::kLinearized) : f.stiffness;
  out.approximation_total[1] = mass_matrix(m, q, Approximation::kLinearized) * qdd + f.damping +
                               linear_stiffness + gravity_torque(m, q, Approximation::kLinearized);
  // Approximation 3 (Eq. 2-7): diagonal M, B, K and constant g.
  out.approximation_total[2] =
      diagonal_times(mass_matrix(m, q, Approximation::kDecoupled), qdd) +
      diagonal_times(m.damping, qd) + diagonal_times(m.stiffness, q) +
      gravity_torque(m, q, Approximation::kDecoupled);
  return out;
}

MovementTorques analyze_movement(const Parameters& p, const ProcessedSignals& s,
                                 const MovementSegment& seg) {
  if (seg.end > s.size() || seg.begin + 2 > seg.end || seg.peak < seg.begin || seg.peak >= seg.end)
    throw InputError("torque analysis: segment [" + std::to_string(seg.begin) + ", " +
                     std::to_string(seg.end) + ") is not a movement inside the recording");
  const DynamicsModel model(p);  // once per movement, shared by its samples
  MovementTorques out;
  out.start_s = s.time[seg.begin];
  out.duration_s = s.time[seg.end - 1] - s.time[seg.begin];
  out.peak_speed = s.speed[seg.peak];

  std::array<Integrator, 4> element;
  Integrator total, main_all, inter_all;
  std::array<Integrator, 3> main_el, inter_el;
  std::array<Integrator, kApproximationCount> err;
  std::array<double, kApproximationCount> err_max{};
  double peak = 0.0;
  for (std::size_t i = seg.begin; i < seg.end; ++i) {
    const double t = s.time[i];
    const Eigen::Vector3d q(s.q[0][i], s.q[1][i], s.q[2][i]);
    const Eigen::Vector3d qd(s.qd[0][i], s.qd[1][i], s.qd[2][i]);
    const Eigen::Vector3d qdd(s.qdd[0][i], s.qdd[1][i], s.qdd[2][i]);
    const SampleTorques st = sample_torques(model, q, qd, qdd);
    const TorqueComponents& full = st.full;
    // joint_torque_magnitude() (Eq. 2-3) with sin(beta) evaluated once per sample.
    const double sin_beta = st.sin_beta;
    auto mag = [sin_beta](const Eigen::Vector3d& v) {
      return std::sqrt(std::max(0.0, v.squaredNorm() + 2.0 * v[0] * v[2] * sin_beta));
    };

    // Per element (Eq. 2-3); the velocity products belong to inertia.
    const Eigen::Vector3d inertia = full.acceleration + full.velocity_product;
    element[kInertia].add(t, mag(inertia));
    element[kDamping].add(t, mag(full.damping));
    element[kStiffness].add(t, mag(full.stiffness));
    element[kGravity].add(t, mag(full.gravity));
    const double m_total = mag(full.total);
    total.add(t, m_total);
    peak = std::max(peak, m_total);

    // Main (diagonal) and interaction (off-diagonal, plus c) torques, Eq. 2-4 and 2-5.
    const Eigen::Vector3d& main_i = st.main_inertia;
    const Eigen::Vector3d main_d = diagonal_times(model.damping, qd);
    Eigen::Vector3d main_k = diagonal_times(model.stiffness, q);
    // The limit torques phi_j'(q_j), each on its own joint, are main torques.
    if (model.limits.active) main_k += full.stiffness - model.stiffness * q;
    const Eigen::Vector3d inter_i = inertia - main_i;
    const Eigen::Vector3d inter_d = full.damping - main_d;
    const Eigen::Vector3d inter_k = full.stiffness - main_k;
    main_el[0].add(t, mag(main_i));
    main_el[1].add(t, mag(main_d));
    main_el[2].add(t, mag(main_k));
    inter_el[0].add(t, mag(inter_i));
    inter_el[1].add(t, mag(inter_d));
    inter_el[2].add(t, mag(inter_k));
    main_all.add(t, mag(main_i + main_d + main_k));
    inter_all.add(t, mag(inter_i + inter_d + inter_k));

    // Approximations 1-3: |M - M'| at this instant.
    for (std::size_t a = 0; a < static_cast<std::size_t>(kApproximationCount); ++a) {
      const double e = mag(full.total - st.approximation_total[a]);
      err[a].add(t, e);
      err_max[a] = std::max(err_max[a], e);
    }
  }
  const double T = out.duration_s;
  for (int e = 0; e < 4; ++e) out.M[static_cast<std::size_t>(e)] = element[static_cast<std::size_t>(e)].sum / T;
  out.mean_torque = total.sum / T;
  out.peak_torque = peak;
  auto ratio = [](double num, double den) { return den > 0.0 ? num / den : 0.0; };
  out.R = ratio(inter_all.sum, main_all.sum);
  for (std::size_t e = 0; e < 3; ++e) out.R_element[e] = ratio(inter_el[e].sum, main_el[e].sum);
  for (std::size_t a = 0; a < static_cast<std::size_t>(kApproximationCount); ++a) {
    out.error[a].mean_pct = ratio(100.0 * err[a].sum / T, peak);
    out.error[a].max_pct = ratio(100.0 * err_max[a], peak);
  }
  return out;
}

std::vector<MovementTorques> analyze_movements(const Parameters& p, const ProcessedSignals& s,
                                               const std::vector<MovementSegment>& segments) {
  std::vector<MovementTorques> out;
  out.reserve(segments.size());
  for (const MovementSegment& seg : segments) out.push_back(analyze_movement(p, s, seg));
  return out;
}

}  // namespace wristlab
