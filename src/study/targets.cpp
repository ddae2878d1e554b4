#include "wristlab/study/targets.hpp"

#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {

Target make_target(double angle_deg, double radius_deg) {
  if (!(radius_deg > 0.0 && radius_deg < 90.0))
    throw InputError("target radius must be in (0, 90) deg, got " + std::to_string(radius_deg));
  Target t;
  t.angle_deg = angle_deg;
  t.radius_deg = radius_deg;
  const double th = angle_deg * kDeg, r = radius_deg * kDeg;
  t.screen = std::sin(r) * Eigen::Vector2d(std::sin(th), std::cos(th));
  t.direction = direction_from_screen(t.screen);
  return t;
}

std::vector<Target> make_targets(int count, double radius_deg) {
  if (count < 1) throw InputError("target count must be at least 1");
  std::vector<Target> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) out.push_back(make_target(360.0 * k / count, radius_deg));
  return out;
}

}  // namespace wristlab
