// balsim — stats.json and the printed summary of a Monte Carlo study (docs/dispersion.md).
//
// Populations: "ok" samples reached the ground; samples with a failure mode drawn (a stage that
// did not ignite or burnt out early) are outcomes of the study and count in the envelope
// figures (min/max, the Wilks bound "all_ok"), but the percentiles, the impact ellipses, the CEP
// and the variance shares describe the samples without a failure mode ("performance" samples),
// whose scatter is the continuous dispersion. Samples that did not reach the ground (solver
// failure, time limit, an invalid drawn vehicle) are counted with their reasons and excluded.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "balsim/studies/flight_engine.hpp"
#include "balsim/studies/montecarlo.hpp"
#include "balsim/studies/stats.hpp"

namespace balsim::studies {

/// The percentiles stats.json reports (1, 5, 50, 95, 99, 99.865 %).
const std::vector<double>& report_percentiles();
/// The ellipse probabilities (50, 90, 99, 99.73 %).
const std::vector<double>& report_probabilities();

nlohmann::json study_stats(const SampleTable& t, const Study& s, const Outcome& nominal, double confidence);
/// stats.json as `balsim montecarlo` writes it for the final samples.csv text: the nominal
/// flight, study_stats() and `settings` (study_settings_json()).
nlohmann::json montecarlo_stats(const std::string& samples_csv, const Study& s, double confidence,
                                const nlohmann::json& settings);
/// The printed summary of study_stats().
std::string stats_text(const nlohmann::json& st);
/// Outcome as JSON (the nominal flight's line of stats.json, the envelope's cases).
nlohmann::json outcome_json(const Outcome& o);

}  // namespace balsim::studies
