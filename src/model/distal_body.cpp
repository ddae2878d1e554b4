#include "wristlab/model/distal_body.hpp"

namespace wristlab {

Eigen::Matrix3d tool_inertia_about_wrist(const Tool& t) {
  const Eigen::Vector3d& c = t.com_m;
  return t.inertia_kg_m2 +
         t.mass_kg * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

DistalBody distal_body(const Parameters& p) {
  DistalBody b;
  b.mass = p.m + p.tool.mass_kg;
  b.first_moment = Eigen::Vector3d(0.0, -p.m * p.l, 0.0) + p.tool.mass_kg * p.tool.com_m;
  b.inertia = Eigen::Vector3d(p.I_Hx, p.I_Hy, p.I_Hz).asDiagonal();
  b.inertia += tool_inertia_about_wrist(p.tool);
  return b;
}

Parameters lumped_hand(const Parameters& p) {
  if (!has_tool(p)) return p;
  const DistalBody b = distal_body(p);
  Parameters q = p;
  q.m = b.mass;
  q.l = -b.first_moment[1] / b.mass;
  q.I_Hx = b.inertia(0, 0);
  q.I_Hy = b.inertia(1, 1);
  q.I_Hz = b.inertia(2, 2);
  q.tool = Tool{};
  return q;
}

}  // namespace wristlab
