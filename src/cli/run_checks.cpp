// balsim — internal: checks of `balsim run` before and after a flight (see run_checks.hpp).
#include "run_checks.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/error.hpp"
#include "balsim/io/run_limits.hpp"

namespace balsim::cli {

namespace {

/// An InputError moved to the option that gave its key, or to the file's location of the key.
InputError located(const InputError& e, const RunCase& c, bool named, const OptionKeys& options) {
  if (!e.file().empty()) return e;
  if (const auto it = options.find(e.key()); it != options.end()) {
    const InputError at_option(it->second, problem_of(e));
    if (!named) return at_option;
    return InputError("case '" + c.name + "' (" + c.origin + ")", at_option.what());
  }
  if (!c.where.empty() || !c.where.file().empty()) return c.where.locate(e);
  if (!named) return e;
  return InputError("case '" + c.name + "' (" + c.origin + ")", e.what());
}

}  // namespace

void check_case(const RunCase& c, bool named, const OptionKeys& options) {
  try {
    validate(c.vehicle);
    check_run_limits(c.vehicle.sim);
    const SixDof sys(c.vehicle);
    try {
      (void)sys.initial_state();
      (void)sys.initial_mode();  // evaluates the models at the launch state
    } catch (const std::domain_error& e) {  // OutOfModelRange and the models' own range errors
      throw InputError("launch", std::string("the launch state is outside a model's range: ") + e.what() +
                                     "; expected a launch state inside every model's range");
    }
  } catch (const InputError& e) {
    throw located(e, c, named, options);
  }
}

void check_option_limits(const SimulationSpec& s, const OptionKeys& options) {
  try {
    check_run_limits(s);
  } catch (const InputError& e) {
    if (const auto it = options.find(e.key()); it != options.end()) throw InputError(it->second, problem_of(e));
    throw;
  }
}

std::string non_finite_summary_value(const FlightSummary& s) {
  const std::vector<std::pair<const char*, double>> values{
      {"range_m", s.range_m},           {"cross_range_m", s.cross_range_m},
      {"apogee_m", s.apogee_m},         {"apogee_time_s", s.apogee_time_s},
      {"flight_time_s", s.flight_time_s}, {"impact_speed_mps", s.impact_speed_mps},
      {"max_mach", s.max_mach},         {"max_qbar_pa", s.max_qbar_pa},
      {"final_mass_kg", s.final_mass_kg}};
  for (const auto& [name, v] : values)
    if (!std::isfinite(v)) return name;
  return "";
}

}  // namespace balsim::cli
