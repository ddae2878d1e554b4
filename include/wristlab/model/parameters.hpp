#pragma once
/// \file model/parameters.hpp
/// Model parameters of the 3-DOF wrist and forearm model (Table 2-3 of the thesis), presets and
/// validation. Joint order everywhere is (alpha, beta, gamma) = (PS, FE, RUD).

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wristlab/model/stiffness_limits.hpp"

namespace wristlab {

/// A rigid body held fixed in the hand (a tool, a handle, a weight), in hand axes (x normal to
/// the palm, y along the hand, which points along -y; z towards the thumb) with the origin at
/// the wrist centre. A tool held 10 cm out along the fingers has com_m = (0, -0.10, 0).
/// mass_kg = 0 with zero inertia is no tool (the default).
struct Tool {
  double mass_kg = 0.0;                               ///< [kg]
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();    ///< centre of mass, hand axes [m]
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();  ///< about its own centre of mass [kg m^2]
};

/// An orthosis (brace, splint, exoskeleton) as a passive impedance added to the joint's:
/// K + K_o and B + B_o act wherever K and B do. Zero by default.
struct Orthosis {
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();  ///< stiffness, symmetric [N m/rad]
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  ///< damping, symmetric [N m s/rad]
};

/// Every parameter of the model, in SI units. Inertias are about the wrist joint centre
/// (Eq. 2-45..2-48: I_Hx = I_hx + m l^2, I_Hy = I_hy, I_Hz = I_hz + m l^2) in the hand frame.
struct Parameters {
  double m = 0.0;     ///< hand mass [kg]
  double l = 0.0;     ///< wrist centre to hand centre of mass [m]
  double I_Hx = 0.0;  ///< hand inertia about the hand x axis through the wrist centre [kg m^2]
  double I_Hy = 0.0;  ///< hand inertia about the hand y (long) axis [kg m^2]
  double I_Hz = 0.0;  ///< hand inertia about the hand z axis through the wrist centre [kg m^2]
  double I_Ay = 0.0;  ///< forearm inertia about its long (PS) axis [kg m^2]
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();  ///< joint stiffness, symmetric [N m/rad]
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  ///< joint damping, symmetric [N m s/rad]
  double g = 9.81;    ///< gravitational acceleration [m/s^2]; not in Table 2-3, standard value
  Tool tool;          ///< a hand-held tool (none by default)
  Orthosis orthosis;  ///< an orthosis (none by default)
  /// The large-angle stiffness (model/stiffness_limits.hpp); absent: the thesis's linear K q.
  std::optional<StiffnessLimits> stiffness_limits;
};

/// True when the hand holds a tool (non-zero mass or inertia).
bool has_tool(const Parameters& p);
/// True when an orthosis is worn (non-zero K_o or B_o).
bool has_orthosis(const Parameters& p);

/// True when the stiffness is the large-angle one (a [stiffness_limits] table).
bool has_stiffness_limits(const Parameters& p);

/// The joint stiffness at neutral, K + K_o [N m/rad] (with stiffness limits, the stiffness at
/// a posture q adds diag(phi_j''(q_j)): model/dynamics.hpp's stiffness_matrix()).
Eigen::Matrix3d joint_stiffness(const Parameters& p);
/// The joint damping the motion meets, B + B_o [N m s/rad].
Eigen::Matrix3d joint_damping(const Parameters& p);

/// Table 2-3, male column.
Parameters male_parameters();
/// Table 2-3, female column.
Parameters female_parameters();
/// Average of the male and female columns, as Chapter 3 uses ("non gender-specific").
Parameters mean_parameters();
/// Preset by name: "male", "female" or "mean". Throws InputError naming the valid names.
Parameters preset_parameters(std::string_view name);
/// Names accepted by preset_parameters().
std::vector<std::string> preset_names();

/// One named scalar parameter (Table 2-3 spelling: m, l, I_Hx, ..., K_aa, K_ab, ..., B_gg, g).
/// Off-diagonal K and B entries write both symmetric elements. Used for loading, dumping,
/// sensitivity studies and docs, so that the list of parameters is written once.
struct ParameterField {
  std::string name;  ///< key in configs, e.g. "K_aa"
  std::string unit;  ///< e.g. "N m/rad"
  std::function<double(const Parameters&)> get;
  std::function<void(Parameters&, double)> set;
};
/// All scalar parameters in Table 2-3 order, then g.
const std::vector<ParameterField>& parameter_fields();
/// The tool's and the orthosis's scalars: tool.mass_kg, tool.com_x_m, tool.com_y_m,
/// tool.com_z_m, tool.I_xx, tool.I_yy, tool.I_zz, tool.I_xy, tool.I_xz, tool.I_yz (about the
/// tool's centre of mass), orthosis.K_aa, ..., orthosis.B_gg; then the entries of the stiffness
/// limits, stiffness_limits.theta_minus_alpha_deg, ..., stiffness_limits.width_gamma_deg
/// (stiffness_limit_entry(); reading one of a set without limits gives its default, setting
/// one turns the limits on with the defaults for the rest). Apart from parameter_fields()
/// because they are absent by default (no tool, no orthosis, the linear stiffness).
const std::vector<ParameterField>& attachment_fields();
/// The fields that describe p: parameter_fields(), then the tool's attachment fields when it
/// holds a tool, the orthosis's when it has one and the stiffness limits' when it has them (what
/// outputs list).
std::vector<const ParameterField*> fields_in_use(const Parameters& p);
/// Field by name in either list, or nullptr.
const ParameterField* find_parameter_field(std::string_view name);

/// Sets a parameter by config key: a field name ("K_aa": the value) or a field name with
/// "_scale" ("K_aa_scale": multiplies the current value). Returns false for an unknown key.
bool apply_parameter_override(Parameters& p, std::string_view key, double value);

/// Checks the physical rules: positive m, l, inertias and g; symmetric K and B; K positive
/// definite; B positive semi-definite; all values finite; the tool (validate(Tool)) and the
/// orthosis (symmetric, K + K_o positive definite, B + B_o positive semi-definite); the
/// stiffness limits (StiffnessLimits::validate()). Returns an
/// empty string when valid, otherwise a message naming the parameter, its value and the rule.
std::string validate(const Parameters& p);

/// The tool alone: finite values, mass >= 0, inertia symmetric and positive semi-definite with
/// principal moments obeying the triangle inequality (I1 + I2 >= I3, a real mass distribution).
std::string validate(const Tool& t);

}  // namespace wristlab
