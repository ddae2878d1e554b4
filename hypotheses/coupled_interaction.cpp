/// \file coupled_interaction.cpp
/// Coupled interaction, Section 3.2.2: the static posture on the exact pointing curve
/// (Eq. 3-7/3-8) whose PS static torque (K q + g(q))_alpha equals the baseline tau_PS0
/// (study/interaction_plan.hpp), found by root finding along alpha; the FE and RUD torques follow.
/// Of several roots the one nearest neutral (smallest |alpha|) is taken.

#include <cmath>
#include <memory>

#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/optimize.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/interaction_plan.hpp"

namespace wristlab {
namespace {

struct CoupledOptions {
  double alpha_min_deg = -90.0;  ///< PS range searched [deg]; Section 3.2.2
  double alpha_max_deg = 90.0;
  int scan_points = 181;         ///< sign-change scan (1 deg)
  double alpha_tolerance_deg = 1e-10;
};

class CoupledInteraction final : public Hypothesis {
 public:
  explicit CoupledInteraction(const CoupledOptions& o) : o_(o) {}

  Prediction predict(const Parameters& p, const Target& target) const override {
    Prediction pred;
    const DynamicsModel model(p);
    const double baseline = ps_baseline_torque(model);
    const auto residual = [&](double alpha) {
      const auto q = posture_for_screen_point(alpha, target.screen);
      return q ? static_torque(model, *q)[0] - baseline : std::nan("");
    };
    ScanOptions scan;
    scan.scan_points = o_.scan_points;
    scan.x_tolerance = o_.alpha_tolerance_deg * kDeg;
    const ScalarRoots roots = find_roots(residual, o_.alpha_min_deg * kDeg, o_.alpha_max_deg * kDeg, scan);
    pred.diagnostics["roots"] = static_cast<double>(roots.roots.size());
    if (roots.roots.empty()) {
      pred.status = PredictionStatus::kFailed;
      pred.reason = "no PS angle balances the PS torque: " + roots.summary.message;
      return pred;
    }
    double alpha = roots.roots.front();
    for (double r : roots.roots)
      if (std::abs(r) < std::abs(alpha)) alpha = r;
    pred.posture = *posture_for_screen_point(alpha, target.screen);
    pred.delta_ps = alpha;
    const Eigen::Vector3d tau = static_torque(model, pred.posture);
    pred.cost = tau[0] - baseline;  // the residual PS torque [N m]
    pred.diagnostics["fe_torque_nm"] = tau[1];
    pred.diagnostics["rud_torque_nm"] = tau[2];
    pred.pointing_error = angle_between(pointing_direction(pred.posture), target.direction);
    if (!roots.summary.ok()) {
      pred.status = PredictionStatus::kWarning;
      pred.reason = roots.summary.message;
    }
    return pred;
  }

 private:
  CoupledOptions o_;
};

const RegisterHypothesis kRegistered(
    "coupled_interaction",
    "static posture pointing exactly at the target with the PS torque at its baseline",
    [](TomlOptions& t) -> std::unique_ptr<Hypothesis> {
      CoupledOptions o;
      o.alpha_min_deg = t.number("alpha_min_deg", o.alpha_min_deg, -90.0, 0.0);
      o.alpha_max_deg = t.number("alpha_max_deg", o.alpha_max_deg, 0.0, 90.0);
      o.scan_points = static_cast<int>(t.integer("scan_points", o.scan_points, 3, 100000));
      o.alpha_tolerance_deg = t.number("alpha_tolerance_deg", o.alpha_tolerance_deg, 1e-14, 1.0);
      return std::make_unique<CoupledInteraction>(o);
    });

}  // namespace
}  // namespace wristlab
