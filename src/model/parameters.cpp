#include "wristlab/model/parameters.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

// Table 2-3 in one place: {name, male, female}. Off-diagonal entries are symmetric.
struct TableRow {
  const char* name;
  double male;
  double female;
};
constexpr TableRow kTable23[] = {
    {"m", 0.439, 0.346},          {"l", 0.0665, 0.0586},
    {"I_Hx", 0.00317, 0.00180},   {"I_Hy", 0.000501, 0.000241},
    {"I_Hz", 0.00276, 0.00164},   {"I_Ay", 0.00137, 0.000505},
    {"K_aa", 0.756, 0.827},       {"K_ab", 0.0175, 0.0809},
    {"K_ag", 0.291, 0.148},       {"K_bb", 0.992, 0.713},
    {"K_bg", -0.0991, -0.0780},   {"K_gg", 2.92, 2.24},
    {"B_aa", 0.0236, 0.0362},     {"B_ab", 0.000791, 0.00376},
    {"B_ag", 0.00831, 0.00643},   {"B_bb", 0.0300, 0.0300},
    {"B_bg", -0.00316, -0.00351}, {"B_gg", 0.0882, 0.0959},
};

Parameters from_table(double TableRow::*column) {
  Parameters p;
  for (const TableRow& row : kTable23) find_parameter_field(row.name)->set(p, row.*column);
  return p;
}

ParameterField scalar(const char* name, const char* unit, double Parameters::*member) {
  return {name, unit, [member](const Parameters& p) { return p.*member; },
          [member](Parameters& p, double v) { p.*member = v; }};
}

// A symmetric matrix entry (i, j): setting it writes (j, i) too. `of` returns the matrix of a
// Parameters, const or not (a generic lambda).
template <class MatrixOf>
ParameterField symmetric_entry(std::string name, const char* unit, MatrixOf of, int i, int j) {
  return {std::move(name), unit, [of, i, j](const Parameters& p) { return of(p)(i, j); },
          [of, i, j](Parameters& p, double v) {
            of(p)(i, j) = v;
            of(p)(j, i) = v;
          }};
}

// K_aa, K_ab, ..., B_gg of a pair of stiffness and damping matrices, with a name prefix.
template <class StiffnessOf, class DampingOf>
void add_impedance_fields(std::vector<ParameterField>& f, const std::string& prefix,
                          StiffnessOf stiffness, DampingOf damping) {
  const char* suffix[3][3] = {{"aa", "ab", "ag"}, {"ab", "bb", "bg"}, {"ag", "bg", "gg"}};
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      f.push_back(symmetric_entry(prefix + "K_" + suffix[i][j], "N m/rad", stiffness, i, j));
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      f.push_back(symmetric_entry(prefix + "B_" + suffix[i][j], "N m s/rad", damping, i, j));
}

std::vector<ParameterField> make_fields() {
  std::vector<ParameterField> f;
  f.push_back(scalar("m", "kg", &Parameters::m));
  f.push_back(scalar("l", "m", &Parameters::l));
  f.push_back(scalar("I_Hx", "kg m^2", &Parameters::I_Hx));
  f.push_back(scalar("I_Hy", "kg m^2", &Parameters::I_Hy));
  f.push_back(scalar("I_Hz", "kg m^2", &Parameters::I_Hz));
  f.push_back(scalar("I_Ay", "kg m^2", &Parameters::I_Ay));
  add_impedance_fields(f, "", [](auto& p) -> auto& { return p.K; },
                       [](auto& p) -> auto& { return p.B; });
  f.push_back(scalar("g", "m/s^2", &Parameters::g));
  return f;
}

// The array of a StiffnessLimits under `key`, found through its own declaration.
struct StiffnessLimitArray {
  std::string_view key;
  std::vector<double>* found = nullptr;
  void operator()(std::string_view k, std::vector<double>& member, Range, std::string_view, std::string_view) {
    if (k == key) found = &member;
  }
};
std::vector<double>& limit_array(StiffnessLimits& s, std::string_view key) {
  StiffnessLimitArray finder{key};
  s.fields(finder);
  return *finder.found;
}

// One field per entry of the five arrays of StiffnessLimits, from its declaration.
struct StiffnessLimitFieldCollector {
  std::vector<ParameterField>& out;
  void operator()(std::string_view key, std::vector<double>&, Range, std::string_view unit, std::string_view) {
    for (std::size_t j = 0; j < 3; ++j) {
      const std::string k(key);
      out.push_back({"stiffness_limits." + stiffness_limit_entry(k, static_cast<int>(j)), std::string(unit),
                     [k, j](const Parameters& p) {
                       StiffnessLimits s = p.stiffness_limits.value_or(StiffnessLimits());
                       return limit_array(s, k).at(j);
                     },
                     [k, j](Parameters& p, double v) {
                       if (!p.stiffness_limits) p.stiffness_limits.emplace();
                       limit_array(*p.stiffness_limits, k).at(j) = v;
                     }});
    }
  }
};

