#pragma once
/// \file model/distal_body.hpp
/// The body the wrist moves: the hand of Table 2-3 and, when one is held, a tool (Parameters::
/// tool), as one rigid body about the wrist centre in hand axes. The hand alone has its centre
/// of mass on the pointing axis at (0, -l, 0) and the diagonal inertia (I_Hx, I_Hy, I_Hz).

#include <Eigen/Core>

#include "wristlab/model/parameters.hpp"

namespace wristlab {

/// Mass, first moment and inertia of hand plus tool.
struct DistalBody {
  double mass = 0.0;                                     ///< [kg]
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();  ///< mass x centre of mass [kg m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();     ///< about the wrist centre [kg m^2]
};

/// The tool's inertia about the wrist centre, by the parallel-axis theorem:
/// I_t + m_t (|c|^2 1 - c c^T) [kg m^2].
Eigen::Matrix3d tool_inertia_about_wrist(const Tool& t);

/// Hand plus tool (the hand alone when there is no tool).
DistalBody distal_body(const Parameters& p);

/// The parameters with the tool folded into the Table 2-3 hand: m' = m + m_t, l' = -h_y / m'
/// (h the first moment), I_Hx', I_Hy', I_Hz' the diagonal of the combined inertia; no tool.
/// Exact when the tool's centre of mass lies on the pointing axis and its principal axes are
/// the hand's; otherwise it drops the off-axis first moment and the products of inertia. The
/// approximations of Section 2.3.3 use it.
Parameters lumped_hand(const Parameters& p);

}  // namespace wristlab
