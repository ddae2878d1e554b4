#include "wristlab/study/sensitivity.hpp"

#include <cmath>
#include <limits>

#include "wristlab/common/error.hpp"

namespace wristlab {

double central_elasticity(double y0, double up, double down, double h) {
  if (y0 == 0.0 || !std::isfinite(y0) || !std::isfinite(up) || !std::isfinite(down))
    return std::numeric_limits<double>::quiet_NaN();
  return (up - down) / (y0 * 2.0 * h);
}

std::vector<ParameterElasticity> elasticities(const OutputFunction& f, const Parameters& base,
                                              const std::vector<std::string>& names,
                                              const ElasticityOptions& o) {
  if (!(o.relative_step > 0.0 && o.relative_step <= 0.5))
    throw InputError("elasticities: relative_step must be in (0, 0.5]");
  const std::vector<double> y0 = f(base);
  std::vector<ParameterElasticity> out;
  for (const std::string& name : names) {
    const ParameterField* field = find_parameter_field(name);
    if (!field) throw InputError("elasticities: unknown parameter '" + name + "'");
    auto at = [&](double factor) {
      Parameters p = base;
      field->set(p, field->get(base) * factor);
      if (const std::string e = validate(p); !e.empty())
        throw InputError("elasticities: perturbing " + name + " by a factor " + std::to_string(factor) +
                         " gives an invalid parameter set: " + e);
      return f(p);
    };
    const double h = o.relative_step;
    const std::vector<double> up = at(1.0 + h), down = at(1.0 - h);
    ParameterElasticity e{name, {}};
    for (std::size_t i = 0; i < y0.size(); ++i)
      e.values.push_back(central_elasticity(y0[i], up.at(i), down.at(i), h));
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace wristlab
