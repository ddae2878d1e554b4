#include "wristlab/study/parameter_fit.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

std::string termination(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stop value reached";
    case nlopt::FTOL_REACHED: return "misfit tolerance reached";
    case nlopt::XTOL_REACHED: return "parameter tolerance reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation limit reached";
    case nlopt::MAXTIME_REACHED: return "time limit reached";
    default: return "failed";
  }
}

}  // namespace

Parameters apply_fitted(const Parameters& base, const std::vector<FittedParameter>& fitted,
                        const std::vector<double>& values) {
  Parameters p = base;
  for (std::size_t i = 0; i < fitted.size(); ++i)
    if (!apply_parameter_override(p, fitted[i].key, values.at(i)))
      throw InputError("fit: unknown parameter '" + fitted[i].key + "'");
  if (const std::string e = validate(p); !e.empty()) throw InputError("fit: invalid parameter set: " + e);
  return p;
}

ParameterFitResult fit_parameters(const MisfitFunction& misfit, const Parameters& base,
                                  const std::vector<FittedParameter>& fitted,
                                  const ParameterFitOptions& o) {
  if (fitted.empty()) throw InputError("fit: no parameters to fit");
  if (!(o.relative_tolerance > 0 && o.relative_tolerance <= 0.1) || o.max_evaluations < 1 ||
      o.profile_points < 3 || !(o.profile_relative_halfwidth > 0))
    throw InputError("fit: invalid options (relative_tolerance in (0, 0.1], max_evaluations >= 1, "
                     "profile_points >= 3, profile_relative_halfwidth > 0)");
  const std::size_t n = fitted.size();
  std::vector<double> x(n), lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    const FittedParameter& f = fitted[i];
    if (!(f.lower < f.upper) || f.initial < f.lower || f.initial > f.upper)
      throw InputError("fit: '" + f.key + "' needs lower < upper and a start between them");
    x[i] = f.initial;
    lo[i] = f.lower;
    hi[i] = f.upper;
  }
  ParameterFitResult r;
  auto evaluate = [&](const std::vector<double>& v) {
    const double m = misfit(apply_fitted(base, fitted, v));
    return std::isfinite(m) ? m : std::numeric_limits<double>::max();
  };
  r.initial_misfit = evaluate(x);

  // BOBYQA needs at least two variables; for one, Subplex (LN_SBPLX) handles bounds and n = 1.
  nlopt::opt opt(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX, static_cast<unsigned>(n));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_xtol_rel(o.relative_tolerance);
  opt.set_maxeval(o.max_evaluations);
  struct Data {
    decltype(evaluate)* f;
    int count;
  } data{&evaluate, 0};
  opt.set_min_objective(
      [](const std::vector<double>& v, std::vector<double>&, void* d) {
        auto* dd = static_cast<Data*>(d);
        ++dd->count;
        return (*dd->f)(v);
      },
      &data);
  double best = r.initial_misfit;
  try {
    const nlopt::result res = opt.optimize(x, best);
    r.converged = res > 0 && res != nlopt::MAXEVAL_REACHED;
    r.message = termination(res);
  } catch (const std::exception& e) {
    r.message = std::string("NLopt stopped: ") + e.what();
  }
  r.best = x;
  r.misfit = best;
  r.evaluations = data.count;
  r.parameters = apply_fitted(base, fitted, x);

  for (std::size_t i = 0; i < n; ++i) {
    MisfitProfile prof{fitted[i].key, {}, {}};
    // best * (1 +- halfwidth), ordered (a negative best, e.g. K_bg, flips the two ends).
    const double half = std::abs(x[i]) * o.profile_relative_halfwidth;
    const double a = std::max(lo[i], x[i] - half);
    const double b = std::min(hi[i], x[i] + half);
    for (int k = 0; k < o.profile_points; ++k) {
      std::vector<double> v = x;
      v[i] = a + (b - a) * k / (o.profile_points - 1);
      prof.values.push_back(v[i]);
      prof.misfit.push_back(evaluate(v));
    }
    r.profiles.push_back(std::move(prof));
  }
  return r;
}

}  // namespace wristlab
