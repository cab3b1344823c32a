// balsim — bounds on legal but absurd run settings (see balsim/io/run_limits.hpp).
#include "balsim/io/run_limits.hpp"

#include <algorithm>

#include "balsim/error.hpp"

namespace balsim {

void check_run_limits(const SimulationSpec& s) {
  if (!(s.t_stop_s <= kMaxTStopS))
    throw InputError("simulation.t_stop_s", "got " + message_number(s.t_stop_s) + " s; expected a time limit of at most " +
                                                message_number(kMaxTStopS) + " s (run limit)");
  const double rows = s.t_stop_s / s.sample_dt_s;
  if (!(rows <= kMaxSampleRows))
    throw InputError("simulation.sample_dt_s",
                     "got " + message_number(s.sample_dt_s) + " s, which gives t_stop_s / sample_dt_s = " +
                         message_number(rows, 3) + " output rows; expected at most " + message_number(kMaxSampleRows) +
                         " rows (run limit): a larger sample interval or a smaller t_stop_s");
  const bool burn = s.dt_burn_s <= s.dt_coast_s;
  const double dt = burn ? s.dt_burn_s : s.dt_coast_s;
  const double steps = s.t_stop_s / dt;
  if (!(steps <= kMaxFixedSteps))
    throw InputError(burn ? "simulation.dt_burn_s" : "simulation.dt_coast_s",
                     "got " + message_number(dt) + " s, which allows t_stop_s / step = " + message_number(steps, 3) +
                         " fixed steps; expected at most " + message_number(kMaxFixedSteps) +
                         " (run limit): a larger step or a smaller t_stop_s");
}

}  // namespace balsim
