// balsim — internal: the checks `balsim run` makes on every case before the first one flies
// (so that bad input is exit 2 with a location and nothing written), and the check of a
// finished flight's summary (never exit 0 with a non-finite result).
#pragma once

#include <map>
#include <string>

#include "balsim/sim/cases.hpp"
#include "balsim/sim/simulation.hpp"

namespace balsim::cli {

/// Command-line options that replace a vehicle-file key: canonical key → option
/// ("simulation.sample_dt_s" → "--sample-dt"), only for the options given.
using OptionKeys = std::map<std::string, std::string>;

/// Checks case `c` (command-line overrides already applied): validate(), the run limits
/// (balsim/io/run_limits.hpp) and the launch state (the initial launch mode is evaluated, so
/// that a launch altitude, speed or rate outside a model's range is found here). Throws
/// InputError located at the option that gave the value or at the file's key (c.where).
void check_case(const RunCase& c, bool named, const OptionKeys& options);

/// check_run_limits(s) for settings that command-line options replaced: an error at a key
/// the options give is reported at the option ("--sample-dt: got 1e-07 s, ...").
void check_option_limits(const SimulationSpec& s, const OptionKeys& options);

/// The first non-finite summary value of a flight ("max_mach", ...), or "" when all are finite.
std::string non_finite_summary_value(const FlightSummary& s);

}  // namespace balsim::cli
