#include "rest_options.hpp"

#include "wristlab/common/error.hpp"

namespace wristlab::cli {

StaticStability UnstableRestOption::check(const LinearizedModel& lin, const std::string& what) const {
  const StaticStability s = static_stability(lin);
  if (!s.stable() && !allow)
    throw InputError(describe_static_stability(s) + "; " + what +
                     " about it describes no rest the wrist can hold (--allow-unstable computes it anyway)");
  return s;
}

std::string unstable_rest_mark(const StaticStability& s) { return "UNSTABLE REST: " + describe_static_stability(s); }

}  // namespace wristlab::cli
