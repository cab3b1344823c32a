// balsim — estimated integration error of one run (`balsim run --error-estimate`).
//
// The run is repeated with a more accurate setting and every summary quantity gets
//   error_estimate = factor · |value − value_check|, floored at round-off (4·ε·|value|):
//   * CVODE: the check run has rtol/100 and atol/100 (never below rtol 1e-15, atol 1e-300 is not
//     an issue: atol is only divided). If the global error scales like tol^a with a ≥ 1/2, the
//     check run's own error is ≤ 10 % of the primary's, so |y − y_check| estimates the primary's
//     error to within ~10 %; factor 1. (CVODE's global error is not guaranteed proportional to
//     tol; tests/test_error_estimate.cpp and validation/convergence.md measure how well the
//     estimate bounds the true error.)
//   * rk4: Richardson with the check run at dt/2 (burn and coast steps both halved):
//     e(h) ≈ |y_h − y_{h/2}| · 2^p/(2^p − 1) for a method of order p. The factor used is the
//     one for the order the method actually shows on the shipped vehicles
//     (validation/convergence.md): see richardson_order().
//   * legacy: not supported (InputError).
// The estimate covers the integration error only — not the model's.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "balsim/sim/simulation.hpp"

namespace balsim {

/// The order p assumed for rk4 Richardson estimates with / without step alignment.
double richardson_order(bool aligned);
/// 2^p / (2^p − 1) for that order.
double richardson_factor(bool aligned);

/// The estimate of one quantity from its difference to the check run:
/// max(factor·|value − value_check|, 4·ε·|value|) (the floor: a few ulps of the value).
double estimate_from_difference(double difference, double value, double factor);

struct ErrorEstimatePlan {
  RunOptions check;        ///< the second, more accurate run
  double factor = 1.0;     ///< estimate = factor·|primary − check|
  std::string method;      ///< "cvode_tolerance_over_100" | "richardson_half_step"
  std::string description; ///< one line for the terminal
};

/// How the error of a run with `opt` on `sys` is estimated. Throws InputError for legacy.
ErrorEstimatePlan plan_error_estimate(const SixDof& sys, const RunOptions& opt);

struct EstimatedQuantity {
  std::string key;                   ///< summary.json key, e.g. "apogee_m"
  std::optional<std::size_t> stage;  ///< set for a stage's burnout_* quantity (stages[i].key)
  std::string label;                 ///< for the terminal, e.g. "apogee"
  std::string unit;
  double value = 0.0;
  double check_value = 0.0;
  double error_estimate = 0.0;
};

/// Every summary quantity present in both summaries, with factor·|a − b| (round-off floored).
/// Quantities: range_m, cross_range_m, ground_range_m, apogee_m, apogee_above_launch_m,
/// apogee_time_s, flight_time_s, impact_speed_mps, max_mach, max_mach_time_s, max_qbar_pa,
/// max_qbar_time_s, liftoff_time_s, rail_exit_time_s, rail_exit_speed_mps, final_mass_kg and per
/// stage burnout_time_s, burnout_speed_mps, burnout_altitude_m, burnout_mach.
std::vector<EstimatedQuantity> estimate_summary_errors(const FlightSummary& primary, const FlightSummary& check,
                                                       double factor);

struct ErrorEstimateReport {
  ErrorEstimatePlan plan;
  bool available = false;   ///< false: the check run did not complete (reason in `note`)
  std::string note;
  std::string check_status;
  SolverStats check_stats;
  std::vector<EstimatedQuantity> quantities;
};

/// Runs the check run of plan_error_estimate(sys, opt) and compares with `primary`.
ErrorEstimateReport estimate_run_errors(const SixDof& sys, const RunOptions& opt, const FlightResult& primary);

/// summary.json with estimates: the summary keeps its shape and values; "error_estimate"
/// describes the method, the check run's settings, status and statistics, and its "estimates"
/// mirror the summary: estimates.K is the estimated error of K, estimates.stages[i].K of the
/// stage's K (same unit). Without --error-estimate there is no "error_estimate" key.
void apply_error_estimates(nlohmann::json& summary, const ErrorEstimateReport& rep);

/// Terminal lines such as "  apogee              12200.9687 m ± 2e-06 m".
std::string error_estimate_text(const ErrorEstimateReport& rep);

}  // namespace balsim