void add_stiffness_limit_fields(std::vector<ParameterField>& f) {
  StiffnessLimits probe;
  StiffnessLimitFieldCollector collect{f};
  probe.fields(collect);
}

std::vector<ParameterField> make_attachment_fields() {
  std::vector<ParameterField> f;
  f.push_back({"tool.mass_kg", "kg", [](const Parameters& p) { return p.tool.mass_kg; },
               [](Parameters& p, double v) { p.tool.mass_kg = v; }});
  const char* axis = "xyz";
  for (int i = 0; i < 3; ++i)
    f.push_back({std::string("tool.com_") + axis[i] + "_m", "m",
                 [i](const Parameters& p) { return p.tool.com_m[i]; },
                 [i](Parameters& p, double v) { p.tool.com_m[i] = v; }});
  const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  for (const auto& [i, j] : pairs)
    f.push_back(symmetric_entry(std::string("tool.I_") + axis[i] + axis[j], "kg m^2",
                                [](auto& p) -> auto& { return p.tool.inertia_kg_m2; }, i, j));
  add_impedance_fields(f, "orthosis.", [](auto& p) -> auto& { return p.orthosis.K; },
                       [](auto& p) -> auto& { return p.orthosis.B; });
  add_stiffness_limit_fields(f);
  return f;
}

std::string matrix_problem(const Eigen::Matrix3d& m, const std::string& label) {
  const double asym = (m - m.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-12 * (1.0 + m.cwiseAbs().maxCoeff())) {
    std::ostringstream os;
    os.precision(6);
    os << label << " must be symmetric (largest |" << label << "_ij - " << label
       << "_ji| = " << asym << ")";
    return os.str();
  }
  return {};
}

}  // namespace

const std::vector<ParameterField>& parameter_fields() {
  static const std::vector<ParameterField> fields = make_fields();
  return fields;
}

const std::vector<ParameterField>& attachment_fields() {
  static const std::vector<ParameterField> fields = make_attachment_fields();
  return fields;
}

const ParameterField* find_parameter_field(std::string_view name) {
  for (const auto* list : {&parameter_fields(), &attachment_fields()})
    for (const ParameterField& f : *list)
      if (f.name == name) return &f;
  return nullptr;
}

bool has_tool(const Parameters& p) {
  return p.tool.mass_kg != 0.0 || !p.tool.inertia_kg_m2.isZero(0.0);
}

bool has_orthosis(const Parameters& p) { return !p.orthosis.K.isZero(0.0) || !p.orthosis.B.isZero(0.0); }

bool has_stiffness_limits(const Parameters& p) { return p.stiffness_limits.has_value(); }

std::vector<const ParameterField*> fields_in_use(const Parameters& p) {
  std::vector<const ParameterField*> out;
  for (const ParameterField& f : parameter_fields()) out.push_back(&f);
  for (const ParameterField& f : attachment_fields()) {
    const bool in_use = f.name.starts_with("tool.")       ? has_tool(p)
                        : f.name.starts_with("orthosis.") ? has_orthosis(p)
                                                          : has_stiffness_limits(p);
    if (in_use) out.push_back(&f);
  }
  return out;
}

Eigen::Matrix3d joint_stiffness(const Parameters& p) { return p.K + p.orthosis.K; }
Eigen::Matrix3d joint_damping(const Parameters& p) { return p.B + p.orthosis.B; }

bool apply_parameter_override(Parameters& p, std::string_view key, double value) {
  const bool is_scale = key.size() > 6 && key.ends_with("_scale");
  const ParameterField* f = find_parameter_field(is_scale ? key.substr(0, key.size() - 6) : key);
  if (!f) return false;
  f->set(p, is_scale ? f->get(p) * value : value);
  return true;
}

Parameters male_parameters() { return from_table(&TableRow::male); }
Parameters female_parameters() { return from_table(&TableRow::female); }

Parameters mean_parameters() {
  const Parameters a = male_parameters(), b = female_parameters();
  Parameters p;
  for (const ParameterField& f : parameter_fields()) f.set(p, 0.5 * (f.get(a) + f.get(b)));
  return p;
}

std::vector<std::string> preset_names() { return {"male", "female", "mean"}; }

Parameters preset_parameters(std::string_view name) {
  if (name == "male") return male_parameters();
  if (name == "female") return female_parameters();
  if (name == "mean") return mean_parameters();
  throw InputError("unknown parameter preset '" + std::string(name) +
                   "' (valid: male, female, mean)");
}

