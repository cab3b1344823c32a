// balsim — bounds on legal but absurd run settings (docs/vehicle-format.md, "Run limits").
//
// A finite positive number can still ask for a run that never ends or that fills memory: a
// sample interval of 1e-308 s (t_stop/sample_dt rows, and a float → integer conversion that
// overflows), a step of 1e-300 s (t + h rounds to t: a fixed-step loop never advances), a
// time limit of 1e308 s. These bounds turn such settings into input errors (exit 2) before
// anything flies. They are far outside every sensible run of a free-flight rocket: the
// shipped vehicles use at most 2 500 rows and 1.25e5 fixed steps.
#pragma once

#include "balsim/model/vehicle.hpp"

namespace balsim {

inline constexpr double kMaxTStopS = 1e6;         ///< time limit t_stop [s] (11.6 days)
inline constexpr double kMaxSampleRows = 1e6;     ///< t_stop / sample_dt: rows of trajectory.csv (~1 GB)
inline constexpr double kMaxFixedSteps = 1e8;     ///< t_stop / min(dt_burn, dt_coast): fixed (rk4, legacy) steps
inline constexpr double kMaxRtol = 0.1;           ///< CVODE relative tolerance (10 %)
inline constexpr double kMaxAtol = 1.0;           ///< CVODE absolute tolerance (SI; quaternion components are <= 1)
inline constexpr long kMaxCvodeSteps = 1000000000;  ///< CVODE steps between two output times

/// Checks the simulation settings against the bounds above (after validate(): every value
/// finite and positive). Throws InputError keyed "simulation.t_stop_s", "simulation.sample_dt_s",
/// "simulation.dt_burn_s" or "simulation.dt_coast_s".
void check_run_limits(const SimulationSpec& s);

}  // namespace balsim
