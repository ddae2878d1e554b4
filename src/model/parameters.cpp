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

ParameterField matrix_entry(const char* name, const char* unit, Eigen::Matrix3d Parameters::*member,
                            int i, int j) {
  return {name, unit, [member, i, j](const Parameters& p) { return (p.*member)(i, j); },
          [member, i, j](Parameters& p, double v) {
            (p.*member)(i, j) = v;
            (p.*member)(j, i) = v;
          }};
}

std::vector<ParameterField> make_fields() {
  std::vector<ParameterField> f;
  f.push_back(scalar("m", "kg", &Parameters::m));
  f.push_back(scalar("l", "m", &Parameters::l));
  f.push_back(scalar("I_Hx", "kg m^2", &Parameters::I_Hx));
  f.push_back(scalar("I_Hy", "kg m^2", &Parameters::I_Hy));
  f.push_back(scalar("I_Hz", "kg m^2", &Parameters::I_Hz));
  f.push_back(scalar("I_Ay", "kg m^2", &Parameters::I_Ay));
  const char* suffix[3][3] = {{"aa", "ab", "ag"}, {"ab", "bb", "bg"}, {"ag", "bg", "gg"}};
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      f.push_back(matrix_entry(("K_" + std::string(suffix[i][j])).c_str(), "N m/rad",
                               &Parameters::K, i, j));
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      f.push_back(matrix_entry(("B_" + std::string(suffix[i][j])).c_str(), "N m s/rad",
                               &Parameters::B, i, j));
  f.push_back(scalar("g", "m/s^2", &Parameters::g));
  return f;
}

}  // namespace

const std::vector<ParameterField>& parameter_fields() {
  static const std::vector<ParameterField> fields = make_fields();
  return fields;
}

const ParameterField* find_parameter_field(std::string_view name) {
  for (const ParameterField& f : parameter_fields())
    if (f.name == name) return &f;
  return nullptr;
}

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
  for (auto [mat, label] : {std::pair{&p.K, "K"}, std::pair{&p.B, "B"}}) {
    const double asym = (*mat - mat->transpose()).cwiseAbs().maxCoeff();
    if (asym > 1e-12 * (1.0 + mat->cwiseAbs().maxCoeff())) {
      os << label << " must be symmetric (largest |" << label << "_ij - " << label
         << "_ji| = " << asym << ")";
      return os.str();
    }
  }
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
  return {};
}

}  // namespace wristlab
