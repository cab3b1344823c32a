// balsim — THE integrator factory: every caller (simulation, run, converge, error estimate)
// chooses an integrator by name or kind here instead of switching on IntegratorKind itself.
//
//   name     kind     what                                             tolerances / steps
//   cvode    Cvode    SUNDIALS CVODE, Adams (default) or BDF            CvodeSettings (rtol, atol)
//   erk      Erk      SUNDIALS ARKODE ERKStep, embedded explicit RK     ErkSettings (rtol, atol, table)
//   rk4      Rk4      classic fixed-step RK4, aligned or not            Rk4Settings (dt_burn, dt_coast)
//   legacy   Legacy   the 1983 main loop (not over a Problem: integrators/legacy_loop.hpp)
//
// cvode, erk and rk4 all run on the one event driver (src/integrators/event_driver.hpp), so
// they share every rule for stop times, state events, samples, restarts and failures.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/settings.hpp"

namespace balsim {

struct IntegratorInfo {
  IntegratorKind kind;
  const char* name;   ///< as on the command line and in summary.json
  bool adaptive;      ///< error-controlled (rtol/atol) rather than fixed-step
  bool over_problem;  ///< integrates a balsim::Problem (via integrate()); legacy does not
};

/// Every integrator, in the order of the table above.
std::span<const IntegratorInfo> integrators();
const IntegratorInfo& integrator_info(IntegratorKind k);
/// The kind named `name` (nullopt if none).
std::optional<IntegratorKind> integrator_from_name(std::string_view name);
/// "cvode | erk | rk4 | legacy".
std::string integrator_names();

/// Everything any Problem integrator needs; only the chosen kind's settings are used.
struct IntegratorSettings {
  IntegratorKind kind = IntegratorKind::Cvode;
  CvodeSettings cvode;
  ErkSettings erk;
  Rk4Settings rk4;
};

/// Integrates p with the chosen integrator (std::invalid_argument for Legacy, which flies a
/// SixDof through integrate_legacy).
IntegrationResult integrate(const Problem& p, const IntegratorSettings& s, const Recorder& rec);

}  // namespace balsim
