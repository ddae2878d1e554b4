/// \file coupled_interaction.cpp
/// Coupled interaction, Section 3.2.2: the static posture on the exact pointing curve
/// (Eq. 3-7/3-8) whose PS static torque (K q + g(q))_alpha equals the baseline tau_PS0
/// (study/interaction_plan.hpp), found by root finding along alpha; the FE and RUD torques follow.
/// Of several roots the one nearest neutral (smallest |alpha|) is taken.

#include <cmath>
#include <memory>

#include "wristlab/common/units.hpp"
#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/scalar_search.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/interaction_plan.hpp"
#include "wristlab/study/static_posture.hpp"

namespace wristlab {
namespace {

// A sign-change scan every 1 deg, roots refined to 1e-10 deg.
PsScanOptions coupled_scan() {
  PsScanOptions o;
  o.scan_points = 181;
  o.alpha_tolerance_deg = 1e-10;
  return o;
}

class CoupledInteraction final : public Hypothesis {
 public:
  explicit CoupledInteraction(const PsScanOptions& o) : o_(o) {}

  Prediction predict(const Parameters& p, const Target& target, const PredictionRequest&) const override {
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
  PsScanOptions o_;
};

}  // namespace

HypothesisInfo coupled_interaction_hypothesis() {
  return declared_hypothesis<PsScanOptions>(
    "coupled_interaction",
    "static posture pointing exactly at the target with the PS torque at its baseline",
    coupled_scan(), [](const PsScanOptions& o) -> std::unique_ptr<Hypothesis> {
      return std::make_unique<CoupledInteraction>(o);
    });
}

}  // namespace wristlab
