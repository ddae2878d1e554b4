#include "wristlab/model/subject_sampling.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/numerics/random.hpp"

namespace wristlab {
namespace {

// The draws come from numerics/random.hpp's streams (raw-output uniforms, Box-Muller normals), so
// the sample is identical across standard libraries.
double draw(const ParameterDraw& d, RandomStream& g) {
  switch (d.kind) {
    case ParameterDraw::Kind::kNormal: return d.a + d.b * g.normal();
    case ParameterDraw::Kind::kLognormal: return d.a * std::exp(d.b * g.normal());
    case ParameterDraw::Kind::kUniform: return d.a + (d.b - d.a) * g.uniform();
  }
  return d.a;
}

}  // namespace

std::string validate(const MonteCarloDesign& d) {
  std::ostringstream os;
  if (d.samples < 1 || d.samples > 1000000) os << "samples = " << d.samples << " must be in [1, 1000000]";
  else if (d.max_redraws < 0) os << "max_redraws must be >= 0";
  for (const ParameterDraw& p : d.draws) {
    if (!os.str().empty()) break;
    Parameters probe = mean_parameters();
    if (!apply_parameter_override(probe, p.key, 1.0)) os << "unknown parameter '" << p.key << "'";
    else if (!std::isfinite(p.a) || !std::isfinite(p.b)) os << p.key << ": distribution values must be finite";
    else if (p.kind == ParameterDraw::Kind::kNormal && !(p.b >= 0)) os << p.key << ": sd must be >= 0";
    else if (p.kind == ParameterDraw::Kind::kLognormal && !(p.a > 0 && p.b >= 0))
      os << p.key << ": lognormal needs median > 0 and log-sd >= 0";
    else if (p.kind == ParameterDraw::Kind::kUniform && !(p.b >= p.a)) os << p.key << ": uniform needs low <= high";
  }
  return os.str();
}

Parameters sample_subject(const Parameters& base, const MonteCarloDesign& d, std::size_t k) {
  RandomStream gen(derive_seed(d.seed, static_cast<std::uint64_t>(k)));
  const Parameters male = male_parameters(), female = female_parameters();
  std::string last_problem;
  for (int attempt = 0; attempt <= d.max_redraws; ++attempt) {
    Parameters p = base;
    if (d.between_presets) {
      const double u = gen.uniform();
      for (const ParameterField& f : parameter_fields())
        if (f.name != "g") f.set(p, f.get(male) + u * (f.get(female) - f.get(male)));
    }
    for (const ParameterDraw& draw_spec : d.draws) apply_parameter_override(p, draw_spec.key, draw(draw_spec, gen));
    last_problem = validate(p);
    if (last_problem.empty()) return p;
  }
  throw InputError("Monte Carlo sample " + std::to_string(k) + ": no valid parameter set in " +
                   std::to_string(d.max_redraws + 1) + " draws (last: " + last_problem + ")");
}

std::vector<Parameters> sample_subjects(const Parameters& base, const MonteCarloDesign& d) {
  if (const std::string e = validate(d); !e.empty()) throw InputError("Monte Carlo design: " + e);
  std::vector<Parameters> out;
  out.reserve(d.samples);
  for (std::size_t k = 0; k < d.samples; ++k) out.push_back(sample_subject(base, d, k));
  return out;
}

}  // namespace wristlab
