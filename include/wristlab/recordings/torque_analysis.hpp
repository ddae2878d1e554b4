#pragma once
/// \file recordings/torque_analysis.hpp
/// Torques of recorded movements (Sections 2.2.2-2.2.3): per movement the mean torque-vector
/// magnitude each element demands (Eq. 2-3), the interaction-to-main torque ratios (Eq. 2-4,
/// 2-5) and the errors of the three approximations of Section 2.3.3.
///
/// Elements: inertia = M(q) qddot + c(q, qdot) (the velocity products count as inertia),
/// damping = B qdot, stiffness = tau_K(q) (K q without stiffness limits), gravity = g(q). Main
/// torques keep the diagonal terms of M, B, K and the limit torques phi_j'(q_j) (each acts on
/// its own joint); interaction torques the off-diagonal terms, plus c in inertia; gravity is
/// left out of the ratios. Approximation 1 keeps tau_K; Approximations 2 and 3 are linear
/// about neutral by definition, K q and diag(K) q. Every magnitude is the Eq. 2-3 one, joint_torque_magnitude() with the
/// sin(beta) cross term of the non-orthogonal joint axes.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/recordings/joint_signals.hpp"

namespace wristlab {

/// Order of the elements in MovementTorques::M.
enum Element : int { kInertia = 0, kDamping = 1, kStiffness = 2, kGravity = 3 };
/// "inertia", "damping", "stiffness", "gravity".
const char* element_name(int element);

/// Order of the approximations in MovementTorques::error: no-velocity, linearized, decoupled.
constexpr int kApproximationCount = 3;
/// "no-velocity", "linearized", "decoupled".
const char* approximation_name(int index);

/// Error of one approximation over one movement, in % of the movement's peak full-torque
/// magnitude: mean (time average) and maximum of |M - M'| (Eq. 2-3 magnitude).
struct ApproximationError {
  double mean_pct = 0.0;
  double max_pct = 0.0;
};

/// Results for one movement.
struct MovementTorques {
  double start_s = 0.0;      ///< time of the segment's first sample [s]
  double duration_s = 0.0;   ///< last minus first sample time [s]
  double peak_speed = 0.0;   ///< Eq. 2-1 speed at the peak [rad/s]
  std::array<double, 4> M{};       ///< Eq. 2-3 mean magnitude per Element [N m]
  double R = 0.0;                  ///< Eq. 2-4, all elements but gravity (fraction)
  std::array<double, 3> R_element{};  ///< Eq. 2-5 for inertia, damping, stiffness (fraction)
  std::array<ApproximationError, kApproximationCount> error{};
  double peak_torque = 0.0;  ///< peak full-torque magnitude over the movement [N m]
  double mean_torque = 0.0;  ///< Eq. 2-3 mean magnitude of the full torque [N m]
};

/// Everything analyze_movement() needs at one sample (q, qdot, qddot) [N m], from one
/// evaluation of the trigonometry, the Eq. 2-29 Jacobian and the mass matrix for all four
/// models; the per-sample kernel of the analysis, equal to the separate calls named below.
struct SampleTorques {
  TorqueComponents full;         ///< inverse_dynamics(m, q, qd, qdd, kFull)
  Eigen::Vector3d main_inertia;  ///< diagonal of mass_matrix(m, q) times qddot
  /// inverse_dynamics(m, q, qd, qdd, a).total for a = no-velocity, linearized, decoupled
  std::array<Eigen::Vector3d, kApproximationCount> approximation_total;
  double sin_beta = 0.0;         ///< sin(q[1]), for the Eq. 2-3 magnitudes
};

/// The per-sample kernel (see SampleTorques), on a model built once.
SampleTorques sample_torques(const DynamicsModel& m, const Eigen::Vector3d& q,
                             const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd);

/// Analyses samples [segment.begin, segment.end) of processed signals with parameters p (its
/// DynamicsModel built once for the segment).
/// Time averages are trapezoidal integrals over the segment divided by its duration.
/// Requires a segment of at least 2 samples inside the signals (throws InputError otherwise).
MovementTorques analyze_movement(const Parameters& p, const ProcessedSignals& s,
                                 const MovementSegment& segment);

/// analyze_movement() for every segment.
std::vector<MovementTorques> analyze_movements(const Parameters& p, const ProcessedSignals& s,
                                               const std::vector<MovementSegment>& segments);

}  // namespace wristlab
