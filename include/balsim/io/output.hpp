// balsim — output files, written atomically (temporary file in the same directory, then
// rename): a reader never sees a half-written file, and a failed run leaves any previous
// file untouched.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "balsim/sim/simulation.hpp"

namespace balsim {

/// Writes `content` to `path` atomically; creates parent directories. Throws std::runtime_error.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// trajectory.csv: header "name [unit]", one row per sample and per event, full precision.
std::string trajectory_csv(const FlightResult& r);

/// events.csv: event, t [s], altitude [m], speed [m/s], mach [-].
std::string events_csv(const FlightResult& r);

/// summary.json content (without solver settings; the caller adds "settings").
nlohmann::json summary_json(const Vehicle& v, const FlightResult& r);

/// Human-readable summary for the terminal.
std::string summary_text(const Vehicle& v, const FlightResult& r);

}  // namespace balsim
