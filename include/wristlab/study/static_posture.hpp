#pragma once
/// \file study/static_posture.hpp
/// The machinery shared by the static hypotheses of the redundancy study (Section 3.2.2):
/// a cost of the final posture minimised over the postures that point exactly at a target.
///
/// The pointing constraint (two equations) leaves one free variable. Parameterised by PS,
/// alpha, with beta(alpha) and gamma(alpha) from Eq. 3-7/3-8 (posture_for_screen_point), the
/// exact pointing curve is scanned densely over [alpha_min, alpha_max] and every scanned local
/// minimum refined by Brent (minimize_scalar_global): the global minimum on the curve.
/// The same problem can also be solved as a 3-variable NLP,
///
///     min_q cost(q)   s.t.  screen_coordinates(q) = target.screen   (Eq. 3-1/3-2, 2 equalities)
///                           |alpha| <= 90 deg, |beta|, |gamma| <= 90 deg,
///
/// by NLopt SLSQP and by Ipopt from several starts on the curve, as a cross-check.

#include <Eigen/Core>
#include <functional>
#include <optional>

#include "wristlab/numerics/nlp.hpp"
#include "wristlab/numerics/scalar_search.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {

/// A static cost of a final posture q = (alpha, beta, gamma) [rad]; any unit.
using PostureCost = std::function<double(const Eigen::Vector3d& q)>;

/// The scan of the exact pointing curve over PS (the static hypotheses, coupled interaction).
struct PsScanOptions {
  double alpha_min_deg = -90.0;  ///< lower end of the PS range; Section 3.2.2: -pi/2 .. pi/2
  double alpha_max_deg = 90.0;   ///< upper end
  int scan_points = 361;         ///< points of the dense scan (0.5 deg); >= 3
  double alpha_tolerance_deg = 1e-9;  ///< Brent's absolute tolerance

  template <class Fields>
  void fields(Fields& f) {
    f("alpha_min_deg", alpha_min_deg, Range{-90.0, 0.0}, "deg", "lower end of the PS range scanned (Section 3.2.2)");
    f("alpha_max_deg", alpha_max_deg, Range{0.0, 90.0}, "deg", "upper end, above the lower");
    f("scan_points", scan_points, Range{3, 100000}, "", "points of the scan along the pointing curve");
    f("alpha_tolerance_deg", alpha_tolerance_deg, Range{1e-14, 1.0}, "deg", "absolute tolerance of the refinement");
  }
  std::string validate() const;
};

/// Options of a static hypothesis (TOML keys in brackets).
struct StaticPostureOptions {
  PsScanOptions scan;            ///< [alpha_min_deg, alpha_max_deg, scan_points, alpha_tolerance_deg]
  bool cross_check = false;      ///< [cross_check] also solve the NLP by SLSQP and by Ipopt
  int nlp_starts = 3;            ///< [nlp_starts] starts of each NLP solver, spread over +-45 deg
  /// [agreement_tolerance_deg] largest |Delta-PS| spread of the three solutions before the
  /// prediction is a warning. The curve minimum is resolved from cost values (Brent, relative
  /// x-resolution sqrt(eps)), the NLPs from KKT conditions: 1e-5 deg covers both.
  double agreement_tolerance_deg = 1e-5;

  template <class Fields>
  void fields(Fields& f) {
    f("", scan, "");
    f("cross_check", cross_check, "also solve the NLP by SLSQP and by Ipopt and compare");
    f("nlp_starts", nlp_starts, Range{1, 20}, "", "starts of each NLP solver, spread over +-45 deg");
    f("agreement_tolerance_deg", agreement_tolerance_deg, Range{0.0, 90.0}, "deg",
      "largest Delta-PS spread of the three solutions before a warning");
  }
};

/// The posture on the exact pointing curve of `target` at PS angle alpha (Eq. 3-7/3-8), or
/// nothing where the curve does not exist.
std::optional<Eigen::Vector3d> pointing_curve_posture(double alpha, const Target& target);

/// The NLP form of a static hypothesis (see the file comment).
NlpProblem static_posture_nlp(const PostureCost& cost, const Target& target);

/// Best of `starts` solves of static_posture_nlp by `solver`, started on the pointing curve at
/// alpha evenly spread over [-45, 45] deg (alpha = 0 for one start).
NlpResult solve_static_posture_nlp(NlpSolver solver, const PostureCost& cost,
                                   const Target& target, int starts,
                                   const NlpOptions& options = {});

/// The full static prediction: curve minimum; with options.cross_check also the two NLP
/// solutions, their Delta-PS in diagnostics ("slsqp_delta_ps_deg", "ipopt_delta_ps_deg",
/// "solver_spread_deg") and a warning when they disagree. Deterministic and thread-safe when
/// `cost` is.
Prediction minimize_static_posture_cost(const PostureCost& cost, const Target& target,
                                        const StaticPostureOptions& options);

}  // namespace wristlab
