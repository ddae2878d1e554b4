#pragma once
/// \file study/analysis.hpp
/// What a study computes from its curves beyond the fits and verdicts: the local sensitivity of
/// each hypothesis's fit quantities to the model parameters ([sensitivity], from the study's own
/// sweep points) and the estimation of parameters that bring one hypothesis closest to the
/// experiment ([estimate], a fit whose every misfit evaluation is a one-point study on the thread
/// pool). run_study() calls analyse_study() once every prediction is there; the outputs
/// (elasticities.csv, estimate.csv, sections of summary.json and report.md) are written with the
/// study's. docs/study.md is the reference.

#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "wristlab/study/config.hpp"
#include "wristlab/study/parameter_fit.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {

/// A fit quantity of one curve: A [deg], B [cycles/rev], C [deg] in [0, 360) or peak |dPS| [deg].
/// NaN for the sine-fit quantities when the fit is not ok.
double fit_quantity(const HypothesisResult& h, FitQuantity q);

/// One elasticity: (dq / q) / (dp / p) of quantity q of a hypothesis's curve, by
/// central_elasticity() from the curves at p (1 + h) and p (1 - h) (sensitivity.hpp). The phase
/// at the perturbed points is unwrapped to within 180 deg of the base phase first.
struct ElasticityRow {
  std::string hypothesis;
  std::string parameter;
  FitQuantity quantity = FitQuantity::kAmplitude;
  double base = 0.0, up = 0.0, down = 0.0;  ///< the quantity at p, p (1 + h), p (1 - h)
  double elasticity = 0.0;                  ///< NaN where undefined (q = 0 or a fit failed)
};

/// Every elasticity of a [sensitivity] study: hypotheses in config order, then parameters, then
/// quantities.
struct SensitivityResult {
  double relative_step = 0.0;
  std::vector<ElasticityRow> rows;
};

/// Index of the sweep point at p_k (1 + h) (`up`) or p_k (1 - h) for the k-th sensitivity
/// parameter (the base is point 0).
inline std::size_t sensitivity_point(std::size_t k, bool up) { return 1 + 2 * k + (up ? 0 : 1); }

/// The elasticities from a complete study of a config with [sensitivity].
SensitivityResult compute_sensitivity(const StudyConfig& config, const StudyResult& result);

/// sum over quantities of ((model - data) / scale)^2, the phase difference wrapped to
/// [-180, 180) deg and "peak" compared with the data's amplitude; +inf when a needed sine fit
/// failed.
double estimate_misfit(const EstimateSpec& spec, const EstimateTarget& data, const HypothesisResult& curve);

/// The estimate for one data set.
struct EstimateOutcome {
  EstimateTarget target;
  ParameterFitResult fit;            ///< best values, misfit, evaluations, profiles
  /// The model's curve at the best values: A [deg], B [cycles/rev], C [deg], peak |dPS| [deg]
  /// (all four, whichever the misfit uses).
  std::vector<double> model_at_best;
};

/// Every estimate of a config with [estimate] (one, or one per subject).
struct EstimateResult {
  std::vector<EstimateOutcome> outcomes;
  std::size_t studies = 0;  ///< one-point studies run (misfit evaluations, profiles, best)
  double seconds = 0.0;     ///< wall time [s]
};

/// Runs the estimate(s) of `config` with `threads` worker threads per one-point study.
EstimateResult run_estimate(const StudyConfig& config, int threads);

/// The analyses of a study, as run_study() stores them in StudyResult::analyses.
struct StudyAnalyses {
  std::optional<SensitivityResult> sensitivity;
  std::optional<EstimateResult> estimate;
};

/// The analyses `config` asks for, from a complete `result`.
StudyAnalyses analyse_study(const StudyConfig& config, const StudyResult& result, int threads);

/// elasticities.csv: hypothesis,parameter,quantity,elasticity (17 significant digits, "nan").
std::string elasticities_csv(const SensitivityResult& s);
/// estimate.csv: target,parameter,initial,lower,upper,best,misfit,initial_misfit,evaluations,
/// converged,message; one row per (data set, fitted parameter).
std::string estimate_csv(const StudyConfig& config, const EstimateResult& e);
/// summary.json's "sensitivity" object: options, every elasticity and a ranking by |elasticity|.
nlohmann::json sensitivity_json(const StudyConfig& config, const SensitivityResult& s);
/// summary.json's "estimate" object: the spec, and per data set the best values, misfits,
/// evaluations, the model at the best values and the profiles.
nlohmann::json estimate_json(const StudyConfig& config, const EstimateResult& e);
/// report.md's sections.
std::string sensitivity_markdown(const StudyConfig& config, const SensitivityResult& s);
std::string estimate_markdown(const StudyConfig& config, const EstimateResult& e);

}  // namespace wristlab
