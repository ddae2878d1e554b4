#pragma once
/// \file recordings/synthetic_protocol.hpp
/// A synthetic stand-in for the first experiment of Section 2.2.1 (no recordings ship with the
/// project): 26 star targets, each a rotation of the hand frame by rotation_deg about one fixed
/// axis from neutral; outbound and inbound movements with still periods between them; a
/// "comfortable" and an "as fast as possible" session; repetitions; sampling at 300 Hz; seeded
/// Gaussian sensor noise.
///
/// Targets: the axis of target (a, b, c), a, b, c in {-1, 0, +1} not all 0, is
/// n = normalise(a e_y + b e_z + c e_x) in the stationary frame, because at neutral the PS, FE
/// and RUD joint axes are y, z and x (hand_orientation = Ry(alpha) Rz(beta) Rx(gamma), so
/// +alpha, +beta, +gamma turn positively about +y, +z, +x: pronation, flexion, ulnar
/// deviation). The target posture is joint_angles(Rot(n, rotation)).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "wristlab/recordings/recording.hpp"

#include "wristlab/common/options.hpp"

namespace wristlab {

/// One of the 26 star targets.
struct StarTarget {
  std::array<int, 3> signs{};   ///< (PS, FE, RUD) in {-1, 0, +1}
  std::string name;             ///< letters of the directions: P/S, F/E, U/R, e.g. "PEU"
  std::string category;         ///< "PS", "FE", "RUD", "PS-FE", "PS-RUD", "FE-RUD", "PS-FE-RUD"
  Eigen::Vector3d axis;         ///< unit rotation axis in the stationary frame
};
/// The 26 targets in a fixed order (PS sign slowest, RUD fastest).
std::vector<StarTarget> star_targets();
/// Target posture for a target rotated by `rotation` [rad] about its axis [rad].
Eigen::Vector3d target_posture(const StarTarget& t, double rotation);

/// Path shape of one movement.
enum class MovementProfile {
  kFixedAxis,   ///< minimum jerk in the rotation angle about the target's fixed axis
  kJointSpace,  ///< minimum jerk in each joint angle (straight line in joint space)
};
constexpr std::array<Spelling<MovementProfile>, 2> option_spellings(MovementProfile) {
  return {{{MovementProfile::kFixedAxis, "fixed_axis", "minimum jerk in the rotation angle about the target's axis"},
           {MovementProfile::kJointSpace, "joint_space", "minimum jerk in each joint angle"}}};
}

/// Protocol settings; defaults are the ones configs/chapter2-torques.toml uses.
struct ProtocolOptions {
  double sample_rate_hz = 300.0;         ///< Section 2.2.1: about 300 Hz, (0, 10000]
  double rotation_deg = 15.0;            ///< Section 2.2.1: 15 deg about the common axis, (0, 90)
  int repetitions = 10;                  ///< movements to each target per session, >= 1
  double comfortable_duration_s = 0.7;   ///< nominal minimum-jerk duration, "comfortable" [s]
  double fast_duration_s = 0.22;         ///< nominal duration, "as fast as possible" [s]
  double duration_jitter = 0.2;          ///< each duration is scaled by U(1-j, 1+j), [0, 0.9]
  double still_s = 0.6;                  ///< still period before every movement [s], > 0
  double still_jitter = 0.25;            ///< still periods scaled by U(1-j, 1+j), [0, 0.9]
  double noise_deg = 0.02;               ///< SD of white noise on each angle (or sensor axis)
                                         ///< [deg], >= 0 (tracker resolution 0.1 deg)
  std::uint64_t seed = 1;                ///< random seed (order, durations, noise)
  MovementProfile profile = MovementProfile::kFixedAxis;

  template <class Fields>
  void fields(Fields& f) {
    f("sample_rate_hz", sample_rate_hz, Range{1e-6, 10000.0}, "Hz", "tracker sample rate (Section 2.2.1: about 300 Hz)");
    f("rotation_deg", rotation_deg, Range{1e-6, 89.999}, "deg", "rotation about the target's axis (Section 2.2.1: 15 deg)");
    f("repetitions", repetitions, Range{1, 1000}, "", "movements to each target per session");
    f("comfortable_duration_s", comfortable_duration_s, Range{1e-3, 10.0}, "s", "nominal minimum-jerk duration at comfortable speed");
    f("fast_duration_s", fast_duration_s, Range{1e-3, 10.0}, "s", "nominal duration \"as fast as possible\"");
    f("duration_jitter", duration_jitter, Range{0.0, 0.9}, "", "each duration is scaled by U(1-j, 1+j)");
    f("still_s", still_s, Range{1e-3, 10.0}, "s", "still period before every movement");
    f("still_jitter", still_jitter, Range{0.0, 0.9}, "", "still periods scaled by U(1-j, 1+j)");
    f("noise_deg", noise_deg, Range{0.0, 5.0}, "deg", "SD of white noise on each angle (tracker resolution 0.1 deg)");
    f("seed", seed, Range{0, 4611686018427387904.0}, "", "random seed of the order, durations and noise");
    f("profile", profile, "path shape of each movement");
  }
  /// Empty when valid, else names the option, its value and the rule.
  std::string validate() const;
};

/// One movement as planned (the ground truth of a synthetic recording).
struct PlannedMovement {
  double start_s = 0.0;     ///< onset [s]
  double duration_s = 0.0;  ///< nominal minimum-jerk duration [s]
  int target = 0;           ///< index into star_targets()
  bool outbound = true;     ///< neutral -> target (true) or back (false)
};

/// A synthetic session of one subject at one speed.
struct SyntheticSession {
  std::string speed;                    ///< "comfortable" or "fast"
  JointRecording recording;             ///< noisy joint angles [rad]
  std::array<std::vector<double>, 3> q_true;  ///< the same without noise [rad]
  std::vector<PlannedMovement> plan;    ///< in time order
};

/// Generates one session: for each repetition, the 26 targets in a random order, each as still
/// period, outbound movement, still period, inbound movement; a final still period.
/// `nominal_duration_s` is the session's speed; `seed` varies per subject and session.
/// Throws InputError for invalid options.
SyntheticSession synthesize_session(const ProtocolOptions& options, const std::string& speed,
                                    double nominal_duration_s, std::uint64_t seed);

/// The session as a two-sensor orientation recording: forearm sensor still at a fixed
/// mounting, hand sensor at the noise-free hand orientation times a fixed mounting, each with
/// noise of options.noise_deg per axis (seeded); the first still period is the calibration.
OrientationRecording orientations_for_session(const SyntheticSession& s,
                                              const ProtocolOptions& options, std::uint64_t seed);

}  // namespace wristlab