std::string validate(const Parameters& p) {
  std::ostringstream os;
  os.precision(6);
  for (const ParameterField& f : parameter_fields()) {
    const double v = f.get(p);
    if (!std::isfinite(v)) {
      os << f.name << " = " << v << " is not a finite number";
      return os.str();
    }
  }
  for (const char* name : {"m", "l", "I_Hx", "I_Hy", "I_Hz", "I_Ay", "g"}) {
    const double v = find_parameter_field(name)->get(p);
    if (!(v > 0.0)) {
      os << name << " = " << v << " must be positive";
      return os.str();
    }
  }
  for (auto [mat, label] : {std::pair{&p.K, "K"}, std::pair{&p.B, "B"}})
    if (std::string problem = matrix_problem(*mat, label); !problem.empty()) return problem;
  // Eigenvalues of the symmetric part; the thresholds are relative to the matrix's size so that
  // rounding in a semi-definite B (e.g. all zeros) is not refused.
  const Eigen::Vector3d kev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(p.K).eigenvalues();
  if (!(kev.minCoeff() > 0.0)) {
    os << "K must be positive definite (smallest eigenvalue " << kev.minCoeff()
       << " N m/rad); check K_aa, K_ab, K_ag, K_bb, K_bg, K_gg";
    return os.str();
  }
  const Eigen::Vector3d bev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(p.B).eigenvalues();
  if (bev.minCoeff() < -1e-12 * (1.0 + p.B.cwiseAbs().maxCoeff())) {
    os << "B must be positive semi-definite (smallest eigenvalue " << bev.minCoeff()
       << " N m s/rad); check B_aa, B_ab, B_ag, B_bb, B_bg, B_gg";
    return os.str();
  }
  if (std::string problem = validate(p.tool); !problem.empty()) return problem;
  for (const ParameterField& f : attachment_fields())
    if (!std::isfinite(f.get(p))) {
      os << f.name << " = " << f.get(p) << " is not a finite number";
      return os.str();
    }
  for (auto [mat, label] : {std::pair{&p.orthosis.K, "orthosis.K"}, std::pair{&p.orthosis.B, "orthosis.B"}})
    if (std::string problem = matrix_problem(*mat, label); !problem.empty()) return problem;
  if (!p.orthosis.K.isZero(0.0)) {
    const double low = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(joint_stiffness(p)).eigenvalues().minCoeff();
    if (!(low > 0.0)) {
      os << "K + orthosis.K must be positive definite (smallest eigenvalue " << low
         << " N m/rad); check orthosis.K_aa, ..., orthosis.K_gg";
      return os.str();
    }
  }
  if (p.stiffness_limits)
    if (std::string problem = p.stiffness_limits->validate(); !problem.empty()) return problem;
  if (!p.orthosis.B.isZero(0.0)) {
    const Eigen::Matrix3d Bt = joint_damping(p);
    const double low = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Bt).eigenvalues().minCoeff();
    if (low < -1e-12 * (1.0 + Bt.cwiseAbs().maxCoeff())) {
      os << "B + orthosis.B must be positive semi-definite (smallest eigenvalue " << low
         << " N m s/rad); check orthosis.B_aa, ..., orthosis.B_gg";
      return os.str();
    }
  }
  return {};
}

std::string validate(const Tool& t) {
  std::ostringstream os;
  os.precision(6);
  if (!std::isfinite(t.mass_kg) || !t.com_m.allFinite() || !t.inertia_kg_m2.allFinite())
    return "tool: mass_kg, com_m and inertia_kg_m2 must be finite numbers";
  if (t.mass_kg < 0.0) {
    os << "tool.mass_kg = " << t.mass_kg << " must not be negative";
    return os.str();
  }
  if (std::string problem = matrix_problem(t.inertia_kg_m2, "tool.inertia_kg_m2"); !problem.empty())
    return problem;
  // Principal moments; the tolerance is rounding in the eigen-solution of a tensor of this size.
  const Eigen::Vector3d I =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(t.inertia_kg_m2).eigenvalues();  // ascending
  const double tol = 1e-12 * (1.0 + t.inertia_kg_m2.cwiseAbs().maxCoeff());
  if (I[0] < -tol) {
    os << "tool.inertia_kg_m2 must be positive semi-definite (smallest principal moment " << I[0]
       << " kg m^2)";
    return os.str();
  }
  if (I[0] + I[1] < I[2] - tol) {
    os << "tool.inertia_kg_m2 violates the triangle inequality of principal moments (" << I[0]
       << " + " << I[1] << " < " << I[2] << " kg m^2): no mass distribution has it";
    return os.str();
  }
  return {};
}

}  // namespace wristlab
