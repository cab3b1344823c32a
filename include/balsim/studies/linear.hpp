// balsim — the linearised dispersion study (`balsim montecarlo --method linear`), the classic
// perturbation cross-check of the Monte Carlo footprint (docs/dispersion.md, "Linear method").
//
// Every continuous drawn quantity q_j (parameters, wind scale / rotation / levels, atmosphere)
// is moved to q̄_j ± h_j about its mean q̄_j with h_j = σ_j (its standard deviation) and the
// outcomes differenced centrally: J_j = (f(q̄ + h_j e_j) − f(q̄ − h_j e_j)) / (2 h_j). A step of one σ
// is the secant over the scale the dispersion actually spans (an infinitesimal step would give
// the tangent at the mean, which a Monte Carlo with curvature does not see), and it is many
// orders of magnitude above the integration error of the flights (rtol 1e-8: ~1e-4 m in the
// impact point), so the differences are not noise. Impact covariance C = J Σ Jᵀ with Σ the
// input covariance (diagonal, except the wind levels: ρ^|k−l| σ² between levels k, l of one
// component). Failure modes are not continuous and are left out (their envelope: balsim
// envelope). Cost: 2 flights per quantity plus one.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "balsim/studies/flight_engine.hpp"
#include "balsim/studies/montecarlo.hpp"

namespace balsim::studies {

struct LinearTerm {
  std::string name;
  double center = 0.0, sigma = 0.0;
  double d_x = 0.0, d_y = 0.0, d_down = 0.0, d_cross = 0.0, d_apogee = 0.0;  ///< J entries [m per unit]
};

struct LinearStudy {
  Outcome center;  ///< the flight at the means
  std::vector<LinearTerm> terms;
  double cxx = 0.0, cxy = 0.0, cyy = 0.0;       ///< impact covariance (F_I x, y) [m²]
  double var_down = 0.0, var_cross = 0.0, var_apogee = 0.0;
  std::vector<std::string> failures;  ///< terms whose ± flights did not reach the ground
};

LinearStudy linear_study(const Study& s, const FlightEngine& engine);
/// linear.json; `mc_stats` (stats.json of the Monte Carlo run) gives the comparison.
nlohmann::json linear_json(const LinearStudy& l, const nlohmann::json& mc_stats);
std::string linear_text(const nlohmann::json& lj);

}  // namespace balsim::studies
