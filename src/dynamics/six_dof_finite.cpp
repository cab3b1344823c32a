// balsim — SixDof: the in-flight guard against forces that overflow (docs/models/flight-limits.md).
//
// Every model is defined for finite inputs, but a legal vehicle file can still fly into a
// state where a force overflows: a wind table that rises to 1e300 m/s above some altitude
// makes q̄ = ½ρV² (2.4,2) infinite there. An infinite force makes an infinite derivative and
// then a NaN state, which the next model call rejects under a misleading name ("atmosphere:
// altitude nan"), or, inside CVODE, makes the error test fail ever closer to the overflow
// for millions of steps. So rhs() and the event functions' evaluate_dynamics() require the
// external forces (2.3,9), the moments (2.3,11) and every derivative to be finite and
// otherwise throw OutOfModelRange naming the term that is not, the air data and the time.
// CVODE and ARKODE then retry a smaller step (a trial state beyond the overflow); a fixed
// step (RK4) ends the run there (status model_range). evaluate() (the recorders) does not
// check: it describes states that the integrator accepted.
#include <cmath>
#include <string>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/error.hpp"

namespace balsim {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

std::string air_data(const FlightPoint& fp) {
  return "at t = " + message_number(fp.t, 17) + " s, altitude " + message_number(fp.altitude_m) +
         " m: dynamic pressure " + message_number(fp.aero.qbar) + " Pa, airspeed " +
         message_number(fp.airspeed_B.norm()) + " m/s, wind " + message_number(fp.wind_I.norm()) +
         " m/s, mass " + message_number(fp.mass.mass_kg) + " kg";
}

}  // namespace

void SixDof::require_finite(const FlightPoint& fp, ConstVec ydot) const {
  // Every rhs call passes here, nearly always with everything finite: one sum of x·0 first
  // (0 for a finite x, NaN for ±inf and NaN, so the sum is NaN if any term below is not finite,
  // or if a partial sum overflows — then the checks below find nothing and return). The same
  // throws as the checks alone, at a fraction of their cost (docs/performance.md §1d).
  const auto sum3 = [](const Vec3& v) { return v.x() + v.y() + v.z(); };
  double z = (sum3(fp.aero.force_B) + sum3(fp.aero.moment_B) + fp.aero.qbar + sum3(fp.thrust.force_B) +
              sum3(fp.thrust.moment_B) + fp.gravity_mps2 * fp.mass.mass_kg + sum3(fp.force_B) +
              sum3(fp.moment_B)) * 0.0;
  for (double d : ydot) z += d * 0.0;
  if (z == 0.0) return;
  const char* model = nullptr;
  if (!finite(fp.aero.force_B) || !finite(fp.aero.moment_B) || !std::isfinite(fp.aero.qbar))
    model = "aerodynamics (2.4): the aerodynamic force or moment";
  else if (!finite(fp.thrust.force_B) || !finite(fp.thrust.moment_B))
    model = "propulsion (2.6): the thrust force or moment";
  else if (!std::isfinite(fp.gravity_mps2 * fp.mass.mass_kg))
    model = "gravity (2.9): the weight";
  else if (!finite(fp.force_B) || !finite(fp.moment_B))
    model = "equations of motion (2.3,9), (2.3,11): the sum of the forces or moments";
  if (model != nullptr)
    throw OutOfModelRange(std::string(model) + " is not finite " + air_data(fp) +
                          "; the flight left the range where the models give finite forces");
  for (std::size_t i = 0; i < ydot.size(); ++i)
    if (!std::isfinite(ydot[i]))
      throw OutOfModelRange("equations of motion (2.3): the derivative of " + layout_.names()[i] + " is " +
                            message_number(ydot[i]) + " " + air_data(fp) +
                            "; the flight left the range where the models give finite derivatives");
}

}  // namespace balsim
